#pragma once
// Inside builder/: what every build path (one process, a shard, MPI rank 0) sets up and finishes the same way,
// so that all of them resume each other's checkpoints and write the same bytes.
#include <atomic>
#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "builder/build.hpp"
#include "builder/checkpoint.hpp"

namespace facetray {

struct BuildPlan {
  explicit BuildPlan(const Grid& grid) : nodes(grid) {}
  GridNodes nodes;
  std::vector<std::string> channels;
  std::string hash;
  CheckpointHeader header;
  std::filesystem::path checkpoint;
  std::vector<uint8_t> in_scope;      // per unique direction: this build makes it
  size_t scope_total = 0;             // grid nodes in scope
  std::vector<float> values;          // unique * channels, direction-major
  std::unique_ptr<std::atomic<uint8_t>[]> done;  // per unique direction
  std::vector<uint8_t> done_at_start;
  size_t resumed = 0;                 // grid nodes in scope taken from the checkpoint
  size_t unique() const { return nodes.unique_count(); }
  size_t width() const { return channels.size(); }
};

// The grid and the output path; InputError before any work.
void check_build_config(const BuildConfig& cfg);

// Hash, header, the scope (every direction, or cfg.shard's by Solver::expected_cost) and the checkpoint, which
// must exist only with cfg.resume and must match.
BuildPlan plan_build(const Geometry& geometry, const SolverSettings& settings, const Solver& solver,
                     const BuildConfig& cfg);

// Writes the table, or the shard file, then removes the checkpoint. On a failed write the checkpoint keeps the
// finished work (a --resume then only writes the file) and the error is rethrown.
void write_build_output(const BuildPlan& plan, const Geometry& geometry, const SolverSettings& settings,
                        const BuildConfig& cfg, size_t solved);

// The calling thread's side of a running build: progress reports every cfg.progress_interval_s and checkpoints
// every cfg.checkpoint_interval_s (stretched so that writing them takes at most ~5 % of the time), from counters
// the solving threads advance.
class BuildMonitor {
 public:
  BuildMonitor(BuildPlan& plan, const BuildConfig& cfg, const std::atomic<size_t>& nodes_done,
               const std::atomic<size_t>& solved, bool stopping);
  // Latches a stop once cfg.stop is set; true from then on.
  bool stop_requested();
  bool stopping() const { return progress_.stopping; }
  // A report and a checkpoint, each when due (no checkpoint once stopping).
  void tick();
  void report(bool final);
  void checkpoint();

 private:
  using Clock = std::chrono::steady_clock;
  BuildPlan& plan_;
  const BuildConfig& cfg_;
  const std::atomic<size_t>& nodes_done_;
  const std::atomic<size_t>& solved_;
  BuildProgress progress_;
  Clock::time_point t_work_ = Clock::now(), last_ckpt_ = Clock::now(), last_report_ = Clock::now() - std::chrono::hours(1);
  double write_cost_ = 0.0;
  size_t solved_at_ckpt_ = 0;
};

// CPU time of this process, every thread (s).
double process_cpu_seconds();

}  // namespace facetray
