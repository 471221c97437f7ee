// A fixed, serial workload for profilers (valgrind --tool=callgrind, perf): one model, a few directions, one
// variant, no threads, no timing of its own. Not run by run.sh; docs/performance.md shows how it was used.
//
//   bench_profile --models aquarius [--variant adaptive|uniform|raw-all|raw-first] [--dirs N] [--pixel-div D]
//                 [--tolerance T] [--depth D] [--method auto|exact-sum|first-hit] [--verbose 1]
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <iostream>

#include "bench/common.hpp"
#include "bench/ray_grid.hpp"
#include "geometry/scene.hpp"
#include "solver/solver.hpp"

using namespace facetray;
using namespace facetray::bench;

int main(int argc, char** argv) {
  try {
    const Options o = parse_options(argc, argv);
    std::string variant = "adaptive";
    int ndirs = 4;
    double div = 0.0, tolerance = 0.0;
    bool verbose = false;
    for (size_t i = 0; i + 1 < o.rest.size(); i += 2) {
      if (o.rest[i] == "--variant") variant = o.rest[i + 1];
      else if (o.rest[i] == "--dirs") ndirs = std::stoi(o.rest[i + 1]);
      else if (o.rest[i] == "--pixel-div") div = std::stod(o.rest[i + 1]);
      else if (o.rest[i] == "--depth" || o.rest[i] == "--method" || o.rest[i] == "--parallel") continue;
      else if (o.rest[i] == "--tolerance") tolerance = std::stod(o.rest[i + 1]);
      else if (o.rest[i] == "--verbose") verbose = o.rest[i + 1] == "1";
      else throw std::invalid_argument("unknown option " + o.rest[i]);
    }
    bool parallel = false;  // --parallel 1: TBB inside each solve, as `facetray solve` runs (default: serial)
    for (size_t i = 0; i + 1 < o.rest.size(); i += 2)
      if (o.rest[i] == "--parallel") parallel = o.rest[i + 1] == "1";
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                                parallel ? tbb::this_task_arena::max_concurrency() : 1);
    const ModelRef m = model_ref(models_or(o, {"aquarius"}).front(), o.work);
    const Geometry g = load_geometry(m.path);
    SolverSettings s = settings_from_model(g.spec);
    s.parallel = parallel;
    s.tolerance = tolerance;
    s.adaptive = variant == "adaptive";
    for (size_t i = 0; i + 1 < o.rest.size(); i += 2)
      if (o.rest[i] == "--depth") s.max_depth = std::stoi(o.rest[i + 1]);
      else if (o.rest[i] == "--method")
        s.method = o.rest[i + 1] == "first-hit" ? SolverMethod::first_hit
                   : o.rest[i + 1] == "exact-sum" ? SolverMethod::exact_sum : SolverMethod::automatic;
    // --pixel-div D: pixel R/D; otherwise the model's [rays] pixel, else R/128 without a tolerance.
    if (div > 0) s.pixel = bounding_radius(g) / div;
    else if (s.pixel <= 0 && tolerance <= 0) s.pixel = bounding_radius(g) / 128.0;
    const Solver fixed(g, s);
    const double cpu0 = cpu_s(), wall0 = now_s();
    uint64_t rays = 0;
    double sum = 0;
    for (const auto& d : fibonacci_directions(ndirs)) {
      if (variant == "raw-all" || variant == "raw-first") {
        rays += raw_pass(fixed.scene(), d, s.pixel, s.seed, s.jitter,
                         variant == "raw-all" ? RawMode::all_hits : RawMode::first_hit, false).rays;
      } else {
        const double t0 = now_s();
        const DirectionResult r = fixed.solve(d);
        if (verbose)
          std::cout << "F " << r.srp.force.transpose() << "  rays " << r.rays << "  srp err " << r.err_srp_force / r.srp.force.norm() << "  drag err "
                    << r.err_drag_force / r.drag.force.norm() << "  s " << now_s() - t0 << "  peak MiB "
                    << peak_rss_bytes() / 1048576 << "\n";
        rays += r.rays;
        sum += r.srp.force.norm();
      }
    }
    std::cout << variant << ": " << rays << " rays, checksum " << sum << ", CPU s " << cpu_s() - cpu0 << ", wall s "
              << now_s() - wall0 << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_profile: " << e.what() << "\n";
    return 1;
  }
}
