#pragma once
// What one grid node of an attitude table holds (docs/building-tables.md): the grid's unique directions, the
// channel list, each direction's values, the model hash and metadata. builder/ schedules the nodes and writes files.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "geometry/geometry.hpp"
#include "solver/solver.hpp"
#include "tables/table_data.hpp"

namespace facetray {

// Grid nodes are the table's directions; the pole rows and the +-180 columns repeat one direction, so only
// unique_count() of them are solved and the rest are copies (bit-identical values at identical directions).
class GridNodes {
 public:
  explicit GridNodes(const Grid& grid);
  // (n_el - 2) (n_az - 1) + 2: one per pole, and per inner row every azimuth but +180.
  size_t unique_count() const { return unique_; }
  // The unique direction that grid node (i, j) copies.
  size_t unique_of(int i, int j) const;
  // The grid node (i, j) whose direction unique direction u is (the first such node).
  void node_of(size_t u, int& i, int& j) const;
  // How many grid nodes hold unique direction u.
  size_t multiplicity(size_t u) const;
  Eigen::Vector3d direction(size_t u) const;
  const Grid& grid() const { return grid_; }

 private:
  Grid grid_;
  int n_az_, n_el_;
  size_t unique_;
};

// The table's channel list, in plane order: channel::required(), channel::error, then with basis per material
// (model order) per term (absorb, specular, diffuse, drag) force x y z then torque x y z, then with
// rate_derivatives channel::drag_rate() (18).
std::vector<std::string> table_channels(const ModelSpec& spec, bool basis, bool rate_derivatives = false);

// The float values of one direction in table_channels() order (what the table stores for it).
void direction_values(const DirectionResult& r, bool basis, float* out, bool rate_derivatives = false);

// FNV-1a 64 of the model file's bytes, every component mesh file's bytes (in model order) and the settings that
// change results (solver_settings_json): 16 lower-case hex digits. Paths are not hashed: moving a model keeps it.
// InputError if a file cannot be read.
std::string model_hash(const ModelSpec& spec, const SolverSettings& settings);

// Deterministic JSON (sorted keys) of the settings that change results: pixel (m), tolerance, max_depth,
// adaptive, jitter, seed, basis; rate_derivatives and body_rate only when set. `parallel` is left out: results
// do not depend on it.
std::string solver_settings_json(const SolverSettings& s);

// The metadata docs/table-format.md asks of a built table: model_name, model_hash, materials, drag_model,
// drag_parameters, solver_settings. No timestamps, paths or thread counts: tables stay byte-reproducible.
std::map<std::string, std::string> table_metadata(const ModelSpec& spec, const SolverSettings& s,
                                                  const std::string& hash);

// The table of a grid from one row of values per unique direction (unique * channels floats, direction-major),
// each copied to every grid node that holds that direction: the one layout every build path writes, so a
// one-process build, merged shards and an MPI build give the same bytes.
TableData table_from_unique(const GridNodes& nodes, const std::vector<std::string>& channels,
                            const std::vector<float>& values, std::map<std::string, std::string> metadata,
                            const Eigen::Vector3d& reference_point);

}  // namespace facetray
