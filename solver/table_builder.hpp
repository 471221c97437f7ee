#pragma once
// The attitude-table builder (docs/building-tables.md): solves every direction of an az x el grid in parallel,
// checkpoints its progress so any interruption can be resumed, and writes a deterministic EXR table.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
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
// (model order) per term (absorb, specular, diffuse, drag) force x y z then torque x y z.
std::vector<std::string> table_channels(const ModelSpec& spec, bool basis);

// The float values of one direction in table_channels() order (what the table stores for it).
void direction_values(const DirectionResult& r, bool basis, float* out);

// FNV-1a 64 of the model file's bytes, every component mesh file's bytes (in model order) and the settings that
// change results (solver_settings_json): 16 lower-case hex digits. Paths are not hashed: moving a model keeps it.
// InputError if a file cannot be read.
std::string model_hash(const ModelSpec& spec, const SolverSettings& settings);

// Deterministic JSON (sorted keys) of the settings that change results: pixel (m), tolerance, max_depth,
// adaptive, jitter, seed, basis. `parallel` is left out: results do not depend on it.
std::string solver_settings_json(const SolverSettings& s);

// The metadata docs/table-format.md asks of a built table: model_name, model_hash, materials, drag_model,
// drag_parameters, solver_settings. No timestamps, paths or thread counts: tables stay byte-reproducible.
std::map<std::string, std::string> table_metadata(const ModelSpec& spec, const SolverSettings& s,
                                                  const std::string& hash);

// What the builder reports ~10 times a second (and once at the end), on the thread that called build_table.
struct BuildProgress {
  size_t done = 0;           // grid nodes finished, resumed ones included
  size_t total = 0;          // grid nodes in the table
  size_t resumed = 0;        // grid nodes taken from the checkpoint at start
  double elapsed_s = 0.0;    // since this run started solving (after loading and the scene build)
  bool stopping = false;     // a stop was requested; in-flight directions are finishing
  bool final = false;        // last report of this run
};

struct BuildConfig {
  Grid grid;
  std::filesystem::path output;      // the .exr table; the checkpoint is checkpoint_path(output)
  int threads = 0;                   // 0 = every core
  bool resume = false;               // continue from the checkpoint if there is one
  double checkpoint_interval_s = 5.0;  // at least this often (and never more than 5% of the time goes to writing)
  double progress_interval_s = 0.1;
  const std::atomic<bool>* stop = nullptr;  // set (e.g. by a signal handler) to stop cleanly and checkpoint
  std::function<void(const BuildProgress&)> progress;
};

struct BuildOutcome {
  bool complete = false;     // the table was written and the checkpoint removed
  size_t done = 0, total = 0;  // grid nodes
  size_t resumed = 0;        // grid nodes taken from a checkpoint
  size_t solved = 0;         // unique directions solved in this run
  size_t tolerance_not_met = 0;  // of those, directions whose error estimate missed the tolerance
  double seconds = 0.0;
  std::filesystem::path checkpoint;  // where progress was saved when !complete
};

// FILE.exr -> FILE.exr.partial
std::filesystem::path checkpoint_path(const std::filesystem::path& output);

// Builds the table of `geometry` for `settings` (settings.parallel is forced off: parallelism is over directions)
// and writes it to cfg.output atomically. Returns complete = false when cfg.stop was set; the checkpoint then
// holds every finished direction. Throws InputError on a bad grid, an unusable or mismatched checkpoint, or a
// file that cannot be written; a checkpoint is written first whenever any direction finished.
BuildOutcome build_table(const Geometry& geometry, SolverSettings settings, const BuildConfig& cfg);

}  // namespace facetray
