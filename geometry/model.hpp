#pragma once
// The spacecraft model as written in its TOML file (docs/model-format.md): materials, components, drag, rays.
#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace facetray {

// Surface properties of one material. Optical coefficients follow the classic facet law; the rest feed drag/GSI.
struct Material {
  std::string name;
  double specular = 0.0;            // rho_s
  double diffuse = 0.0;             // rho_d; absorption rho_a = 1 - rho_s - rho_d
  double drag_cd = 2.2;             // flat-plate C_D
  double accommodation = 1.0;       // alpha (Sentman, Cook)
  double wall_temperature = 300.0;  // K
  double sigma_n = 1.0;             // Schaaf-Chambre normal accommodation
  double sigma_t = 1.0;             // Schaaf-Chambre tangential accommodation
  // Thermal re-emission of absorbed sunlight (docs/physics.md, "Thermal re-emission"): "none" keeps it, or
  // "equilibrium" re-emits it at once as a Lambertian emitter. emissivity is of this side (the back's comes from
  // back_material); required by "equilibrium" on every side that may emit.
  enum class Thermal { none, equilibrium };
  Thermal thermal = Thermal::none;
  std::optional<double> emissivity;  // hemispherical, [0, 1]
  int line = 0;                      // of the [materials.<name>] header, for messages
};

// One [[components]] entry: a mesh file placed in the body frame with its materials.
struct ComponentSpec {
  std::string name;
  std::filesystem::path mesh;                         // absolute, resolved against the model file's folder
  std::string material;                               // default front material
  std::optional<std::string> back_material;           // material seen from behind (thin panels); default = front
  std::map<std::string, std::string> material_map;    // mesh material name, colour or glob -> model material
  std::vector<std::string> material_keys;             // material_map keys in file order (glob precedence)
  std::optional<double> tessellation_linear;          // STEP/IGES chord deflection, metres (model units on load)
  std::optional<double> tessellation_angular;         // STEP/IGES angular deflection, radians in (0, pi)
  Eigen::Vector3d translate = Eigen::Vector3d::Zero();  // model units (converted to m on load)
  Eigen::Vector3d rotate_deg = Eigen::Vector3d::Zero(); // XYZ Euler angles, applied before translate
  int line = 0;                                       // line in the model file, for messages
};

// The [drag] table: which model and its free-stream environment. Unset optionals stay unset; the solver
// reports a missing parameter by name when the chosen model needs it.
struct DragSpec {
  std::string model = "flat_plate";    // flat_plate | newton | sentman | schaaf_chambre | cook
  std::optional<double> speed_ratio;   // s = V / sqrt(2kT/m)
  std::optional<double> velocity;      // m/s
  std::optional<double> temperature;   // K, free-stream T_inf
  std::optional<double> molar_mass;    // g/mol
  int line = 0;
};

// The [rays] table: pixel size (model units in the file, metres here) or a target relative accuracy.
struct RaySpec {
  std::optional<double> pixel;       // metres
  std::optional<double> tolerance;   // relative to |F|
  std::optional<int> max_depth;      // adaptive refinement levels
  std::optional<std::string> method;  // "auto" | "first-hit" | "exact-sum" (docs/solver.md, "Two ray methods")
  std::optional<int> bounces;          // secondary rays per chain after the primary hit (docs/physics.md)
  std::optional<int> diffuse_samples;  // cosine-weighted rays per Lambertian reflection or emission at the primary hit
};

struct ModelSpec {
  std::filesystem::path file;        // the model file, or the bare mesh path
  std::string name;
  std::string units = "m";
  double unit_scale = 1.0;           // metres per model unit
  Eigen::Vector3d reference_point = Eigen::Vector3d::Zero();  // metres
  std::vector<Material> materials;   // index = material id
  std::vector<ComponentSpec> components;
  DragSpec drag;
  RaySpec rays;
  std::vector<std::string> warnings;

  int material_index(const std::string& name) const;  // -1 if absent

  // Optional metadata and the [mass] table: not used by the force solver; stored for the orbit tool.
  std::string description;                          // top-level `description`, "" when absent
  std::optional<double> mass;                       // kg
  std::optional<Eigen::Matrix3d> inertia;           // kg m^2 about the reference point, body frame (symmetric)
  std::optional<Eigen::Vector3d> residual_dipole;   // A m^2, body frame (magnetic torque)
  std::optional<Eigen::Vector3d> wheel_momentum;    // N m s, body frame: an internal rotor's momentum (dual spin)
};

// Metres per unit for m | cm | mm | km | in | ft; throws InputError naming `where` otherwise.
double unit_scale(const std::string& units, const std::string& where);

// Reads a TOML model file, or wraps a bare mesh path (any extension other than .toml) in a default model.
// Throws InputError with file, line and key on any bad input.
ModelSpec load_model_spec(const std::filesystem::path& path);
// A model TOML from its text; `path` labels the messages and is where relative mesh paths start.
ModelSpec parse_model_text(std::string_view text, const std::filesystem::path& path);

}  // namespace facetray
