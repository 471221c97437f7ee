// Benchmark: the cost and the size of multiple reflections ([rays] bounces, diffuse_samples; docs/physics.md,
// "Reflections and re-emission"; docs/performance.md).
//
// For each mesh, with reflective materials (printed), over the same Fibonacci directions at two fixed jittered
// pixels (no tolerance, so the pixel never moves): R/128 with adaptive depth 2 (the library default without a
// tolerance; refinement also follows the mirror paths, so bounces may add primary rays there), and R/256 uniform
// (depth 0: every variant casts the very same primary rays, so cost ratios and force steps are those of the
// secondary rays alone). Variants, interleaved round by round so that the machine's noise hits each alike:
//   auto, b0           the default automatic method, classic facet law (what a model without bounces gets);
//   first-hit, b0      the first-hit method, classic law: the baseline of the ratios (bounces need first-hit);
//   first-hit, bN      N = 1, 2, 3 specular bounces, Lambertian light left in flight (diffuse_samples 0);
//   first-hit, bN dM   the same with M cosine-weighted samples per Lambertian part at the primary hit.
// Per variant: CPU seconds (all threads, median of rounds), its same-round ratio over first-hit b0 and over auto
// b0 (median of rounds), wall seconds, primary and secondary rays per direction, and how much each bounce changes
// the force: mean and max over the directions of |F_b - F_(b-1)| / |F_0| (F_0 the first-hit b0 force; for b1 dM,
// F_(b-1) is F_0), the same for the torque over |F_0| R, the light still in flight (mean fraction of the lit
// power) and, with samples, their Monte Carlo 1-sigma over |F_0|. --note TEXT is stored in the JSON.
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "bench/common.hpp"
#include "solver/solver.hpp"
#include "tables/text_io.hpp"

using namespace facetray;
using namespace facetray::bench;
using nlohmann::json;
using Eigen::Vector3d;
namespace fs = std::filesystem;

namespace {

// The reflective materials, also what tests/reference/test_reflection_reference.cpp checks against the reference.
const char* kAquariusMaterials = "mli: specular 0.5, diffuse 0.1";
const char* kLroMaterials =
    "bus mli: specular 0.5, diffuse 0.1; SA cells: specular 0.3, diffuse 0.05, back kapton; HGA kapton: specular 0.6, "
    "diffuse 0.2";
const char* kSampleMaterials =
    "the sample's own (mli 0.10/0.50, solar_cells 0.07/0.05, cfrp 0.02/0.08, white_paint 0.02/0.78, osr 0.80/0.12, "
    "aluminium 0.65/0.20, specular/diffuse)";

fs::path write_model(const fs::path& work, const std::string& name, const std::string& toml) {
  fs::create_directories(work / name);
  const fs::path model = work / name / (name + ".toml");
  text::write_atomically(model, [&](std::ostream& out) { out << toml; });
  return model;
}

// The model file of `name` with reflective materials, and what they are.
std::pair<fs::path, std::string> reflective_model(const std::string& name, const fs::path& work) {
  const fs::path data = FACETRAY_BENCH_DATA;
  std::ostringstream t;
  t << "name = \"" << name << "\"\nunits = \"m\"\n\n";
  if (name == "aquarius") {
    t << "[materials.mli]\nspecular = 0.5\ndiffuse = 0.1\n\n[[components]]\nname = \"aquarius\"\nmesh = \""
      << (data / "aquarius" / "Aquarius_A.glb").string() << "\"\nmaterial = \"mli\"\n";
    return {write_model(work, "aquarius-reflective", t.str()), kAquariusMaterials};
  }
  if (name == "lro") {
    t << "[materials.mli]\nspecular = 0.5\ndiffuse = 0.1\n\n[materials.cells]\nspecular = 0.3\ndiffuse = 0.05\n\n"
      << "[materials.kapton]\nspecular = 0.6\ndiffuse = 0.2\n\n";
    for (const auto& [part, mat] : {std::pair{"bus", "mli"}, {"SA", "cells"}, {"HGA", "kapton"}})
      t << "[[components]]\nname = \"" << part << "\"\nmesh = \""
        << (data / "lro" / (std::string(part) + ".obj")).string() << "\"\nmaterial = \"" << mat << "\"\n"
        << (std::string(part) == "SA" ? "back_material = \"kapton\"\n" : "") << "\n";
    return {write_model(work, "lro-reflective", t.str()), kLroMaterials};
  }
  if (name == "sample") return {model_ref("sample", work).path, kSampleMaterials};
  throw std::invalid_argument("bench_reflections: unknown model '" + name + "' (expected aquarius, lro or sample)");
}

struct Variant {
  std::string name;
  SolverMethod method = SolverMethod::first_hit;
  int bounces = 0, samples = 0;
  std::vector<double> wall, cpu;   // per round, all directions
  std::vector<DirectionResult> r;  // per direction (deterministic: the same every round)
  double best_cpu() const { return *std::min_element(cpu.begin(), cpu.end()); }
  double median_cpu() const {
    std::vector<double> s = cpu;
    std::sort(s.begin(), s.end());
    return s[s.size() / 2];
  }
  double best_wall() const { return *std::min_element(wall.begin(), wall.end()); }
  double rays() const {
    double n = 0;
    for (const auto& x : r) n += double(x.rays);
    return n / double(r.size());
  }
  double secondary() const {
    double n = 0;
    for (const auto& x : r) n += double(x.secondary_rays);
    return n / double(r.size());
  }
};

// Median over rounds of this variant's CPU time over the base's in the same round: a round that runs slow or fast
// for all (the shared machine's load, its clock) cancels, where best-of-rounds per variant may mix rounds.
double ratio(const Variant& x, const Variant& base) {
  std::vector<double> r;
  for (size_t i = 0; i < x.cpu.size(); ++i) r.push_back(x.cpu[i] / base.cpu[i]);
  std::sort(r.begin(), r.end());
  return r.size() % 2 ? r[r.size() / 2] : 0.5 * (r[r.size() / 2 - 1] + r[r.size() / 2]);
}

struct MeanMax {
  double mean = 0, max = 0;
};
MeanMax mean_max(const std::vector<double>& v) {
  MeanMax m;
  for (double x : v) m.mean += x / double(v.size()), m.max = std::max(m.max, x);
  return m;
}

// One pixel setting: the primary rays every variant casts.
struct Setup {
  std::string name;
  int divisor = 128;  // pixel = R / divisor
  int max_depth = 2;
};
const Setup kSetups[] = {
    {"R/128 depth 2", 128, 2},  // the library default without a tolerance: what the timings are of
    {"R/256 uniform", 256, 0},  // identical primaries for every variant: the bounce steps alone, and their cost
};

json run_setup(const Geometry& g, const Setup& setup, const std::string& name, const std::vector<Vector3d>& dirs,
               int rounds, TextTable& table) {
  const double R = bounding_radius(g);
  double arm = 0;  // torque scale about the reference point, as the accuracy benchmarks use
  for (const auto& v : g.vertices) arm = std::max(arm, (v - g.spec.reference_point).norm());
  SolverSettings base;  // jittered, no tolerance: the pixel stays fixed
  base.pixel = R / setup.divisor;
  base.tolerance = 0.0;
  base.max_depth = setup.max_depth;

  std::vector<Variant> v;
  v.push_back({"auto, b0", SolverMethod::automatic, 0, 0});
  v.push_back({"first-hit, b0", SolverMethod::first_hit, 0, 0});
  for (const int m : {0, 8})
    for (int b = 1; b <= 3; ++b)
      v.push_back({"first-hit, b" + std::to_string(b) + (m ? " d" + std::to_string(m) : ""), SolverMethod::first_hit,
                   b, m});
  std::vector<std::unique_ptr<Solver>> solvers;
  for (const Variant& x : v) {
    SolverSettings s = base;
    s.method = x.method, s.bounces = x.bounces, s.diffuse_samples = x.samples;
    solvers.push_back(std::make_unique<Solver>(g, s));
  }
  for (int round = 0; round < rounds; ++round)
    for (size_t k = 0; k < v.size(); ++k) {
      std::vector<DirectionResult> r;
      const double t0 = now_s(), c0 = cpu_s();
      for (const Vector3d& d : dirs) r.push_back(solvers[k]->solve(d));  // one at a time, TBB over tiles inside
      v[k].cpu.push_back(cpu_s() - c0);
      v[k].wall.push_back(now_s() - t0);
      if (round == 0) v[k].r = std::move(r);
    }

  const Variant& auto0 = v[0];
  const Variant& fh0 = v[1];
  json out;
  out["pixel_m"] = base.pixel;
  out["pixel"] = "R/" + std::to_string(setup.divisor);
  out["max_depth"] = base.max_depth;
  const int first_hit_auto = int(std::count_if(auto0.r.begin(), auto0.r.end(), [](const DirectionResult& x) {
    return x.method == SolverMethod::first_hit;
  }));
  out["auto_b0_first_hit_directions"] = first_hit_auto;
  for (size_t k = 0; k < v.size(); ++k) {
    const Variant& x = v[k];
    // The previous bounce count of the same series: b0 before b1, b(N-1) dM before bN dM.
    const Variant* prev = x.bounces <= 1 ? &fh0 : &v[k - 1];
    std::vector<double> df, dt, in_flight, mc;
    for (size_t i = 0; i < dirs.size(); ++i) {
      const double F0 = fh0.r[i].srp.force.norm();
      df.push_back((x.r[i].srp.force - prev->r[i].srp.force).norm() / F0);
      dt.push_back((x.r[i].srp.torque - prev->r[i].srp.torque).norm() / (F0 * arm));
      in_flight.push_back(x.r[i].energy.in_flight);
      mc.push_back(x.r[i].err_srp_force_monte_carlo / F0);
    }
    const MeanMax f = mean_max(df), t = mean_max(dt), fl = mean_max(in_flight), m = mean_max(mc);
    const bool step = x.bounces > 0;
    json j{{"method", to_string(x.method)},
           {"bounces", x.bounces},
           {"diffuse_samples", x.samples},
           {"cpu_seconds", x.cpu},
           {"wall_seconds", x.wall},
           {"best_cpu_s", x.best_cpu()},
           {"median_cpu_s", x.median_cpu()},
           {"best_wall_s", x.best_wall()},
           {"cpu_over_first_hit_b0", ratio(x, fh0)},  // median over rounds of the same-round ratio
           {"cpu_over_auto_b0", ratio(x, auto0)},
           {"best_cpu_over_first_hit_b0", x.best_cpu() / fh0.best_cpu()},
           {"best_cpu_over_auto_b0", x.best_cpu() / auto0.best_cpu()},
           {"rays_per_direction", x.rays()},
           {"primary_rays_per_direction", x.rays() - x.secondary()},
           {"secondary_rays_per_direction", x.secondary()},
           {"in_flight_mean", fl.mean},
           {"monte_carlo_1sigma_over_F0_mean", m.mean}};
    if (step) {
      j["step_force_over_F0"] = {{"mean", f.mean}, {"max", f.max}};
      j["step_torque_over_F0_R"] = {{"mean", t.mean}, {"max", t.max}};
      j["step_from"] = prev->name;
    }
    out["variants"][x.name] = j;
    table.add({name + " " + setup.name, x.name, fmt(x.median_cpu(), 2), fmt(ratio(x, fh0), 2),
               fmt(ratio(x, auto0), 2), fmt(x.best_wall(), 2), sci(x.rays() - x.secondary(), 2),
               sci(x.secondary(), 2), step ? sci(f.mean, 2) : "", step ? sci(f.max, 2) : "",
               step ? sci(t.mean, 2) : "", fmt(fl.mean, 3), x.samples ? sci(m.mean, 1) : ""});
  }
  std::cout << name << ", " << setup.name << ": pixel " << sci(base.pixel, 3) << " m; auto picked first-hit in "
            << first_hit_auto << " of " << dirs.size() << " directions\n";
  return out;
}

json run_model(const std::string& name, const Options& o, const std::vector<Vector3d>& dirs, int rounds,
               TextTable& table) {
  const auto [path, materials] = reflective_model(name, o.work);
  const Geometry g = load_geometry(path);
  std::cout << name << ": " << g.size() << " triangles, R " << fmt(bounding_radius(g), 3) << " m; materials "
            << materials << "\n";
  json out;
  out["materials"] = materials;
  out["triangles"] = g.size();
  out["radius_m"] = bounding_radius(g);
  for (const Setup& setup : kSetups) out["setups"][setup.name] = run_setup(g, setup, name, dirs, rounds, table);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse_options(argc, argv);
    std::string note;  // --note TEXT: the commit and the state of the tree, recorded with the results
    for (size_t i = 0; i + 1 < o.rest.size(); ++i)
      if (o.rest[i] == "--note") note = o.rest[i + 1];
    std::optional<tbb::global_control> cap;
    if (o.threads > 0) cap.emplace(tbb::global_control::max_allowed_parallelism, size_t(o.threads));
    const auto names = models_or(o, {"aquarius", "lro", "sample"});
    const int ndirs = o.full ? 48 : 16, rounds = o.full ? 7 : 5;  // sub-second variants: best of 5 on a shared VM
    const auto dirs = fibonacci_directions(ndirs);

    json result;
    result["machine"] = machine_info();
    result["note"] = note;
    result["threads"] = o.threads > 0 ? o.threads
                                      : int(tbb::global_control::active_value(
                                            tbb::global_control::max_allowed_parallelism));
    result["directions"] = ndirs;
    result["rounds"] = rounds;
    result["pixel"] = "fixed, jittered, no tolerance: R/128 adaptive depth 2 (the library default) and R/256 uniform";
    TextTable table({"model, pixel", "variant", "CPU s", "x fh b0", "x auto b0", "wall s", "primary/dir",
                     "secondary/dir", "dF mean", "dF max", "dT mean", "in flight", "MC 1s/F"});
    for (const std::string& name : names) result["models"][name] = run_model(name, o, dirs, rounds, table);
    table.print("Reflections, " + std::to_string(ndirs) + " directions x " + std::to_string(rounds) +
                " rounds; CPU s = median over rounds of CPU seconds (all directions, all threads); x fh b0 / x auto "
                "b0 = CPU over first-hit / auto at bounces 0, same-round ratios, median over rounds; wall s = best; "
                "dF = |F_b - F_(b-1)| / |F_0| over directions, dT the same for torque over |F_0| R; in flight = mean "
                "fraction of lit power unfollowed; MC 1s/F = diffuse samples' 1-sigma / |F_0|");
    write_json(o.json, result);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_reflections: " << e.what() << "\n";
    return 1;
  }
}
