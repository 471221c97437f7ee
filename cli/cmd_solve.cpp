// `facetray solve MODEL --dir X,Y,Z [--dir ...] [--dirs FILE] [--json]`: ray-traced SRP and drag per direction.
#include <iomanip>
#include <iostream>

#include "cli/command.hpp"
#include "cli/directions.hpp"
#include "cli/json_out.hpp"
#include "cli/ray_options.hpp"
#include "geometry/geometry.hpp"
#include "solver/solver.hpp"
#include "tables/input_error.hpp"

namespace facetray::cli {
namespace {

struct SolveOptions {
  std::string model;
  std::vector<std::string> dirs;
  std::string dirs_file;
  bool json = false;
  RayOptions rays;
};

nlohmann::json result_json(const DirectionResult& r) {
  return {{"dir", vec_json(r.dir)},
          {"srp", wrench_json(r.srp)},
          {"drag", wrench_json(r.drag)},
          {"lit_area", r.lit_area},
          {"rays", r.rays},
          {"deepest_stack", r.deepest_stack},
          {"tolerance_met", r.tolerance_met},
          {"method", to_string(r.method)},
          {"error",
           {{"srp_force", r.err_srp_force},
            {"srp_torque", r.err_srp_torque},
            {"drag_force", r.err_drag_force},
            {"drag_torque", r.err_drag_torque}}}};
}

void print_text(const DirectionResult& r) {
  auto v = [](const Eigen::Vector3d& x) {
    std::ostringstream s;
    s << std::setprecision(6) << "[" << x.x() << ", " << x.y() << ", " << x.z() << "]";
    return s.str();
  };
  std::cout << "dir " << v(r.dir) << "\n"
            << "  srp   force/P  " << v(r.srp.force) << " m^2   torque/P " << v(r.srp.torque) << " m^3"
            << "   (error " << std::setprecision(3) << r.err_srp_force << " m^2)\n"
            << "  drag  force/q  " << v(r.drag.force) << " m^2   torque/q " << v(r.drag.torque) << " m^3"
            << "   (error " << std::setprecision(3) << r.err_drag_force << " m^2)\n"
            << "  lit area " << std::setprecision(6) << r.lit_area << " m^2, " << r.rays << " rays, up to "
            << r.deepest_stack << " hits along one ray (" << to_string(r.method) << ")\n";
}

void run(const SolveOptions& o) {
  const auto directions = parse_directions(o.dirs, o.dirs_file);
  if (directions.empty()) throw InputError("solve: give at least one direction with --dir X,Y,Z or --dirs FILE");
  const Geometry geometry = load_geometry(o.model);
  const Solver solver(geometry, solver_settings(geometry.spec, o.rays));
  for (const auto& w : geometry.warnings) std::cerr << "facetray: warning: " << w << "\n";
  nlohmann::json results = nlohmann::json::array();
  for (const auto& d : directions) {
    const DirectionResult r = solver.solve(d);
    if (!r.tolerance_met)
      std::cerr << "facetray: warning: the tolerance is not met at the finest pixel allowed (R/4096 or the memory "
                   "budget); the error reported is the estimate reached\n";
    if (o.json) {
      results.push_back(result_json(r));
    } else {
      print_text(r);
    }
  }
  if (o.json) std::cout << nlohmann::json{{"results", results}}.dump(2) << "\n";
}

const Command solve_command("solve", "Ray-trace SRP and drag forces and torques for body-frame directions",
                            [](CLI::App& sub) {
  auto o = std::make_shared<SolveOptions>();
  sub.add_option("MODEL", o->model, "Model TOML file, or a bare mesh file")->required();
  sub.add_option("--dir", o->dirs, "Direction X,Y,Z toward the Sun / along v_rel (body frame; repeatable)");
  sub.add_option("--dirs", o->dirs_file, "File with one X,Y,Z direction per line");
  sub.add_flag("--json", o->json, "Print JSON {\"results\": [...]}");
  add_ray_options(sub, o->rays);
  sub.callback([o] { run(*o); });
});

}  // namespace
}  // namespace facetray::cli
