// `facetray build MODEL --step DEG --out FILE.exr [--threads N] [--resume] [--basis]`: the attitude table
// (docs/building-tables.md). Ctrl-C / SIGTERM stop cleanly with a checkpoint and exit status 130.
#include <atomic>
#include <csignal>
#include <iostream>
#include <sstream>

#include <unistd.h>

#include "cli/command.hpp"
#include "cli/ray_options.hpp"
#include "geometry/geometry.hpp"
#include "solver/progress.hpp"
#include "solver/table_builder.hpp"
#include "tables/input_error.hpp"
#include "tables/text_io.hpp"

namespace facetray::cli {
namespace {

struct BuildOptions {
  std::string model;
  std::string out;
  double step = 0.0, az_step = 0.0, el_step = 0.0;
  int threads = 0;
  bool resume = false;
  bool basis = false;
  bool quiet = false;
  RayOptions rays;
  double checkpoint_interval = 5.0;
};

// Set by the signal handler; a lock-free atomic store is async-signal-safe.
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);
extern "C" void on_stop_signal(int) { g_stop.store(true, std::memory_order_relaxed); }

// SIGINT / SIGTERM request a clean stop during the build; SA_RESETHAND: a second Ctrl-C kills at once (the last
// periodic checkpoint still resumes).
class StopSignals {
 public:
  StopSignals() {
    g_stop.store(false);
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
  c += " --out " + o.out;
  if (o.basis) c += " --basis";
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

void run(const BuildOptions& o) {
  const Grid grid = grid_from(o);
  if (o.threads < 0) throw InputError("build: --threads " + std::to_string(o.threads) + ": expected 0 (all) or more");
  if (!(o.checkpoint_interval > 0.0))
    throw InputError("build: --checkpoint-interval: expected a positive number of seconds");
  const Geometry geometry = load_geometry(o.model);
  SolverSettings settings = solver_settings(geometry.spec, o.rays);
  settings.basis = o.basis;
  for (const auto& w : geometry.warnings) std::cerr << "facetray: warning: " << w << "\n";

  BuildConfig cfg;
  cfg.grid = grid;
  cfg.output = o.out;
  cfg.threads = o.threads;
  cfg.resume = o.resume;
  cfg.checkpoint_interval_s = o.checkpoint_interval;
  cfg.stop = &g_stop;
  ProgressPrinter printer(std::cerr, ::isatty(STDERR_FILENO) == 1);
  bool first = true;
  if (!o.quiet) {
    const GridNodes nodes(grid);
    std::cerr << "build: " << geometry.spec.name << ": " << grid.n_az() << " x " << grid.n_el() << " = "
              << grid.size() << " directions (" << nodes.unique_count() << " to solve; the poles and +-180 deg"
              << " repeat), " << table_channels(geometry.spec, o.basis).size() << " channels -> " << o.out << "\n";
    cfg.progress = [&](const BuildProgress& p) {
      if (first && p.resumed > 0)
        std::cerr << "build: resuming: " << p.resumed << "/" << p.total << " directions from the checkpoint\n";
      first = false;
      printer(p);
    };
  }

  BuildOutcome r;
  {
    const StopSignals signals;
    r = build_table(geometry, settings, cfg);
  }
  if (!r.complete) {
    std::cerr << "build: interrupted: " << r.done << "/" << r.total << " directions saved in "
              << r.checkpoint.string() << "\nbuild: to continue, run: " << resume_command(o) << "\n";
    throw CLI::RuntimeError(130);  // main() returns 130 quietly, after every destructor has run
  }
  if (r.tolerance_not_met > 0)
    std::cerr << "facetray: warning: " << r.tolerance_not_met << " of the " << r.solved
              << " directions solved did not meet the tolerance at the finest pixel allowed; their `error` "
                 "channel holds the estimate reached\n";
  if (!o.quiet)
    std::cerr << "build: wrote " << o.out << " (" << grid.n_az() << " x " << grid.n_el() << " directions, "
              << r.solved << " solved in this run) in " << format_duration(r.seconds) << "\n";
}

const Command build_command("build", "Build the attitude table of a model over an azimuth x elevation grid",
                            [](CLI::App& sub) {
  auto o = std::make_shared<BuildOptions>();
  sub.add_option("MODEL", o->model, "Model TOML file, or a bare mesh file")->required();
  sub.add_option("--step", o->step, "Grid step in degrees for azimuth and elevation (must divide 360 and 180)");
  sub.add_option("--az-step", o->az_step, "Azimuth step in degrees (overrides --step; must divide 360)");
  sub.add_option("--el-step", o->el_step, "Elevation step in degrees (overrides --step; must divide 180)");
  sub.add_option("--out", o->out, "Output table file (.exr); its checkpoint is FILE.partial")->required();
  sub.add_option("--threads", o->threads, "Worker threads (0 = every core)");
  sub.add_flag("--resume", o->resume, "Continue from the checkpoint FILE.partial left by an interrupted build");
  sub.add_flag("--basis", o->basis, "Also store per-material basis channels (recombine for new coefficients)");
  add_ray_options(sub, o->rays);
  sub.add_option("--checkpoint-interval", o->checkpoint_interval, "Seconds between checkpoints (default 5)");
  sub.add_flag("--quiet", o->quiet, "No progress output");
  sub.callback([o] { run(*o); });
});

}  // namespace
}  // namespace facetray::cli
