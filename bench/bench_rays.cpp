// Benchmark 1: ray throughput of the solver against raw Embree over the same rays (docs/performance.md).
//
// For each mesh, on the same directions and the same thread count, interleaved round by round so that the
// machine's noise hits every variant alike:
//   raw first-hit, disc       rtcIntersect16 over the solver's phase-1 grid on the whole disc (the classic rays);
//   raw first-hit, footprint  the same over the packets the solver's footprint keeps (the limit for its rays);
//   raw all-hits, footprint   those rays with the exact sum's collect-every-hit context filter, nothing else;
//   solver uniform first-hit  Solver::solve, first-hit, max_depth 0: exactly the footprint rays, plus the hit work;
//   solver adaptive (auto)    Solver::solve as configured (auto method, refinement on): its own ray count.
// Two layouts: "table" = TBB over directions, each direction serial (how build_table runs), and "solve" = one
// direction at a time, TBB over tiles inside it (how `facetray solve` runs).
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <iostream>
#include <memory>
#include <optional>

#include "bench/common.hpp"
#include "bench/ray_grid.hpp"
#include "geometry/scene.hpp"
#include "solver/solver.hpp"

using namespace facetray;
using namespace facetray::bench;
using nlohmann::json;

namespace {

struct Variant {
  std::string name;
  std::vector<double> seconds;  // one per round
  std::vector<double> cpu;      // CPU seconds, one per round
  uint64_t rays = 0;            // per round (identical every round: the rays are deterministic)
  uint64_t hits = 0;
  double best() const { return *std::min_element(seconds.begin(), seconds.end()); }
  double median() const {
    std::vector<double> s = seconds;
    std::sort(s.begin(), s.end());
    return s[s.size() / 2];
  }
  double mrays() const { return rays / best() * 1e-6; }
  double mrays_cpu() const { return rays / *std::min_element(cpu.begin(), cpu.end()) * 1e-6; }
};

// Runs fn(direction index) over all directions: in parallel across directions (table layout) or serially.
// Returns wall seconds; adds the CPU seconds used to `cpu`.
template <class Fn>
double timed(size_t n, bool across, Fn&& fn, double* cpu = nullptr) {
  const double t0 = now_s(), c0 = cpu_s();
  if (across) {
    tbb::parallel_for(size_t(0), n, [&](size_t i) { fn(i); }, tbb::simple_partitioner());
  } else {
    for (size_t i = 0; i < n; ++i) fn(i);
  }
  if (cpu) *cpu = cpu_s() - c0;
  return now_s() - t0;
}

json run_layout(const Geometry& g, const Scene& raw_scene, const SolverSettings& base,
                const std::vector<Eigen::Vector3d>& dirs, bool across, int rounds, TextTable& table,
                const std::string& model) {
  SolverSettings s_uni = base, s_ada = base;
  s_uni.parallel = s_ada.parallel = !across;
  s_uni.adaptive = false;
  s_uni.method = SolverMethod::first_hit;  // no probe pass: exactly the footprint grid's rays
  const Solver uniform(g, s_uni), adaptive(g, s_ada);
  const Footprint footprint(g);
  const double pixel = base.pixel;
  const bool inner = !across;  // raw: TBB over tiles only when the solver does the same

  // raw first-hit over the whole disc is what the classic array casts; over the footprint, the solver's own rays.
  std::vector<Variant> v = {{"raw first-hit, disc"}, {"raw first-hit, footprint"}, {"raw all-hits, footprint"},
                            {"solver uniform first-hit"}, {"solver adaptive (auto)"}};
  std::vector<uint64_t> raw_rays_per_dir(dirs.size()), uni_rays_per_dir(dirs.size());
  for (int r = 0; r < rounds; ++r) {
    for (int k = 0; k < 5; ++k) {
      std::atomic<uint64_t> rays{0}, hits{0};
      double c = 0;
      const double t = timed(dirs.size(), across, [&](size_t i) {
        uint64_t n = 0, h = 0;
        if (k < 3) {
          const RawResult rr = raw_pass(raw_scene, dirs[i], pixel, base.seed, base.jitter,
                                        k == 2 ? RawMode::all_hits : RawMode::first_hit, inner,
                                        k == 0 ? nullptr : &footprint);
          n = rr.rays;
          h = rr.hits;
          if (k == 1) raw_rays_per_dir[i] = n;
        } else {
          const DirectionResult d = (k == 3 ? uniform : adaptive).solve(dirs[i]);
          n = d.rays;
          if (k == 3) uni_rays_per_dir[i] = n;
        }
        rays.fetch_add(n, std::memory_order_relaxed);
        hits.fetch_add(h, std::memory_order_relaxed);
      }, &c);
      v[k].seconds.push_back(t);
      v[k].cpu.push_back(c);
      v[k].rays = rays.load();
      v[k].hits = hits.load();
    }
  }
  const bool grid_ok = raw_rays_per_dir == uni_rays_per_dir;
  const double limit = v[1].mrays();
  json out;
  out["layout"] = across ? "table" : "solve";
  out["grid_matches_solver"] = grid_ok;
  out["hits_per_ray_all"] = double(v[2].hits) / double(v[2].rays);
  out["first_hit_fraction_disc"] = double(v[0].hits) / double(v[0].rays);
  out["footprint_ray_fraction"] = double(v[1].rays) / double(v[0].rays);
  for (const Variant& x : v) {
    json j;
    j["rays_per_round"] = x.rays;
    j["seconds"] = x.seconds;
    j["best_s"] = x.best();
    j["median_s"] = x.median();
    j["mray_per_s"] = x.mrays();
    j["ratio_to_raw_first_hit_footprint"] = x.mrays() / limit;
    j["cpu_seconds"] = x.cpu;
    j["mray_per_cpu_s"] = x.mrays_cpu();
    j["ratio_to_raw_first_hit_footprint_cpu"] = x.mrays_cpu() / v[1].mrays_cpu();
    j["time_over_raw_disc"] = x.best() / v[0].best();
    out["variants"][x.name] = j;
    table.add({model + " [" + (across ? "table" : "solve") + "]", x.name, std::to_string(x.rays / dirs.size()),
               fmt(x.best(), 3), fmt(x.median(), 3), fmt(x.mrays(), 2), fmt(x.mrays() / limit, 3),
               fmt(x.best() / v[0].best(), 3), fmt(x.mrays_cpu(), 2), fmt(x.mrays_cpu() / v[1].mrays_cpu(), 3),
               grid_ok ? "ok" : "MISMATCH"});
  }
  return out;
}

// The model's own [rays] settings (a tolerance search, say), table layout: its rays and rate, for information.
json run_model_default(const Geometry& g, SolverSettings s, const std::vector<Eigen::Vector3d>& dirs, int rounds,
                       TextTable& table, const std::string& model) {
  s.parallel = false;
  const Solver solver(g, s);
  Variant v{"solver, model [rays]"};
  for (int r = 0; r < rounds; ++r) {
    std::atomic<uint64_t> rays{0};
    double c = 0;
    v.seconds.push_back(timed(dirs.size(), true, [&](size_t i) { rays.fetch_add(solver.solve(dirs[i]).rays); }, &c));
    v.cpu.push_back(c);
    v.rays = rays.load();
  }
  table.add({model + " [table]", v.name, std::to_string(v.rays / dirs.size()), fmt(v.best(), 3), fmt(v.median(), 3),
             fmt(v.mrays(), 2), "", "", fmt(v.mrays_cpu(), 2), "", ""});
  return {{"pixel_m", s.pixel}, {"tolerance", s.tolerance}, {"max_depth", s.max_depth},
          {"rays_per_round", v.rays}, {"seconds", v.seconds}, {"best_s", v.best()}, {"mray_per_s", v.mrays()}};
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse_options(argc, argv);
    std::optional<tbb::global_control> cap;
    if (o.threads > 0) cap.emplace(tbb::global_control::max_allowed_parallelism, size_t(o.threads));
    const auto names = models_or(o, {"sample-10k", "sample-100k", "sample-1m", "aquarius", "lro"});
    const int ndirs = o.full ? 48 : 12, rounds = o.full ? 5 : 3;
    const auto dirs = fibonacci_directions(ndirs);

    json result;
    result["machine"] = machine_info();
    result["threads"] = o.threads > 0 ? o.threads : int(tbb::global_control::active_value(
                                                         tbb::global_control::max_allowed_parallelism));
    result["directions"] = ndirs;
    result["rounds"] = rounds;
    TextTable table({"model [layout]", "variant", "rays/dir", "best s", "median s", "Mray/s", "x first fp",
                     "time / disc", "Mray/CPU-s", "x first fp CPU", "grid"});
    TextTable meshes({"model", "triangles", "radius m", "pixel m", "pixels/side", "max_depth", "hits/ray"});
    for (const std::string& name : names) {
      const ModelRef m = model_ref(name, o.work);
      const Geometry g = load_geometry(m.path);
      const SolverSettings model = settings_from_model(g.spec);
      SolverSettings s = model;
      const Scene raw_scene(g);
      // One fixed pixel for every variant and mesh: the solver's default without a tolerance, R/128.
      s.pixel = raw_scene.radius() / 128.0;
      s.tolerance = 0.0;
      json jm;
      jm["triangles"] = g.size();
      jm["radius_m"] = raw_scene.radius();
      jm["pixel_m"] = s.pixel;
      jm["max_depth"] = s.max_depth;
      jm["layouts"].push_back(run_layout(g, raw_scene, s, dirs, true, rounds, table, name));
      jm["layouts"].push_back(run_layout(g, raw_scene, s, dirs, false, rounds, table, name));
      if (model.tolerance > 0.0 || model.pixel > 0.0) jm["model_default"] = run_model_default(g, model, dirs, rounds, table, name);
      const int side = int(std::ceil(2.0 * (raw_scene.radius() * (1 + 1e-6) + 1e-9) / s.pixel));
      meshes.add({name, std::to_string(g.size()), fmt(raw_scene.radius(), 3), sci(s.pixel, 3), std::to_string(side),
                  std::to_string(s.max_depth), fmt(jm["layouts"][0]["hits_per_ray_all"].get<double>(), 2)});
      result["models"][name] = jm;
    }
    meshes.print("Meshes (pixel R/128, the solver default without a tolerance, for every variant)");
    table.print("Ray throughput, " + std::to_string(ndirs) + " directions x " + std::to_string(rounds) +
                " rounds, best of rounds; x first fp = rate over raw first-hit on the same footprint rays; time / disc = "
                "time over raw first-hit on the whole disc (what the classic array casts); CPU = per CPU second");
    write_json(o.json, result);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_rays: " << e.what() << "\n";
    return 1;
  }
}
