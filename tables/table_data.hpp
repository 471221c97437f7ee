#pragma once
// The in-memory attitude table: a lat-long grid of directions, each holding named float channels, plus metadata.
// Every file format (EXR, CSV, SPAD) reads and writes this one model (docs/table-format.md).
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross(): table users move torques; without it cross() links as undefined
#include <cmath>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace facetray {

// Azimuth x elevation over the whole sphere, both end points included (SPAD's grid):
// az_i = -180 + i*az_step (i = 0..n_az-1), el_j = -90 + j*el_step (j = 0..n_el-1). Steps must divide 360 and 180.
struct Grid {
  double az_step_deg = 1.0;
  double el_step_deg = 1.0;

  int n_az() const { return static_cast<int>(std::lround(360.0 / az_step_deg)) + 1; }
  int n_el() const { return static_cast<int>(std::lround(180.0 / el_step_deg)) + 1; }
  size_t size() const { return static_cast<size_t>(n_az()) * static_cast<size_t>(n_el()); }
  double az_deg(int i) const { return -180.0 + i * az_step_deg; }
  double el_deg(int j) const { return -90.0 + j * el_step_deg; }
  // Flat index of (az i, el j): elevation-major rows, azimuth fastest (one EXR scanline per elevation).
  size_t index(int i, int j) const { return static_cast<size_t>(j) * n_az() + i; }
  // Body-frame unit vector for grid node (i, j): x = cos(el)cos(az), y = cos(el)sin(az), z = sin(el).
  Eigen::Vector3d direction(int i, int j) const;
  // True when both steps divide their ranges to within 1e-9 deg.
  bool valid() const;
};

// Finest step any reader accepts (deg): bounds the memory a corrupted or hostile header can make us allocate.
inline constexpr double kMinGridStepDeg = 0.01;

// Canonical channel names (the contract in docs/table-format.md); basis channels are "basis.<material>.<term>.<...>".
namespace channel {
inline const std::vector<std::string> srp_force = {"srp.force.x", "srp.force.y", "srp.force.z"};
inline const std::vector<std::string> srp_torque = {"srp.torque.x", "srp.torque.y", "srp.torque.z"};
inline const std::vector<std::string> drag_force = {"drag.force.x", "drag.force.y", "drag.force.z"};
inline const std::vector<std::string> drag_torque = {"drag.torque.x", "drag.torque.y", "drag.torque.z"};
inline const std::string lit_area = "lit_area";
inline const std::vector<std::string> error = {"error.srp_force", "error.srp_torque", "error.drag_force",
                                               "error.drag_torque"};
// Linear per-material terms (solver/solver.hpp MaterialBasis): F_srp = absorb + rho_s specular + rho_d diffuse,
// F_drag = C_D drag (flat plate). Torques likewise.
inline const std::vector<std::string> basis_terms = {"absorb", "specular", "diffuse", "drag"};
// "basis.<material>.<term>.<force|torque>.<x|y|z>"; quantity is "force" or "torque", axis 0..2.
std::string basis_channel(const std::string& material, const std::string& term, const std::string& quantity,
                          int axis);
// The 12 channels (force then torque, x y z) every table must carry: srp.*, drag.*; plus lit_area.
std::vector<std::string> required();
// Aerodynamic rate derivatives (build --rate-derivatives; docs/table-format.md): "drag_rate.force.<i>.<k>" =
// d(F_i/q)/dOmega_k (m^3), then "drag_rate.torque.<i>.<k>" (m^4), i and k in x y z, row-major: 18 names.
std::vector<std::string> drag_rate();
}  // namespace channel

// Well-known TableData::metadata keys (all optional; stored as "facetray:meta:<key>" in EXR).
namespace meta {
inline const std::string model_name = "model_name";            // ModelSpec::name
inline const std::string model_hash = "model_hash";            // hash of the model file + meshes (builder's choice)
inline const std::string materials = "materials";              // JSON object: {name: {specular, diffuse, drag_cd, ...}}
inline const std::string drag_model = "drag_model";            // flat_plate | newton | sentman | schaaf_chambre | cook
inline const std::string drag_parameters = "drag_parameters";  // JSON object of the resolved [drag] environment
inline const std::string solver_settings = "solver_settings";  // JSON object of SolverSettings
inline const std::string source = "source";                    // e.g. "import-spad FILE" for converted tables
}  // namespace meta

struct TableData {
  Grid grid;
  std::vector<std::string> channels;              // order of planes in `values`
  std::vector<float> values;                      // channels.size() planes of grid.size() floats, plane-major
  std::map<std::string, std::string> metadata;    // string header attributes (model name, hash, drag model, ...)
  Eigen::Vector3d reference_point = Eigen::Vector3d::Zero();  // m, body frame: torques are about this point
  // facetray version that wrote the file this was read from ("" for tables built in memory). Writers ignore it
  // and record their own FACETRAY_VERSION.
  std::string written_by;

  // Adds a zero-filled channel (or returns the existing one) and returns its plane.
  float* add_channel(const std::string& name);
  // Plane of a channel, or nullptr if absent.
  float* find(const std::string& name);
  const float* find(const std::string& name) const;
  bool has(const std::string& name) const { return find(name) != nullptr; }

  // Throws InputError("<source>: ...") unless the grid is valid, values has channels.size() * grid.size()
  // entries, channel names are unique and non-empty, and every channel::required() channel is present.
  void check(const std::string& source) const;
  // Names of the materials with at least one basis.* channel, sorted.
  std::vector<std::string> basis_materials() const;
};

}  // namespace facetray
