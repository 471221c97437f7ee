// One process's table build: unique directions solved in parallel with TBB, progress and periodic checkpoints on
// the calling thread, then one deterministic write of the table or the shard.
#include "builder/build.hpp"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <ctime>
#include <exception>
#include <mutex>
#include <numeric>
#include <optional>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "builder/build_plan.hpp"
#include "builder/output_lock.hpp"
#include "builder/shard_file.hpp"
#include "facetray/version.hpp"
#include "tables/exr_io.hpp"
#include "tables/input_error.hpp"

namespace facetray {

namespace fs = std::filesystem;

fs::path checkpoint_path(const fs::path& output) {
  fs::path p = output;
  p += ".partial";
  return p;
}

double process_cpu_seconds() {
  timespec t{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

void check_build_config(const BuildConfig& cfg) {
  const Grid& g = cfg.grid;
  if (!g.valid() || g.az_step_deg < kMinGridStepDeg || g.el_step_deg < kMinGridStepDeg) {
    std::ostringstream s;
    s.precision(17);
    s << "grid: azimuth step " << g.az_step_deg << " deg and elevation step " << g.el_step_deg
      << " deg must divide 360 and 180 and be at least " << kMinGridStepDeg << " deg";
    throw InputError(s.str());
  }
  if (cfg.shard.count > 0 && cfg.shard.index >= cfg.shard.count)
    throw InputError("build: shard " + cfg.shard.text() + ": expected K/N with 0 <= K < N");
  if (cfg.output.empty()) throw InputError("build: no output file given");
  const fs::path folder = cfg.output.has_parent_path() ? cfg.output.parent_path() : fs::path(".");
  std::error_code ec;  // paths the OS refuses (too long, say) are bad input, not a filesystem_error
  if (!fs::is_directory(folder, ec))
    throw InputError(cfg.output.string() + ": output folder " + folder.string() + " does not exist");
  if (fs::is_directory(cfg.output, ec)) throw InputError(cfg.output.string() + ": is a folder, expected a file name");
}

BuildPlan plan_build(const Geometry& geometry, const SolverSettings& settings, const Solver& solver,
                     const BuildConfig& cfg) {
  const ModelSpec& spec = geometry.spec;
  BuildPlan p(cfg.grid);
  const size_t U = p.unique();
  p.channels = table_channels(spec, settings.basis, settings.rate_derivatives);
  p.hash = model_hash(spec, settings);
  const std::string scope =
      cfg.shard.active() ? "shard " + cfg.shard.text() + "; " + kPartitionRecipe : std::string(kScopeAll);
  p.header = CheckpointHeader{{FACETRAY_VERSION, p.hash, solver_settings_json(settings), cfg.grid.az_step_deg,
                               cfg.grid.el_step_deg, U, p.channels},
                              scope};
  p.checkpoint = checkpoint_path(cfg.output);

  // The values, their done flags and a checkpoint's serialised copy live in memory together: refuse a grid whose
  // tables could never fit, before allocating (a clear error, not std::bad_alloc).
  const double need = double(U) * (2.0 * (4.0 * double(p.width()) + 1.0));
  const double have = double(::sysconf(_SC_PHYS_PAGES)) * double(::sysconf(_SC_PAGESIZE));
  if (have > 0.0 && need > have) {
    std::ostringstream m;
    m.precision(3);
    m << "build: the grid (az step " << cfg.grid.az_step_deg << " deg, el step " << cfg.grid.el_step_deg << " deg) has "
      << U << " unique directions x " << p.width() << " channels: " << need / 1e9
      << " GB for the values and a checkpoint, more than this machine's " << have / 1e9
      << " GB of memory; choose a coarser --step";
    throw InputError(m.str());
  }
  p.values.assign(U * p.width(), 0.0f);
  p.done.reset(new std::atomic<uint8_t>[U]);
  p.done_at_start.assign(U, 0);
  std::error_code ec;
  if (fs::exists(p.checkpoint, ec)) {
    if (!cfg.resume)
      throw InputError(p.checkpoint.string() + ": a checkpoint of an interrupted build of this " +
                       (cfg.shard.active() ? "shard" : "table") +
                       " exists: resume it (--resume) or delete it to start over");
    Checkpoint cp = read_checkpoint(p.checkpoint);
    check_resumable(cp.header, p.header, p.checkpoint);
    p.values = std::move(cp.values);
    p.done_at_start = std::move(cp.done);
  }

  p.in_scope.assign(U, 1);
  if (cfg.shard.active()) {
    const Tiling tiling(p.nodes);
    const std::vector<uint64_t> cost =
        tile_costs(tiling, [&](size_t u) { return solver.expected_cost(p.nodes.direction(u)); });
    const std::vector<uint32_t> shard_of = assign_shards(cost, cfg.shard.count);
    std::fill(p.in_scope.begin(), p.in_scope.end(), 0);
    for (size_t u : shard_nodes(tiling, shard_of, cfg.shard.index)) p.in_scope[u] = 1;
  }
  for (size_t u = 0; u < U; ++u) {
    p.done[u].store(p.done_at_start[u], std::memory_order_relaxed);
    if (!p.in_scope[u]) continue;
    p.scope_total += p.nodes.multiplicity(u);
    if (p.done_at_start[u]) p.resumed += p.nodes.multiplicity(u);
  }
  return p;
}

void write_build_output(const BuildPlan& p, const Geometry& geometry, const SolverSettings& settings,
                        const BuildConfig& cfg, size_t solved) {
  auto metadata = table_metadata(geometry.spec, settings, p.hash);
  // The finished work is on disk before the output is attempted: if that write fails (a full disk, a lost
  // mount), --resume only has to write the file.
  if (solved > 0) write_checkpoint(p.checkpoint, p.header, p.done.get(), p.values.data());
  try {
    if (cfg.shard.active()) {
      Shard s;
      s.header = ShardHeader{p.header, std::move(metadata), geometry.spec.reference_point, cfg.shard.index,
                             cfg.shard.count, kPartitionRecipe};
      const size_t C = p.width();
      for (size_t u = 0; u < p.unique(); ++u) {
        if (!p.in_scope[u]) continue;
        s.nodes.push_back(u);
        s.values.insert(s.values.end(), p.values.begin() + static_cast<std::ptrdiff_t>(u * C),
                        p.values.begin() + static_cast<std::ptrdiff_t>((u + 1) * C));
      }
      write_shard(cfg.output, s);
    } else {
      write_exr(table_from_unique(p.nodes, p.channels, p.values, std::move(metadata), geometry.spec.reference_point),
                cfg.output);
    }
  } catch (const InputError& e) {
    std::error_code gone;
    throw InputError(std::string(e.what()) + (solved > 0 || fs::exists(p.checkpoint, gone)
                                                  ? "; the finished work is kept in " + p.checkpoint.string() +
                                                        ": --resume writes the file without solving again"
                                                  : std::string()));
  }
  std::error_code ec;
  fs::remove(p.checkpoint, ec);
  fs::path tmp = p.checkpoint;
  tmp += ".tmp";
  fs::remove(tmp, ec);
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

BuildMonitor::BuildMonitor(BuildPlan& plan, const BuildConfig& cfg, const std::atomic<size_t>& nodes_done,
                           const std::atomic<size_t>& solved, bool stopping)
    : plan_(plan), cfg_(cfg), nodes_done_(nodes_done), solved_(solved) {
  progress_.stopping = stopping;
  progress_.total = plan.scope_total;
  progress_.resumed = plan.resumed;
}

bool BuildMonitor::stop_requested() {
  if (!progress_.stopping && cfg_.stop && cfg_.stop->load(std::memory_order_relaxed)) progress_.stopping = true;
  return progress_.stopping;
}

void BuildMonitor::report(bool final) {
  if (!cfg_.progress) return;
  progress_.done = nodes_done_.load(std::memory_order_relaxed);
  progress_.elapsed_s = seconds_since(t_work_);  // the rate counts solving only, not loading and the scene build
  progress_.final = final;
  cfg_.progress(progress_);
}

void BuildMonitor::checkpoint() {
  const Clock::time_point t = Clock::now();
  solved_at_ckpt_ = solved_.load();
  write_checkpoint(plan_.checkpoint, plan_.header, plan_.done.get(), plan_.values.data());
  write_cost_ = seconds_since(t);
  last_ckpt_ = Clock::now();
}

void BuildMonitor::tick() {
  if (seconds_since(last_report_) >= cfg_.progress_interval_s) {
    report(false);
    last_report_ = Clock::now();
  }
  const double interval = std::max(cfg_.checkpoint_interval_s, 20.0 * write_cost_);
  if (!progress_.stopping && seconds_since(last_ckpt_) >= interval && solved_.load() > solved_at_ckpt_) checkpoint();
}

namespace {

// Unique directions in a golden-ratio stride order: every stretch of the work samples the whole sphere, so the
// rate (and the ETA) is representative from the start. Order never changes results.
std::vector<size_t> work_order(const std::vector<uint8_t>& done_flags, const std::vector<uint8_t>& in_scope) {
  const size_t n = done_flags.size();
  size_t stride = std::max<size_t>(1, static_cast<size_t>(0.6180339887498949 * static_cast<double>(n)));
  while (std::gcd(stride, n) != 1) ++stride;
  std::vector<size_t> order;
  order.reserve(n);
  for (size_t k = 0; k < n; ++k) {
    const size_t u = static_cast<size_t>((static_cast<unsigned __int128>(k) * stride) % n);
    if (in_scope[u] && !done_flags[u]) order.push_back(u);
  }
  return order;
}

}  // namespace

BuildOutcome build_table(const Geometry& geometry, SolverSettings settings, const BuildConfig& cfg) {
  const Clock::time_point t0 = Clock::now();
  const double cpu0 = process_cpu_seconds();
  settings.parallel = false;  // parallel over directions; nesting would only oversubscribe
  check_build_config(cfg);
  const OutputLock lock(cfg.output);

  // --threads caps everything from here on, the Embree scene build in the Solver included.
  std::optional<tbb::global_control> cap;
  if (cfg.threads > 0) cap.emplace(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(cfg.threads));

  const Solver solver(geometry, settings);
  BuildPlan plan = plan_build(geometry, settings, solver, cfg);
  const size_t C = plan.width();
  const GridNodes& nodes = plan.nodes;
  const std::vector<size_t> todo = work_order(plan.done_at_start, plan.in_scope);

  // A stop that arrived while the scene was built (a Ctrl-C during loading) starts no work at all.
  std::atomic<bool> cancel{cfg.stop != nullptr && cfg.stop->load()};
  std::atomic<size_t> nodes_done{plan.resumed}, solved{0}, untolerated{0};
  std::exception_ptr error;
  std::mutex m;
  std::condition_variable cv;
  bool finished = false;
  tbb::task_arena arena(cfg.threads > 0 ? cfg.threads : tbb::task_arena::automatic);
  std::thread worker([&] {
    try {
      arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, todo.size()), [&](const tbb::blocked_range<size_t>& r) {
          for (size_t k = r.begin(); k != r.end(); ++k) {
            if (cancel.load(std::memory_order_relaxed)) return;  // in-flight directions finish; no new ones
            const size_t u = todo[k];
            const DirectionResult res = solver.solve(nodes.direction(u));
            if (!res.tolerance_met) untolerated.fetch_add(1, std::memory_order_relaxed);
            direction_values(res, settings.basis, plan.values.data() + u * C, settings.rate_derivatives);
            plan.done[u].store(1, std::memory_order_release);  // publishes the values to the checkpoint writer
            nodes_done.fetch_add(nodes.multiplicity(u), std::memory_order_relaxed);
            solved.fetch_add(1, std::memory_order_relaxed);
          }
        });
      });
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(m);
    finished = true;
    cv.notify_all();
  });

  BuildMonitor monitor(plan, cfg, nodes_done, solved, cancel.load());

  try {
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(m);
        const double wait = std::clamp(cfg.progress_interval_s, 0.01, 0.1);
        if (cv.wait_for(lock, std::chrono::duration<double>(wait), [&] { return finished; })) break;
      }
      if (monitor.stop_requested()) cancel.store(true, std::memory_order_relaxed);
      monitor.tick();
    }
  } catch (...) {
    cancel.store(true);
    worker.join();
    throw;
  }
  worker.join();

  BuildOutcome out;
  out.total = plan.scope_total;
  out.resumed = plan.resumed;
  out.solved = solved.load();
  out.tolerance_not_met = untolerated.load();
  out.done = nodes_done.load();
  out.checkpoint = plan.checkpoint;
  if (error) {
    // Keep what was finished before the failure, then report the failure itself.
    try {
      if (out.solved > 0) write_checkpoint(plan.checkpoint, plan.header, plan.done.get(), plan.values.data());
    } catch (const std::exception&) {
    }
    std::rethrow_exception(error);
  }
  if (out.done < out.total) {  // stopped: every finished direction goes into the checkpoint
    monitor.checkpoint();
    out.seconds = seconds_since(t0);
    out.cpu_seconds = process_cpu_seconds() - cpu0;
    monitor.report(true);
    return out;
  }
  write_build_output(plan, geometry, settings, cfg, out.solved);
  out.complete = true;
  out.seconds = seconds_since(t0);
  out.cpu_seconds = process_cpu_seconds() - cpu0;
  monitor.report(true);
  return out;
}

}  // namespace facetray
