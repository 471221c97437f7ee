// Benchmark: `simulate`'s cost per simulated orbit (issue 14's target: one orbit at 1 s output with SRP + drag +
// gravity gradient + magnetic in <= 1 s on one core, table lookups <= 30 % of it).
//
// The table is a 1 deg grid (65,341 nodes, the size a real build writes) of smooth synthetic values, written to
// EXR and read back, so the lookups are the users' (their cost does not depend on the values). The run is the
// library's (dynamics::run_simulation, what the command calls), CSV writing excluded. The lookups' share is their
// count in the run times the cost of one srp + drag lookup timed alone on the run's own directions.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "bench/common.hpp"
#include "dynamics/simulation.hpp"
#include "environment/atmosphere.hpp"
#include "environment/epoch.hpp"
#include "environment/orbit.hpp"
#include "environment/sun.hpp"
#include "tables/exr_io.hpp"
#include "tables/table.hpp"

using namespace facetray;
using namespace facetray::bench;
namespace fs = std::filesystem;

namespace {


struct Case {
  std::string name, atmosphere, sources;
  double step;
  bool damping = false;  // a table with drag_rate.* channels: the damping term looks up 9 more planes
};

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse_options(argc, argv);
    fs::create_directories(o.work);
    const fs::path table_path = o.work / "simulate-synthetic-1deg.exr";
    write_synthetic_table(table_path, 1e-2, Eigen::Vector3d::Zero());
    const Table rigid = Table::load(table_path);
    const fs::path rate_path = o.work / "simulate-synthetic-1deg-rate.exr";
    write_synthetic_table(rate_path, 1e-2, Eigen::Vector3d::Zero(), true);
    const Table with_rate = Table::load(rate_path);
    const env::Epoch epoch = env::parse_epoch("2026-03-20T00:00:00", "epoch");
    env::KeplerElements el;
    el.a = env::kEarthRadius + 500e3;
    el.i = 51.6 * env::kDeg;
    el.epoch = epoch;
    const env::KeplerOrbit orbit(el, false);
    const env::SunModel sun = env::SunModel::ephemeris(epoch);
    const int rounds = o.full ? 10 : 3;

    const std::vector<Case> cases = {
        {"srp+drag+gg+mag, exponential, 1 s output", "exponential", "srp,drag,gg,mag", 1.0},
        {"srp+drag+gg+mag, NRLMSISE-00, 1 s output", "nrlmsise00", "srp,drag,gg,mag", 1.0},
        {"all six sources, exponential, 1 s output", "exponential", "all", 1.0},
        {"srp+drag+gg+mag, exponential, 10 s output", "exponential", "srp,drag,gg,mag", 10.0},
        {"srp+drag+gg+mag + damping, exponential, 1 s output", "exponential", "srp,drag,gg,mag", 1.0, true},
    };
    nlohmann::json result;
    result["machine"] = machine_info();
    result["table"] = {{"grid_deg", 1.0}, {"nodes", rigid.grid().size()}};
    TextTable t({"case", "s per orbit (wall)", "CPU s", "steps", "torque evals", "rows", "lookups", "lookup share"});
    for (const Case& c : cases) {
      const auto atmosphere = env::make_atmosphere(c.atmosphere, "atmosphere");
      const Table& table = c.damping ? with_rate : rigid;
      dyn::SimulationInputs in;
      in.loads.table = &table;
      in.loads.orbit = &orbit;
      in.loads.sun = &sun;
      in.loads.atmosphere = atmosphere.get();
      in.loads.dipole = Eigen::Vector3d(0.1, 0.0, 0.05);
      in.body.inertia = Eigen::Vector3d(100.0, 120.0, 80.0).asDiagonal();
      in.duration = orbit.period();
      dyn::SimulationSettings s;
      s.initial_attitude = "nadir";
      s.initial_rate = Eigen::Vector3d(1e-3, -2e-3, 5e-4);  // a slow tumble: the directions sweep the table
      s.step = c.step;
      s.enabled.fill(c.sources == "all");
      if (c.sources != "all")
        for (auto src : {dyn::Source::srp, dyn::Source::drag, dyn::Source::gravity_gradient, dyn::Source::magnetic})
          s.enabled[static_cast<int>(src)] = true;
      double best = INFINITY, best_cpu = INFINITY;
      dyn::SimulateResult r;
      for (int k = 0; k < rounds; ++k) {
        const double w0 = now_s(), c0 = cpu_s();
        r = dyn::run_simulation(in, s);
        best = std::min(best, now_s() - w0);
        best_cpu = std::min(best_cpu, cpu_s() - c0);
      }
      // Each torque evaluation and each recorded row looks up srp and drag once (albedo and IR one more srp).
      const double per_eval = c.sources == "all" ? 3.0 : 2.0;
      const double lookups = per_eval * double(r.evaluations + static_cast<long long>(r.rows.size()));
      std::vector<Eigen::Vector3d> dirs;
      for (const auto& row : r.rows) dirs.push_back(row.state.q_bn.conjugate() * Eigen::Vector3d(0.3, 0.8, -0.5));
      const int reps = 50;
      double sink = 0.0;
      const double l0 = now_s();
      for (int k = 0; k < reps; ++k)
        for (const auto& d : dirs) sink += table.srp(d).force.x() + table.drag(d).torque.y();
      const double per_pair = (now_s() - l0) / (reps * double(dirs.size()));
      double share = 0.5 * lookups * per_pair / best;  // a pair is two lookups
      if (c.damping) {  // one drag_rate() per evaluation and row, timed alone the same way
        const double r0 = now_s();
        for (int k = 0; k < reps; ++k)
          for (const auto& d : dirs) sink += table.drag_rate(d).torque(1, 1);
        const double per_rate = (now_s() - r0) / (reps * double(dirs.size()));
        share += double(r.evaluations + static_cast<long long>(r.rows.size())) * per_rate / best;
      }
      if (sink == 42.0) std::cerr << "";  // keeps the timed loops
      result["cases"][c.name] = {{"wall_s_per_orbit", best},   {"cpu_s_per_orbit", best_cpu},
                                 {"steps", r.steps},           {"torque_evaluations", r.evaluations},
                                 {"rows", r.rows.size()},      {"lookups", lookups},
                                 {"srp_drag_pair_s", per_pair}, {"lookup_share", share},
                                 {"rounds", rounds}};
      t.add({c.name, fmt(best, 3), fmt(best_cpu, 3), fmt(double(r.steps), 0), fmt(double(r.evaluations), 0),
             fmt(double(r.rows.size()), 0), fmt(lookups, 0), fmt(100.0 * share, 1) + " %"});
    }
    t.print("simulate: one orbit (500 km, 51.6 deg), nadir start with a slow tumble, 1 deg table, best of " +
            std::to_string(rounds));
    write_json(o.json, result);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_simulate: " << e.what() << "\n";
    return 1;
  }
}
