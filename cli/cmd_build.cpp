// `facetray build MODEL --step DEG --out FILE.exr [--shard K/N] [--threads N] [--resume] [--basis]
// [--rate-derivatives]`: the attitude table (docs/building-tables.md), one shard of it, or under mpirun one table
// over every rank (docs/cluster.md).
// Ctrl-C / SIGTERM stop cleanly with a checkpoint and exit status 130 / 143.
#include <atomic>
#include <csignal>
#include <iostream>
#include <sstream>

#include <unistd.h>

#include "cli/command.hpp"
#include "cli/ray_options.hpp"
#include "geometry/geometry.hpp"
#include "builder/progress.hpp"
#include "builder/build.hpp"
#include "builder/mpi_build.hpp"
#include "tables/input_error.hpp"
#include "tables/text_io.hpp"

namespace facetray::cli {
namespace {

struct BuildOptions {
  std::string model;
  std::string out;
  std::string shard;  // "K/N", empty for the whole table
  double step = 0.0, az_step = 0.0, el_step = 0.0;
  int threads = 0;
  bool resume = false;
  bool basis = false;
  bool rate_derivatives = false;  // the 18 drag_rate.* channels (docs/table-format.md)
  bool quiet = false;
  RayOptions rays;
  double checkpoint_interval = 5.0;
};

// Set by the signal handler; lock-free atomic stores are async-signal-safe.
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};  // the signal that asked for the stop: the exit status is 128 + it
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);
extern "C" void on_stop_signal(int sig) {
  g_signal.store(sig, std::memory_order_relaxed);
  g_stop.store(true, std::memory_order_relaxed);
}

// SIGINT / SIGTERM request a clean stop during the build; SA_RESETHAND: a second Ctrl-C kills at once (the last
// periodic checkpoint still resumes).
class StopSignals {
 public:
  StopSignals() {
    g_stop.store(false);
    g_signal.store(0);
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND | SA_RESTART;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

// The command line that continues this build (options that change the result, then --resume).
std::string resume_command(const BuildOptions& o) {
  std::string c = "facetray build " + o.model;
  if (o.step > 0.0) c += " --step " + text::shortest(o.step);
  if (o.az_step > 0.0) c += " --az-step " + text::shortest(o.az_step);
  if (o.el_step > 0.0) c += " --el-step " + text::shortest(o.el_step);
  if (!o.shard.empty()) c += " --shard " + o.shard;
  c += " --out " + o.out;
  if (o.basis) c += " --basis";
  if (o.rate_derivatives) c += " --rate-derivatives";
  return c + ray_options_text(o.rays) + " --resume";
}

Grid grid_from(const BuildOptions& o) {
  if (o.step <= 0.0 && (o.az_step <= 0.0 || o.el_step <= 0.0))
    throw InputError("build: give the grid step with --step DEG (or both --az-step and --el-step)");
  Grid g;
  g.az_step_deg = o.az_step > 0.0 ? o.az_step : o.step;
  g.el_step_deg = o.el_step > 0.0 ? o.el_step : o.step;
  const char* az_flag = o.az_step > 0.0 ? "--az-step" : "--step";
  const char* el_flag = o.el_step > 0.0 ? "--el-step" : "--step";
  auto divides = [](double range, double step) {
    Grid t;
    t.az_step_deg = range == 360.0 ? step : 360.0;
    t.el_step_deg = range == 180.0 ? step : 180.0;
    return t.valid() && step >= kMinGridStepDeg;
  };
  if (!divides(360.0, g.az_step_deg))
    throw InputError(std::string("build: ") + az_flag + " " + text::shortest(g.az_step_deg) +
                     ": the azimuth step must divide 360 deg and be at least " + text::shortest(kMinGridStepDeg) + " deg");
  if (!divides(180.0, g.el_step_deg))
    throw InputError(std::string("build: ") + el_flag + " " + text::shortest(g.el_step_deg) +
                     ": the elevation step must divide 180 deg and be at least " + text::shortest(kMinGridStepDeg) + " deg");
  return g;
}

void announce(const BuildOptions& o, const ModelSpec& spec, const Grid& grid, const ShardSpec& shard, int ranks) {
  const GridNodes nodes(grid);
  std::cerr << "build: " << spec.name << ": " << grid.n_az() << " x " << grid.n_el() << " = " << grid.size()
            << " directions (" << nodes.unique_count() << " to solve; the poles and +-180 deg repeat), "
            << table_channels(spec, o.basis, o.rate_derivatives).size() << " channels -> " << o.out
            << (shard.active() ? " (shard " + shard.text() + ", for `facetray merge`)" : "")
            << (ranks > 1 ? " on " + std::to_string(ranks) + " MPI ranks" : "") << "\n";
}

void finish(const BuildOptions& o, const Grid& grid, const ShardSpec& shard, const BuildOutcome& r) {
  if (!r.complete) {
    std::cerr << "build: interrupted: " << r.done << "/" << r.total << " directions saved in "
              << r.checkpoint.string() << "\nbuild: to continue, run: " << resume_command(o) << "\n";
    // 128 + the signal (130 for Ctrl-C, 143 for SIGTERM), returned quietly by main() after every destructor ran.
    const int sig = g_signal.load();
    throw CLI::RuntimeError(128 + (sig > 0 ? sig : SIGINT));
  }
  if (r.tolerance_not_met > 0)
    std::cerr << "facetray: warning: " << r.tolerance_not_met << " of the " << r.solved
              << " directions solved did not meet the tolerance at the finest pixel allowed; their `error` "
                 "channel holds the estimate reached\n";
  if (!o.quiet)
    std::cerr << "build: wrote " << o.out << " ("
              << (shard.active() ? "shard " + shard.text() + ": " + std::to_string(r.total) + " of the "
                                 : std::string())
              << grid.n_az() << " x " << grid.n_el() << " directions, " << r.solved << " solved in this run) in "
              << format_duration(r.seconds) << "\n";
}

void run(const BuildOptions& o) {
  const Grid grid = grid_from(o);
  const ShardSpec shard = o.shard.empty() ? ShardSpec{} : parse_shard(o.shard);
  if (o.threads < 0) throw InputError("build: --threads " + std::to_string(o.threads) + ": expected 0 (all) or more");
  if (!(o.checkpoint_interval > 0.0))
    throw InputError("build: --checkpoint-interval: expected a positive number of seconds");

  BuildConfig cfg;
  cfg.grid = grid;
  cfg.output = o.out;
  cfg.shard = shard;
  cfg.threads = o.threads;
  cfg.resume = o.resume;
  cfg.checkpoint_interval_s = o.checkpoint_interval;
  cfg.stop = &g_stop;
  ProgressPrinter printer(std::cerr, ::isatty(STDERR_FILENO) == 1);
  bool first = true;
  auto progress = [&](const BuildProgress& p) {
    if (first && p.resumed > 0)
      std::cerr << "build: resuming: " << p.resumed << "/" << p.total << " directions from the checkpoint\n";
    first = false;
    printer(p);
  };
  if (!o.quiet) cfg.progress = progress;

  if (launched_ranks() > 1) {  // under mpirun: one table over every rank; only rank 0 speaks
    const MpiSession mpi;
    if (mpi.rank() != 0) cfg.progress = nullptr;
    auto setup = [&] {
      RankSetup rs;
      rs.geometry = std::make_unique<Geometry>(load_geometry(o.model));
      rs.settings = solver_settings(rs.geometry->spec, o.rays);
      rs.settings.basis = o.basis;
      rs.settings.rate_derivatives = o.rate_derivatives;
      if (mpi.rank() == 0) {
        for (const auto& w : rs.geometry->warnings) std::cerr << "facetray: warning: " << w << "\n";
        if (!o.quiet) announce(o, rs.geometry->spec, grid, shard, mpi.size());
      }
      return rs;
    };
    BuildOutcome r;
    try {
      const StopSignals signals;
      r = build_table_mpi(mpi, setup, cfg);
    } catch (const RankExit& e) {
      throw CLI::RuntimeError(e.status);
    }
    if (mpi.rank() == 0) finish(o, grid, shard, r);
    return;
  }

  const Geometry geometry = load_geometry(o.model);
  SolverSettings settings = solver_settings(geometry.spec, o.rays);
  settings.basis = o.basis;
  settings.rate_derivatives = o.rate_derivatives;
  for (const auto& w : geometry.warnings) std::cerr << "facetray: warning: " << w << "\n";
  if (!o.quiet) announce(o, geometry.spec, grid, shard, 1);
  BuildOutcome r;
  {
    const StopSignals signals;
    r = build_table(geometry, settings, cfg);
  }
  finish(o, grid, shard, r);
}

const Command build_command("build", "Build the attitude table of a model over an azimuth x elevation grid",
                            [](CLI::App& sub) {
  auto o = std::make_shared<BuildOptions>();
  sub.add_option("MODEL", o->model, "Model TOML file, or a bare mesh file")->required();
  sub.add_option("--step", o->step, "Grid step in degrees for azimuth and elevation (must divide 360 and 180)");
  sub.add_option("--az-step", o->az_step, "Azimuth step in degrees (overrides --step; must divide 360)");
  sub.add_option("--el-step", o->el_step, "Elevation step in degrees (overrides --step; must divide 180)");
  sub.add_option("--out", o->out, "Output table file (.exr), or with --shard the shard file; its checkpoint is "
                 "FILE.partial")->required();
  sub.add_option("--shard", o->shard, "K/N: build only shard K (0-based) of N, for `facetray merge` "
                 "(docs/cluster.md)");
  sub.add_option("--threads", o->threads, "Worker threads (0 = every core; under mpirun, per rank: the cores "
                 "divided by the ranks on the machine)");
  sub.add_flag("--resume", o->resume, "Continue from the checkpoint FILE.partial left by an interrupted build");
  sub.add_flag("--basis", o->basis, "Also store per-material basis channels (recombine for new coefficients)");
  sub.add_flag("--rate-derivatives", o->rate_derivatives,
               "Also store the 18 drag_rate.* channels: d(F/q) and d(T/q) per unit omega / V (aerodynamic damping)");
  add_ray_options(sub, o->rays);
  sub.add_option("--checkpoint-interval", o->checkpoint_interval, "Seconds between checkpoints (default 5)");
  sub.add_flag("--quiet", o->quiet, "No progress output");
  sub.callback([o] { run(*o); });
});

}  // namespace
}  // namespace facetray::cli
