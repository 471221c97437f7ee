#pragma once
// The attitude-table build (docs/building-tables.md, docs/cluster.md): solves the unique directions of an az x el
// grid in parallel, checkpoints its progress so any interruption can be resumed, and writes a deterministic EXR
// table, or with a shard one part of it for `merge`.
#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>

#include "builder/partition.hpp"
#include "geometry/geometry.hpp"
#include "solver/solver.hpp"
#include "solver/table_builder.hpp"

namespace facetray {

// What the builder reports ~10 times a second (and once at the end), on the thread that called build_table.
struct BuildProgress {
  size_t done = 0;           // grid nodes finished, resumed ones included
  size_t total = 0;          // grid nodes this build makes (the table's, or its shard's)
  size_t resumed = 0;        // grid nodes taken from the checkpoint at start
  double elapsed_s = 0.0;    // since this run started solving (after loading and the scene build)
  bool stopping = false;     // a stop was requested; in-flight directions are finishing
  bool final = false;        // last report of this run
};

struct BuildConfig {
  Grid grid;
  std::filesystem::path output;      // the .exr table, or the shard file; the checkpoint is checkpoint_path(output)
  ShardSpec shard;                   // inactive: the whole table
  int threads = 0;                   // 0 = every core
  bool resume = false;               // continue from the checkpoint if there is one
  double checkpoint_interval_s = 5.0;  // at least this often (and never more than 5% of the time goes to writing)
  double progress_interval_s = 0.1;
  const std::atomic<bool>* stop = nullptr;  // set (e.g. by a signal handler) to stop cleanly and checkpoint
  std::function<void(const BuildProgress&)> progress;
};

struct BuildOutcome {
  bool complete = false;     // the output was written and the checkpoint removed
  size_t done = 0, total = 0;  // grid nodes
  size_t resumed = 0;        // grid nodes taken from a checkpoint
  size_t solved = 0;         // unique directions solved in this run
  size_t tolerance_not_met = 0;  // of those, directions whose error estimate missed the tolerance
  double seconds = 0.0;
  double cpu_seconds = 0.0;  // this process's CPU time over the whole call
  std::filesystem::path checkpoint;  // where progress was saved when !complete
};

// FILE.exr -> FILE.exr.partial
std::filesystem::path checkpoint_path(const std::filesystem::path& output);

// Builds the table (or cfg.shard of it) of `geometry` for `settings` (settings.parallel is forced off:
// parallelism is over directions) and writes cfg.output atomically. Returns complete = false when cfg.stop was
// set; the checkpoint then holds every finished direction. Throws InputError on a bad grid, an unusable or
// mismatched checkpoint, or a file that cannot be written; a checkpoint is written first whenever any direction
// finished.
BuildOutcome build_table(const Geometry& geometry, SolverSettings settings, const BuildConfig& cfg);

}  // namespace facetray
