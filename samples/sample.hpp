#pragma once
// The embedded sample spacecraft (docs/sample-spacecraft.md): in-memory mesh builders, the resolution planner,
// the mass budget and the writer behind `facetray sample`.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace facetray {

// The allowed range of --triangles; below 2,000 the fixed minimum tessellation of the curved parts dominates.
inline constexpr int64_t kSampleMinTriangles = 2'000;
inline constexpr int64_t kSampleMaxTriangles = 20'000'000;

struct SampleOptions {
  int64_t target_triangles = 20'000;  // the total is planned to within +/-10 % of this
};

// One mesh in its own frame; `group` indexes `groups`, the OBJ usemtl names. Triangles are stored grouped.
struct SampleMesh {
  std::vector<Eigen::Vector3d> vertices;              // metres
  std::vector<std::array<uint32_t, 3>> triangles;     // counter-clockwise seen from the front / outside
  std::vector<uint8_t> group;                         // per triangle
  std::vector<std::string> groups;
  bool closed = false;                                // closed parts are watertight and wound outward

  size_t size() const { return triangles.size(); }
};

// --- in-memory mesh builders (all watertight along internal seams: shared vertices, no duplicates) ---

// Closed box centred on the origin with size (a, b, c) and n = (nx, ny, nz) grid cells per edge; outward winding.
// 4 (nx ny + ny nz + nz nx) triangles, one usemtl group.
SampleMesh make_box_mesh(const Eigen::Vector3d& size, const std::array<int, 3>& n, const std::string& group);
// The same with a usemtl group per face, in the order +X, -X, +Y, -Y, +Z, -Z (indices into `groups`).
SampleMesh make_box_mesh(const Eigen::Vector3d& size, const std::array<int, 3>& n,
                         const std::vector<std::string>& groups, const std::array<uint8_t, 6>& face_group);

// Open single-layer rectangular panel in the plane x = 0: span from y = 0 to y = span_sign * length, width
// centred on z = 0; front normal -X. The frame strip of width `border` along all edges is usemtl "frame", the
// rest "cells". u cells along the span and v across it, each including `border_cells` per border strip.
struct PanelGrid {
  int u = 2, v = 2;          // cells along the span and across the width, border strips included
  int border_cells = 1;      // cells across each border strip
};
SampleMesh make_panel_mesh(double length, double width, double border, double span_sign, const PanelGrid& grid);

// Open paraboloid dish x = rho^2 / (4 f), vertex at the origin, axis +X, rim radius diameter / 2; the front
// (counter-clockwise side) is the concave side facing +X. `rings` radial steps by `sectors` around:
// sectors (2 rings - 1) triangles.
SampleMesh make_dish_mesh(double diameter, double focal_length, int rings, int sectors);

// Closed circular cylinder (a prism over a regular `sectors`-gon) from x = 0 to x = length, capped by fans;
// outward winding. 2 sectors (rings + 1) triangles.
SampleMesh make_cylinder_mesh(double radius, double length, int rings, int sectors, const std::string& group);

// --- the sample spacecraft ---

// Grid sizes of every part; all counts are >= their minimums.
struct SampleResolution {
  std::array<int, 3> bus{1, 1, 1};
  PanelGrid wing_py, wing_my;
  int dish_rings = 4, dish_sectors = 24;
  int mast_rings = 1, mast_sectors = 12;
  int boom_rings = 1, boom_sectors = 12;
  std::array<int, 3> yoke_py{1, 1, 1}, yoke_my{1, 1, 1}, magnetometer{1, 1, 1};
  double edge = 0.0;  // the target edge length (m) the planner settled on
  int64_t triangles() const;
};

// Picks one target edge length for the whole model (finer on curved parts) so that the total triangle count
// is the achievable count nearest to `target`. Throws InputError outside [kSampleMinTriangles, kSampleMaxTriangles].
SampleResolution plan_sample_resolution(int64_t target);

// One component as written to the model file: mesh in its own frame plus placement and materials.
struct SamplePart {
  std::string name;                                  // component name; the OBJ file is <name>.obj
  SampleMesh mesh;
  Eigen::Vector3d translate = Eigen::Vector3d::Zero();  // metres, body frame (no rotation is ever used)
  std::string material;
  std::string back_material;                         // "" = none (closed parts)
  std::map<std::string, std::string> material_map;   // usemtl name -> model material
};

// Names of the parts, in the order build_sample returns them and the model file lists them.
std::vector<std::string> sample_component_names();

// Builds one part by name at the given resolution (throws std::out_of_range for an unknown name).
SamplePart build_sample_part(const std::string& name, const SampleResolution& res);

// All parts in memory (for tests; the writer builds and writes one part at a time).
std::vector<SamplePart> build_sample(const SampleOptions& options);

// Rigid-body properties from the sample's mass budget, about the centre of mass, body axes.
struct SampleMassProperties {
  double mass = 0.0;                                  // kg
  Eigen::Vector3d centre_of_mass = Eigen::Vector3d::Zero();  // metres, body frame (= the reference point)
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // kg m^2, I_ij = integral (r^2 delta_ij - r_i r_j) dm
  Eigen::Vector3d residual_dipole = Eigen::Vector3d::Zero();  // A m^2
};
SampleMassProperties sample_mass_properties();

// The model file text for the given parts' triangle counts (deterministic: no dates, fixed number formats).
std::string sample_model_toml(const SampleResolution& res);

// Writes <dir>/sample-sat.toml and one OBJ per component, each through a temporary file and a rename; creates
// `dir` if needed. Without `force`, any existing output file is an InputError. Returns the model file path.
std::filesystem::path write_sample(const std::filesystem::path& dir, const SampleOptions& options, bool force);

// The same for any part list (the attitude samples): <part>.obj for each part, then each (file name, text), then
// <dir>/<model_file> with model_text, each atomically; the OBJ headers name model_file. Same refusals as above.
std::filesystem::path write_sample_files(const std::filesystem::path& dir, const std::string& model_file,
                                         const std::string& model_text, const std::vector<SamplePart>& parts,
                                         const std::vector<std::pair<std::string, std::string>>& texts, bool force);

}  // namespace facetray
