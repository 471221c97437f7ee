// Benchmark 6: accuracy per cost against the independent reference (bench/reference: a plain first-hit pixel
// array sharing no code with solver/), and the classic method side by side (docs/performance.md, docs/solver.md).
//
// For each mesh and the same Fibonacci directions:
//   truth         the reference with stratified jitter at R/4096 (R/8192 with --full), the mean of two seeds;
//                 its own error is estimated as half their difference (jitter makes it unbiased, and free of the
//                 aliasing that keeps pixel centres near 1e-4 on LRO however fine);
//   classic       the reference itself at R/64 ... R/4096: the method SPAD and pyRTX users run, timed;
//   facetray      the solver over a ladder of settings (uniform, adaptive, tolerance), timed;
//   coverage      for every (direction x vector) case of every facetray setting: does the reported error bound
//                 the true error? Counted only where the truth's own error is below a tenth of the solver's.
// The headline: facetray time / classic time at equal mean true force error (1e-2, 1e-3, 1e-4), log-log
// interpolation on each method's cost curve.
#include <algorithm>
#include <cmath>
#include <iostream>

#include "bench/common.hpp"
#include "bench/reference/first_hit_array.hpp"
#include "solver/solver.hpp"
#include "solver/table_builder.hpp"

using namespace facetray;
using namespace facetray::bench;
using nlohmann::json;
using Eigen::Vector3d;
namespace ref = facetray::reference;

namespace {

// The four vectors every result has, and the lit cross-section.
struct Values {
  Vector3d v[4];  // srp force, srp torque, drag force, drag torque
  double lit = 0;
};
const char* kVector[4] = {"srp_force", "srp_torque", "drag_force", "drag_torque"};

Values of(const DirectionResult& r) { return {{r.srp.force, r.srp.torque, r.drag.force, r.drag.torque}, r.lit_area}; }
Values of(const ref::FirstHitResult& r) {
  return {{r.srp.force, r.srp.torque, r.drag.force, r.drag.torque}, r.lit};
}

// Relative errors: forces by |F|, torques by |F| R (|T| itself vanishes at symmetric directions).
struct Rel {
  double e[4] = {0, 0, 0, 0};
  double lit = 0;
};
Rel relative(const Values& a, const Values& truth, double R) {
  Rel r;
  for (int k = 0; k < 4; ++k) {
    const double scale = truth.v[k & 2].norm() * (k & 1 ? R : 1.0);
    r.e[k] = scale > 0 ? (a.v[k] - truth.v[k]).norm() / scale : 0.0;
  }
  r.lit = truth.lit > 0 ? std::abs(a.lit - truth.lit) / truth.lit : 0.0;
  return r;
}

struct Stat {
  std::vector<double> x;
  double mean() const {
    double s = 0;
    for (double v : x) s += v;
    return x.empty() ? 0 : s / double(x.size());
  }
  double max() const { return x.empty() ? 0 : *std::max_element(x.begin(), x.end()); }
  double median() const {
    if (x.empty()) return std::nan("");
    std::vector<double> s = x;
    std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
    return s[s.size() / 2];
  }
};

struct Row {
  std::string method, label;
  double seconds = 0, cpu = 0, rays = 0;  // mean per direction: wall and CPU (all threads) seconds
  Stat err[4], lit;
  // Error estimate against the truth (facetray rows only).
  int cases = 0, covered = 0, skipped = 0, untolerated = 0;
  Stat ratio;  // reported error / true error
  json misses = json::array();  // the cases the estimate did not cover
  json to_json() const {
    json j = {{"method", method}, {"label", label}, {"seconds_per_direction", seconds},
              {"cpu_seconds_per_direction", cpu}, {"rays_per_direction", rays},
              {"lit_rel_mean", lit.mean()}, {"lit_rel_max", lit.max()}};
    for (int k = 0; k < 4; ++k) {
      j[std::string(kVector[k]) + "_rel_mean"] = err[k].mean();
      j[std::string(kVector[k]) + "_rel_max"] = err[k].max();
    }
    if (method == "facetray")
      j["estimate"] = {{"cases", cases}, {"covered", covered}, {"skipped_reference_too_coarse", skipped},
                       {"coverage", cases ? double(covered) / cases : std::nan("")},
                       {"median_reported_over_true", ratio.median()}, {"tolerance_not_met", untolerated},
                       {"misses", misses}};
    return j;
  }
};

// The reference's free stream, read from the model's [drag] table itself: the truth takes nothing from the
// solver's drag set-up (physics::resolve_drag), so an error there cannot hide in both.
ref::DragStream stream_of(const Geometry& g) {
  const DragSpec& d = g.spec.drag;
  if (d.model == "flat_plate") return {ref::DragLaw::flat_plate};
  if (d.model == "newton") return {ref::DragLaw::newton};
  if (d.model == "sentman" && d.speed_ratio && d.temperature)
    return {ref::DragLaw::sentman, *d.speed_ratio, *d.temperature};
  throw std::invalid_argument("bench_accuracy: the reference takes flat_plate, newton, or sentman with speed_ratio "
                              "and temperature; the model has [drag] model = '" + d.model + "'");
}

// Time at `target` mean force error along a cost curve (log-log between the bracketing points of its Pareto
// front, sorted by time); NaN where the curve does not reach the target. `bound` is set when even the cheapest
// point beats the target: its time is then only an upper bound.
double time_at(std::vector<std::pair<double, double>> pts, double target, bool& bound) {  // (seconds, error)
  std::sort(pts.begin(), pts.end());
  std::vector<std::pair<double, double>> front;
  for (const auto& p : pts)
    if (front.empty() || p.second < front.back().second) front.push_back(p);
  bound = false;
  for (size_t i = 0; i < front.size(); ++i) {
    if (front[i].second > target) continue;
    if (i == 0) {
      bound = true;
      return front[0].first;
    }
    const auto [t0, e0] = front[i - 1];
    const auto [t1, e1] = front[i];
    const double u = std::log(target / e0) / std::log(e1 / e0);
    return std::exp(std::log(t0) + u * std::log(t1 / t0));
  }
  return std::nan("");
}

// The unique directions of an az x el grid, as a table build solves them.
std::vector<Vector3d> grid_directions(double step) {
  Grid grid;
  grid.az_step_deg = grid.el_step_deg = step;
  const GridNodes nodes(grid);
  std::vector<Vector3d> d;
  for (size_t u = 0; u < nodes.unique_count(); ++u) d.push_back(nodes.direction(u));
  return d;
}

// A whole 10 deg table's directions at the model's default settings against the jittered reference at R/1024.
json grid_check(const std::string& name, const Geometry& g, const ref::FirstHitArray& array,
                const ref::DragStream& stream, double R, TextTable& table) {
  const auto dirs = grid_directions(10.0);
  const Solver solver(g, settings_from_model(g.spec));
  Stat e[4], lit, own;
  for (const Vector3d& d : dirs) {
    const Values v = of(solver.solve(d));
    const ref::FirstHitResult a = array.trace(d, array.radius() / 1024, stream, true, 1);
    const Rel r = relative(v, of(a), R);
    for (int k = 0; k < 4; ++k) e[k].x.push_back(r.e[k]);
    lit.x.push_back(r.lit);
  }
  for (const Vector3d& d : {dirs[2], dirs[dirs.size() / 2], dirs.back()}) {  // the reference's own error
    const ref::FirstHitResult a = array.trace(d, array.radius() / 1024, stream, true, 1);
    const ref::FirstHitResult b = array.trace(d, array.radius() / 1024, stream, true, 2);
    own.x.push_back((a.srp.force - b.srp.force).norm() / a.srp.force.norm() / std::sqrt(2.0));
  }
  table.add({name, std::to_string(dirs.size()), sci(lit.mean()), sci(lit.max()), sci(e[0].mean()), sci(e[0].max()),
             sci(e[1].mean()), sci(e[1].max()), sci(e[2].mean()), sci(e[2].max()), sci(e[3].mean()),
             sci(e[3].max()), sci(own.max())});
  json j = {{"directions", dirs.size()}, {"reference", "jittered R/1024, one seed"},
            {"reference_own_force_error_max", own.max()}, {"lit_rel_mean", lit.mean()}, {"lit_rel_max", lit.max()}};
  for (int k = 0; k < 4; ++k) {
    j[std::string(kVector[k]) + "_rel_mean"] = e[k].mean();
    j[std::string(kVector[k]) + "_rel_max"] = e[k].max();
  }
  return j;
}

// The model at its default settings with its [drag] table replaced by each other law the reference has, against
// the jittered reference at R/2048 (one seed): drag force and torque errors, 16 directions.
json drag_laws(const std::string& name, const Geometry& g, const ref::FirstHitArray& array,
               const std::vector<Vector3d>& dirs, double R, TextTable& table) {
  json out;
  for (const std::string law : {"newton", "sentman"}) {
    Geometry gl = g;
    gl.spec.drag = DragSpec{};
    gl.spec.drag.model = law;
    if (law == "sentman") gl.spec.drag.speed_ratio = 7.0, gl.spec.drag.temperature = 1000.0;  // LEO, 7.5 km/s
    const Solver solver(gl, settings_from_model(gl.spec));
    const ref::DragStream stream = stream_of(gl);
    Stat f, t, own;
    for (const Vector3d& d : dirs) {
      const DirectionResult r = solver.solve(d);
      const ref::FirstHitResult a = array.trace(d, array.radius() / 2048, stream, true, 1);
      const double F = a.drag.force.norm();
      f.x.push_back((r.drag.force - a.drag.force).norm() / F);
      t.x.push_back((r.drag.torque - a.drag.torque).norm() / (F * R));
    }
    const ref::FirstHitResult a = array.trace(dirs[0], array.radius() / 2048, stream, true, 1);
    const ref::FirstHitResult b = array.trace(dirs[0], array.radius() / 2048, stream, true, 2);
    own.x.push_back((a.drag.force - b.drag.force).norm() / a.drag.force.norm() / std::sqrt(2.0));
    table.add({name, law, sci(f.mean()), sci(f.max()), sci(t.mean()), sci(t.max()), sci(own.max())});
    out[law] = {{"drag_force_rel_mean", f.mean()}, {"drag_force_rel_max", f.max()},
                {"drag_torque_rel_mean", t.mean()}, {"drag_torque_rel_max", t.max()},
                {"reference", "jittered R/2048, one seed"}, {"reference_own_force_error", own.max()}};
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse_options(argc, argv);
    const auto names = models_or(o, {"aquarius", "lro", "sample"});
    // Quick looks while developing (never for published figures): --truth DIV, --directions N, --no-extras.
    double truth_div = o.full ? 8192.0 : 4096.0;
    int ndirs = o.full ? 64 : 16;
    bool extras = true;
    for (size_t i = 0; i < o.rest.size(); ++i) {
      if (o.rest[i] == "--truth" && i + 1 < o.rest.size()) truth_div = std::stod(o.rest[++i]);
      else if (o.rest[i] == "--directions" && i + 1 < o.rest.size()) ndirs = std::stoi(o.rest[++i]);
      else if (o.rest[i] == "--no-extras") extras = false;
      else throw std::invalid_argument("unknown option " + o.rest[i]);
    }
    const auto dirs = fibonacci_directions(ndirs);
    json result;
    result["machine"] = machine_info();
    result["directions"] = dirs.size();
    result["truth"] = "bench/reference first-hit array, jittered, R/" + fmt(truth_div, 0) + ", mean of 2 seeds";
    TextTable t({"model", "method", "setting", "ms/dir", "cpu ms/dir", "rays/dir", "lit mean", "srp F mean", "srp F max",
                 "srp T mean", "drag F mean", "drag T mean", "est covers", "est/true"});
    TextTable ratio({"model", "target", "classic cpu ms/dir", "facetray cpu ms/dir", "facetray / classic",
                     "truth's own error"});
    TextTable cover({"model", "cases", "covered", "coverage", "median est/true", "skipped (truth too coarse)"});
    TextTable laws({"model", "drag law", "drag F mean", "drag F max", "drag T mean", "drag T max", "ref own"});
    TextTable grid({"model", "directions", "lit mean", "lit max", "srp F mean", "srp F max", "srp T mean",
                    "srp T max", "drag F mean", "drag F max", "drag T mean", "drag T max", "ref own"});
    for (const std::string& name : names) {
      const ModelRef m = model_ref(name, o.work);
      const Geometry g = load_geometry(m.path);
      const ref::FirstHitArray array(g);
      const ref::DragStream stream = stream_of(g);
      double R = 0;  // torque scale about the reference point
      for (const auto& v : g.vertices) R = std::max(R, (v - g.spec.reference_point).norm());
      const double Rs = array.radius();  // pixels are fractions of the bounding radius, as the solver's

      std::vector<Values> truth, own_abs;  // own_abs: the truth's estimated own error, per vector
      Stat own;                            // the same for the force, relative
      const double t0 = now_s();
      for (const auto& d : dirs) {
        const Values a = of(array.trace(d, Rs / truth_div, stream, true, 1));
        const Values b = of(array.trace(d, Rs / truth_div, stream, true, 2));
        Values mean, err;
        for (int k = 0; k < 4; ++k) mean.v[k] = 0.5 * (a.v[k] + b.v[k]), err.v[k] = 0.5 * (a.v[k] - b.v[k]);
        mean.lit = 0.5 * (a.lit + b.lit);
        truth.push_back(mean);
        own_abs.push_back(err);
        own.x.push_back(err.v[0].norm() / mean.v[0].norm());
      }
      json jm = {{"triangles", g.size()}, {"radius_m", Rs}, {"torque_scale_m", R}, {"drag_model", g.spec.drag.model},
                 {"truth", {{"pixel_m", Rs / truth_div}, {"seconds", now_s() - t0},
                            {"own_force_error_mean", own.mean()}, {"own_force_error_max", own.max()}}}};

      std::vector<Row> rows;
      for (double div : {32.0, 64.0, 128.0, 256.0, 512.0, 1024.0, 2048.0, 4096.0}) {
        Row r{"classic", "R/" + fmt(div, 0)};
        for (size_t i = 0; i < dirs.size(); ++i) {
          const double c0 = cpu_s();
          const ref::FirstHitResult a = array.trace(dirs[i], Rs / div, stream);
          r.cpu += (cpu_s() - c0) / double(dirs.size());
          r.seconds += a.seconds / double(dirs.size());
          r.rays += double(a.rays) / double(dirs.size());
          const Rel e = relative(of(a), truth[i], R);
          for (int k = 0; k < 4; ++k) r.err[k].x.push_back(e.e[k]);
          r.lit.x.push_back(e.lit);
        }
        rows.push_back(r);
      }

      const SolverSettings model = settings_from_model(g.spec);
      std::vector<std::pair<std::string, SolverSettings>> ladder;
      const bool own_rays = g.spec.rays.pixel || g.spec.rays.tolerance;
      ladder.push_back({(own_rays ? "model [rays]" : "default") +
                            (model.tolerance > 0 ? " (tolerance " + sci(model.tolerance, 0) + ")" : std::string()),
                        model});
      // Each ray method over pixels (uniform and depth 2) and tolerances; "auto" is what users get. The exact
      // sum alone is run on a shorter ladder: at fine settings on CAD meshes it takes seconds per direction.
      for (SolverMethod method : {SolverMethod::automatic, SolverMethod::first_hit, SolverMethod::exact_sum}) {
        const bool exact = method == SolverMethod::exact_sum;
        const std::string name_m = to_string(method);
        for (double div : {16.0, 24.0, 32.0, 45.0, 64.0, 90.0, 128.0, 256.0, 512.0, 1024.0}) {
          for (int depth : {0, 1, 2}) {
            const bool octave = div == 16.0 || div == 32.0 || div == 64.0 || div >= 128.0;
            if (method != SolverMethod::automatic && (!octave || depth == 1)) continue;  // auto: the dense ladder
            if (method == SolverMethod::automatic && depth == 1 && div > 128.0) continue;
            if (exact && (div > 256.0 || (depth == 0 && div != 128.0))) continue;
            if (method == SolverMethod::first_hit && div > 512.0) continue;
            SolverSettings s;
            s.method = method;
            s.pixel = Rs / div;
            s.max_depth = depth;
            ladder.push_back({name_m + " R/" + fmt(div, 0) + (depth ? " depth " + std::to_string(depth) : " uniform"), s});
          }
        }
        for (double tol : {1e-2, 3e-3, 1e-3, 3e-4, 1e-4}) {
          if (exact && tol < 3e-3) continue;
          SolverSettings s;
          s.method = method;
          s.tolerance = tol;
          ladder.push_back({name_m + " tolerance " + sci(tol, 0), s});
        }
      }
      const size_t model_row = rows.size();  // the first facetray row
      for (const auto& [label, s] : ladder) {
        const Solver solver(g, s);
        Row r{"facetray", label};
        for (size_t i = 0; i < dirs.size(); ++i) {
          const double ts = now_s(), c0 = cpu_s();
          const DirectionResult d = solver.solve(dirs[i]);
          r.cpu += (cpu_s() - c0) / double(dirs.size());
          r.seconds += (now_s() - ts) / double(dirs.size());
          r.rays += double(d.rays) / double(dirs.size());
          r.untolerated += !d.tolerance_met;
          const Values v = of(d);
          const Rel e = relative(v, truth[i], R);
          for (int k = 0; k < 4; ++k) r.err[k].x.push_back(e.e[k]);
          r.lit.x.push_back(e.lit);
          const double reported[4] = {d.err_srp_force, d.err_srp_torque, d.err_drag_force, d.err_drag_torque};
          for (int k = 0; k < 4; ++k) {
            const double err = (v.v[k] - truth[i].v[k]).norm(), own_err = own_abs[i].v[k].norm();
            if (!(own_err < 0.1 * err)) {
              ++r.skipped;
              continue;
            }
            ++r.cases;
            r.covered += reported[k] >= err;
            if (reported[k] < err)
              r.misses.push_back({{"direction", i}, {"vector", kVector[k]}, {"true_error", err},
                                  {"reported", reported[k]}, {"truth_own_error", own_err},
                                  {"scale", truth[i].v[k & 2].norm() * (k & 1 ? R : 1.0)}});
            r.ratio.x.push_back(reported[k] / err);
          }
        }
        rows.push_back(r);
      }
      const Row model_copy = rows[model_row];

      std::vector<std::pair<double, double>> classic_curve, facetray_curve;
      Row all{"facetray", "all settings"};
      for (const Row& r : rows) {
        // CPU time (the goal's measure: on a shared machine it does not count waiting for a core).
        (r.method == "classic" ? classic_curve : facetray_curve).push_back({r.cpu, r.err[0].mean()});
        t.add({name, r.method, r.label, fmt(r.seconds * 1e3, 2), fmt(r.cpu * 1e3, 2), fmt(r.rays, 0), sci(r.lit.mean()),
               sci(r.err[0].mean()), sci(r.err[0].max()), sci(r.err[1].mean()), sci(r.err[2].mean()),
               sci(r.err[3].mean()),
               r.method == "facetray" && r.cases ? fmt(100.0 * r.covered / r.cases, 1) + " %" : "",
               r.method == "facetray" ? fmt(r.ratio.median(), 1) : ""});
        jm["rows"].push_back(r.to_json());
        if (r.method == "facetray") {
          all.cases += r.cases, all.covered += r.covered, all.skipped += r.skipped;
          all.ratio.x.insert(all.ratio.x.end(), r.ratio.x.begin(), r.ratio.x.end());
        }
      }
      for (const Row* r : std::initializer_list<const Row*>{&model_copy, &all})
        cover.add({name + ", " + r->label, std::to_string(r->cases), std::to_string(r->covered),
                   r->cases ? fmt(100.0 * r->covered / r->cases, 1) + " %" : "-", fmt(r->ratio.median(), 2),
                   std::to_string(r->skipped)});
      jm["estimate_default"] = model_copy.to_json()["estimate"];
      jm["estimate_all_settings"] = all.to_json()["estimate"];
      for (double target : {1e-2, 1e-3, 1e-4}) {
        bool bc = false, bf = false;
        const double tc = time_at(classic_curve, target, bc), tf = time_at(facetray_curve, target, bf);
        const bool fine_enough = own.mean() < 0.1 * target;
        // An upper bound on a time makes the ratio a bound the other way: <= for facetray's, >= for classic's.
        const std::string mark = bc && bf ? "~" : bf ? "<= " : bc ? ">= " : "";
        ratio.add({name, sci(target, 0), std::isnan(tc) ? "not reached" : (bc ? "<= " : "") + fmt(tc * 1e3, 2),
                   std::isnan(tf) ? "not reached" : (bf ? "<= " : "") + fmt(tf * 1e3, 2),
                   std::isnan(tc) || std::isnan(tf) ? "-" : mark + fmt(tf / tc, 2),
                   sci(own.mean()) + (fine_enough ? "" : " (not 10x finer)")});
        jm["ratio"].push_back({{"target", target}, {"classic_cpu_seconds", tc}, {"facetray_cpu_seconds", tf},
                               {"classic_is_upper_bound", bc}, {"facetray_is_upper_bound", bf},
                               {"facetray_over_classic", tf / tc}, {"truth_10x_finer", fine_enough}});
      }
      if (extras && name == "lro") jm["grid_10deg"] = grid_check(name, g, array, stream, R, grid);
      if (extras) jm["drag_laws"] = drag_laws(name, g, array, dirs, R, laws);
      result["models"][name] = jm;
    }
    t.print("Accuracy per cost against " + result["truth"].get<std::string>() + ", " + std::to_string(dirs.size()) +
            " directions; errors relative to |F| (torques to |F| R); est covers = share of cases where the reported "
            "error bounds the true error");
    ratio.print("facetray / classic first-hit pixel array: CPU time per direction (2 threads) at equal mean true "
                "force error");
    cover.print("Error estimate coverage (cases = direction x {srp F, srp T, drag F, drag T})");
    laws.print("Other drag laws at the default settings against the jittered reference at R/2048 (Sentman: s = 7, "
               "T = 1000 K; its lee sides as the whole-area sum the model defines)");
    grid.print("A 10 deg grid at the model's default settings against the jittered reference at R/1024 (ref own = "
               "its own SRP force error, from two seeds)");
    write_json(o.json, result);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_accuracy: " << e.what() << "\n";
    return 1;
  }
}
