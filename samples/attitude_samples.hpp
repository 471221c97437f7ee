#pragma once
// The attitude-dynamics sample spacecraft behind `facetray sample NAME` (docs/sample-spacecraft.md): shuttlecock,
// gg-boom, spinner, dual-spinner and cubesail, each a small fixed mesh set, a mass budget and a model file.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "samples/mass_budget.hpp"
#include "samples/sample.hpp"

namespace facetray {

// Every NAME `facetray sample` takes, "sat" (the default, sample.hpp) first.
const std::vector<std::string>& sample_names();

// "sample-sat" for sat, "sample-<name>" otherwise: the default folder and the model file's stem.
std::string sample_stem(const std::string& name);

// InputError naming the valid names when `name` is not one of sample_names().
void check_sample_name(const std::string& name);

// --- mesh helpers of the attitude samples (samples/attitude_mesh.cpp) ---

// Single-layer parallelogram origin + s U + t V (s, t in [0, 1]) on nu x nv cells; front normal along U x V.
SampleMesh make_quad_mesh(const Eigen::Vector3d& origin, const Eigen::Vector3d& u, const Eigen::Vector3d& v, int nu,
                          int nv, const std::string& group);
// Closed prism over a regular `sectors`-gon, axis body z, centred on the origin (z from -h/2 to h/2), outward;
// usemtl `side` on the mantle, `cap` on the two end fans. 2 sectors (rings + 1) triangles.
SampleMesh make_drum_mesh(double radius, double height, int rings, int sectors, const std::string& side,
                          const std::string& cap);
// Single-layer plate in the plane x = 0 on the grid lines ys x zs (ascending), front normal +X; cell (i, j)
// gets usemtl groups[group_of(centre y, centre z)].
SampleMesh make_yz_grid_mesh(const std::vector<double>& ys, const std::vector<double>& zs,
                             const std::vector<std::string>& groups, uint8_t (*group_of)(double y, double z));

// --- the samples (samples/attitude_samples.cpp) ---

struct SampleMaterial {
  std::string name;
  double specular = 0.0, diffuse = 0.0, drag_cd = 2.2, accommodation = 1.0, wall_temperature = 300.0;
  std::string what;  // one-line comment in the model file
};

struct AttitudeSample {
  std::string name;         // "shuttlecock", ...
  std::string description;  // the model's `description`
  std::vector<std::string> frame_comment;  // header lines of the model file (body frame, purpose)
  std::vector<SampleMaterial> materials;
  std::vector<SamplePart> parts;
  std::vector<MassItem> budget;  // the documented mass budget, part by part
  MassSummary mass;              // sum_mass_items(budget): centre of mass = reference point
  std::optional<Eigen::Vector3d> wheel_momentum;  // N m s, body frame (dual-spinner)
  double pixel = 0.01;           // m, [rays] pixel: where the tolerance search starts
  std::vector<std::pair<std::string, std::string>> extra_files;  // file name -> text (cubesail-rcd.toml)
};

// One of the attitude samples by name (every name in sample_names() but "sat"); InputError otherwise.
AttitudeSample build_attitude_sample(const std::string& name);

// The model file text (deterministic: fixed number formats, no dates or paths).
std::string attitude_model_toml(const AttitudeSample& s);

// The CubeSail's RCD parameters (docs/sample-spacecraft.md, "cubesail"), shared by the model and the control file.
struct RcdDesign {
  double on_specular = 0.7, on_diffuse = 0.1;    // switched on: the liquid crystal clear, the backing specular
  double off_specular = 0.0, off_diffuse = 0.3;  // switched off (the model's state): the crystal scatters
  double torque = 0.0;       // N m, the torque one strip switched on adds, Sun along +X (closed form)
  double inertia = 0.0;      // kg m^2, the larger transverse principal moment
  double tau = 0.0;          // s, the switching line's time constant kd / kp
  double kp = 0.0, kd = 0.0, deadband = 0.0, update_interval = 10.0;
};
RcdDesign cubesail_rcd_design();
// The controller file cubesail-rcd.toml (docs/simulate.md, "RCD control"): the gains and the four panels.
std::string cubesail_control_toml(const RcdDesign& d);

// Writes `name` into dir: sat through write_sample (options.target_triangles used), the others as their model
// file <stem>.toml, one OBJ per part and any extra files. Returns the model path. InputError for an unknown name,
// or when a file exists and `force` is false (nothing is written then).
std::filesystem::path write_named_sample(const std::string& name, const std::filesystem::path& dir,
                                         const SampleOptions& options, bool force);

// The files write_named_sample writes for a non-sat sample, model file first.
std::vector<std::string> attitude_sample_files(const AttitudeSample& s);

}  // namespace facetray
