// Benchmarks 2 and 4: attitude-table build time, throughput and accuracy reached; thread scaling.
//
// build_table (builder/build.hpp) runs exactly as `facetray build` does, checkpoints included. Without
// --full each model is built on the finest grid of a fixed list whose estimated time fits a budget, and the
// 1 deg time is extrapolated from the measured direction rate (labelled so); --full builds the 1 deg table.
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <thread>

#include "bench/common.hpp"
#include "solver/solver.hpp"
#include "builder/build.hpp"
#include "tables/exr_io.hpp"

using namespace facetray;
using namespace facetray::bench;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr size_t kOneDegreeNodes = 65'341;   // 361 x 181 grid nodes
constexpr int kPilot = 8;                     // directions timed to choose the grid
const size_t kOneDegreeUnique = GridNodes(Grid{1.0, 1.0}).unique_count();

struct Pilot {
  double wall_per_dir = 0, cpu_per_dir = 0;
  std::vector<DirectionResult> results;
};

// A few directions solved as the builder solves them (serial solves, directions in parallel).
Pilot pilot(const Solver& solver, int n) {
  const auto dirs = fibonacci_directions(n);
  Pilot p;
  p.results.resize(dirs.size());
  const double t0 = now_s(), c0 = cpu_s();
  tbb::parallel_for(size_t(0), dirs.size(), [&](size_t i) { p.results[i] = solver.solve(dirs[i]); },
                    tbb::simple_partitioner());
  p.wall_per_dir = (now_s() - t0) / n;
  p.cpu_per_dir = (cpu_s() - c0) / n;
  return p;
}

// The finest grid (steps divide 360 and 180) whose estimated build fits the budget; 1 deg under --full;
// 0 when not even a 30 deg grid fits (the pilot directions then stand for the build).
double pick_step(double s_per_dir, double budget_s, bool full) {
  if (full) return 1.0;
  for (double step : {1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 9.0, 10.0, 12.0, 15.0, 18.0, 20.0, 30.0})
    if (GridNodes(Grid{step, step}).unique_count() * s_per_dir <= budget_s) return step;
  return 0.0;
}

struct Accuracy {
  double srp_max = 0, srp_mean = 0, drag_max = 0, drag_mean = 0;
};

// The solver's own error estimates (3 sigma, absolute) over |F| at every grid node of the built table.
Accuracy table_accuracy(const fs::path& file) {
  const TableData t = read_exr(file);
  auto plane = [&](const std::string& c) { return t.find(c); };
  const float *sf[3], *df[3];
  for (int a = 0; a < 3; ++a) {
    sf[a] = plane(channel::srp_force[a]);
    df[a] = plane(channel::drag_force[a]);
  }
  const float* es = plane(channel::error[0]);
  const float* ed = plane(channel::error[2]);
  Accuracy acc;
  const size_t n = t.grid.size();
  for (size_t i = 0; i < n; ++i) {
    const double fs_ = std::sqrt(double(sf[0][i]) * sf[0][i] + double(sf[1][i]) * sf[1][i] + double(sf[2][i]) * sf[2][i]);
    const double fd = std::sqrt(double(df[0][i]) * df[0][i] + double(df[1][i]) * df[1][i] + double(df[2][i]) * df[2][i]);
    const double rs = fs_ > 0 ? es[i] / fs_ : 0.0, rd = fd > 0 ? ed[i] / fd : 0.0;
    acc.srp_max = std::max(acc.srp_max, rs);
    acc.drag_max = std::max(acc.drag_max, rd);
    acc.srp_mean += rs / n;
    acc.drag_mean += rd / n;
  }
  return acc;
}

Accuracy results_accuracy(const std::vector<DirectionResult>& rs) {
  Accuracy a;
  for (const auto& r : rs) {
    const double es = r.err_srp_force / r.srp.force.norm(), ed = r.err_drag_force / r.drag.force.norm();
    a.srp_max = std::max(a.srp_max, es);
    a.drag_max = std::max(a.drag_max, ed);
    a.srp_mean += es / rs.size();
    a.drag_mean += ed / rs.size();
  }
  return a;
}

struct Build {
  double step = 0, seconds = 0, cpu = 0, rate = 0, cpu_per_dir = 0, extrapolated_s = 0;
  size_t unique = 0;
  Accuracy acc;
};

Build run_build(const Geometry& g, const SolverSettings& s, double step, int threads, double fixed_s,
                const fs::path& work, const std::string& tag) {
  BuildConfig cfg;
  cfg.grid = Grid{step, step};
  cfg.threads = threads;
  fs::create_directories(work / "tables");
  cfg.output = work / "tables" / (tag + ".exr");
  std::error_code ec;
  fs::remove(cfg.output, ec);
  fs::remove(checkpoint_path(cfg.output), ec);
  const double c0 = cpu_s();
  const BuildOutcome out = build_table(g, s, cfg);
  const double cpu = cpu_s() - c0;
  if (!out.complete) throw std::runtime_error(tag + ": build did not complete");
  Build b;
  b.step = step;
  b.seconds = out.seconds;
  b.cpu = cpu;
  b.cpu_per_dir = cpu / std::max<size_t>(1, out.solved);
  b.unique = out.solved;
  // The scene build is a fixed cost; the rest scales with the number of directions.
  b.rate = out.solved / std::max(out.seconds - fixed_s, 0.5 * out.seconds);
  b.extrapolated_s = fixed_s + kOneDegreeUnique / b.rate;
  b.acc = table_accuracy(cfg.output);
  fs::remove(cfg.output, ec);
  return b;
}

json build_json(const Build& b, bool measured_1deg) {
  return {{"grid_step_deg", b.step},
          {"unique_directions", b.unique},
          {"seconds", b.seconds},
          {"cpu_seconds", b.cpu},
          {"cpu_seconds_per_direction", b.cpu_per_dir},
          {"directions_per_s", b.rate},
          {"one_degree_seconds", measured_1deg ? b.seconds : b.extrapolated_s},
          {"one_degree_is_extrapolated", !measured_1deg},
          {"error_srp_force_rel_max", b.acc.srp_max},
          {"error_srp_force_rel_mean", b.acc.srp_mean},
          {"error_drag_force_rel_max", b.acc.drag_max},
          {"error_drag_force_rel_mean", b.acc.drag_mean}};
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse_options(argc, argv);
    const auto names = models_or(o, {"aquarius", "sample-100k", "sample-1m"});
    const double budget = o.full ? 1e30 : 40.0;  // seconds per measured build without --full
    json result;
    result["machine"] = machine_info();
    result["one_degree_nodes"] = kOneDegreeNodes;
    result["one_degree_unique_directions"] = kOneDegreeUnique;
    const int cores = int(std::thread::hardware_concurrency());
    TextTable builds({"model", "settings", "triangles", "grid", "dirs", "build s", "CPU s", "dirs/s", "1 deg s", "",
                      "1 deg s (CPU)", "srp err max", "srp err mean", "drag err max", "drag err mean"});
    TextTable scaling({"model", "grid", "threads", "dirs/s", "speed-up", "efficiency", "CPU ms/dir", "CPU efficiency"});
    for (const std::string& name : names) {
      const ModelRef m = model_ref(name, o.work);
      const Geometry g = load_geometry(m.path);
      const SolverSettings base = settings_from_model(g.spec);
      json jm;
      jm["triangles"] = g.size();
      // Variants: the model's default accuracy, and for Aquarius tolerance 1e-2, the cheapest tolerance whose
      // true mean force error bench_accuracy measures below the 0.1 % of goal P2 (docs/performance.md).
      std::vector<std::pair<std::string, SolverSettings>> variants = {{"default", base}};
      if (name == "aquarius") {
        SolverSettings t = base;
        t.tolerance = 1e-2;
        variants.push_back({"tolerance 1e-2", t});
      }
      for (const auto& [label, settings] : variants) {
        double fixed_s = 0;
        Pilot pl;
        {
          const double t0 = now_s();
          SolverSettings serial = settings;
          serial.parallel = false;
          const Solver solver(g, serial);
          fixed_s = now_s() - t0;
          pl = pilot(solver, kPilot);
        }
        const double step = pick_step(pl.wall_per_dir, budget, o.full);
        Build b;
        if (step > 0) {
          b = run_build(g, settings, step, o.threads, fixed_s, o.work, name);
        } else {  // too slow for any grid in the budget: the pilot directions are the measurement
          b.unique = pl.results.size();
          b.seconds = pl.wall_per_dir * b.unique;
          b.cpu = pl.cpu_per_dir * b.unique;
          b.cpu_per_dir = pl.cpu_per_dir;
          b.rate = 1.0 / pl.wall_per_dir;
          b.extrapolated_s = fixed_s + kOneDegreeUnique / b.rate;
          b.acc = results_accuracy(pl.results);
        }
        // What the same work would take with every core to itself: CPU seconds spread over the cores.
        const double cpu_1deg = fixed_s + kOneDegreeUnique * b.cpu_per_dir / cores;
        json jb = build_json(b, step == 1.0);
        jb["measured_on"] = step > 0 ? "build_table grid" : "pilot directions only";
        jb["scene_build_s"] = fixed_s;
        jb["pilot_s_per_direction"] = pl.wall_per_dir;
        jb["one_degree_seconds_from_cpu_time"] = cpu_1deg;
        jm["builds"][label] = jb;
        builds.add({name, label, std::to_string(g.size()), step > 0 ? fmt(step, 0) + " deg" : "pilot",
                     std::to_string(b.unique), fmt(b.seconds, 1), fmt(b.cpu, 1), fmt(b.rate, 1),
                     fmt(step == 1.0 ? b.seconds : b.extrapolated_s, 0), step == 1.0 ? "measured" : "extrapolated",
                     fmt(cpu_1deg, 0), sci(b.acc.srp_max), sci(b.acc.srp_mean), sci(b.acc.drag_max),
                     sci(b.acc.drag_mean)});
        // Scaling: the default settings only, on a coarser grid (the one-thread run takes twice as long).
        if (label != "default" || name == "sample-1m") continue;
        const double sstep = pick_step(pl.wall_per_dir * 2.0, budget / 2.0, false);
        if (sstep == 0) continue;
        std::vector<Build> runs;
        for (int threads : {1, 2}) {
          runs.push_back(run_build(g, settings, sstep, threads, fixed_s, o.work, name + "-scaling"));
          const Build& sb = runs.back();
          const double speedup = sb.rate / runs[0].rate, cpu_eff = runs[0].cpu_per_dir / sb.cpu_per_dir;
          jm["scaling"].push_back({{"threads", threads}, {"grid_step_deg", sstep}, {"directions_per_s", sb.rate},
                                   {"cpu_seconds_per_direction", sb.cpu_per_dir}, {"speedup", speedup},
                                   {"efficiency", speedup / threads}, {"cpu_efficiency", cpu_eff}});
          scaling.add({name, fmt(sstep, 0) + " deg", std::to_string(threads), fmt(sb.rate, 1), fmt(speedup, 2),
                       fmt(speedup / threads, 2), fmt(sb.cpu_per_dir * 1e3, 1), fmt(cpu_eff, 2)});
        }
      }
      result["models"][name] = jm;
    }
    builds.print("Table builds, SRP + drag (dirs = unique directions solved; 1 deg = " +
                 std::to_string(kOneDegreeNodes) + " nodes, " + std::to_string(kOneDegreeUnique) +
                 " unique; 1 deg s (CPU) = scene build + CPU time per direction x directions / " +
                 std::to_string(cores) + " cores; errors = solver's reported (4-sigma) estimate / |F| over all nodes)");
    scaling.print("Table-build scaling (efficiency = speed-up / threads; CPU efficiency = CPU time per direction at "
                  "1 thread / at N threads, which ignores time spent waiting for a core)");
    write_json(o.json, result);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_tables: " << e.what() << "\n";
    return 1;
  }
}
