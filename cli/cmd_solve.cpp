// `facetray solve MODEL --dir X,Y,Z [--dir ...] [--dirs FILE] [--json] [--format basilisk-xml --out FILE
// [--solar-flux W_m2]] [--rate-derivatives] [--body-rate X,Y,Z --speed V]`: ray-traced SRP and drag per
// direction, optionally as Basilisk's lookup XML too; the drag's rate derivatives, or the drag of a rotating body.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <optional>

#include "cli/command.hpp"
#include "cli/directions.hpp"
#include "cli/export_basilisk.hpp"
#include "cli/json_out.hpp"
#include "cli/ray_options.hpp"
#include "environment/constants.hpp"
#include "facetray/version.hpp"
#include "geometry/geometry.hpp"
#include "solver/solver.hpp"
#include "solver/table_builder.hpp"
#include "tables/input_error.hpp"
#include "tables/text_io.hpp"

namespace facetray::cli {
namespace {

struct SolveOptions {
  std::string model;
  std::vector<std::string> dirs;
  std::string dirs_file;
  bool json = false;
  RayOptions rays;
  std::string format, out;                 // --format basilisk-xml --out FILE: the results as a lookup file too
  double solar_flux = env::kSolarFlux1AU;  // W/m^2 at 1 AU, basilisk-xml only
  bool solar_flux_given = false;
  bool rate_derivatives = false;  // report d(F/q)/dOmega and d(T/q)/dOmega (docs/physics.md)
  std::string body_rate;          // "X,Y,Z" rad/s, body axes; needs --speed
  std::optional<double> speed;    // m/s, V of the centre of mass relative to the air
};

// Omega = omega / V (1/m) from --body-rate and --speed, or nullopt without --body-rate.
std::optional<Eigen::Vector3d> body_rate_over_speed(const SolveOptions& o) {
  if (o.body_rate.empty()) {
    if (o.speed) throw InputError("--speed: applies to --body-rate only");
    return std::nullopt;
  }
  const Eigen::Vector3d omega = parse_vector(o.body_rate, "--body-rate");  // InputError if malformed / non-finite
  if (!o.speed) throw InputError("--body-rate: needs --speed V (m/s, the speed relative to the air)");
  if (!(std::isfinite(*o.speed) && *o.speed > 0.0))
    throw InputError("--speed " + text::shortest(*o.speed) + ": expected a positive finite speed in m/s");
  return Eigen::Vector3d(omega / *o.speed);
}

nlohmann::json matrix_json(const Eigen::Matrix3d& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) rows.push_back(vec_json(m.row(i).transpose()));
  return rows;
}

// The option combinations, checked before any ray is cast; returns P at 1 AU (0 without --format).
double check_output_options(const SolveOptions& o) {
  if (!o.format.empty() && o.format != "basilisk-xml")
    throw InputError("--format: '" + o.format + "'; expected basilisk-xml");
  if (!o.format.empty() && o.out.empty()) throw InputError("--out: required with --format basilisk-xml");
  if (o.format.empty() && !o.out.empty()) throw InputError("--out: needs --format basilisk-xml");
  if (o.format.empty() && o.solar_flux_given) throw InputError("--solar-flux: applies to --format basilisk-xml only");
  return o.format.empty() ? 0.0 : basilisk_pressure_1au(o.solar_flux);
}

nlohmann::json result_json(const DirectionResult& r) {
  return {{"dir", vec_json(r.dir)},
          {"srp", wrench_json(r.srp)},
          {"drag", wrench_json(r.drag)},
          {"lit_area", r.lit_area},
          {"rays", r.rays},
          {"secondary_rays", r.secondary_rays},
          {"deepest_stack", r.deepest_stack},
          {"tolerance_met", r.tolerance_met},
          {"method", to_string(r.method)},
          {"error",
           {{"srp_force", r.err_srp_force},
            {"srp_torque", r.err_srp_torque},
            {"drag_force", r.err_drag_force},
            {"drag_torque", r.err_drag_torque},
            {"tessellation_area", r.tessellation_area},  // m^2, STEP/IGES (docs/step-iges.md); 0 otherwise
            {"srp_force_in_flight", r.err_srp_force_in_flight},
            {"srp_torque_in_flight", r.err_srp_torque_in_flight},
            {"srp_force_monte_carlo", r.err_srp_force_monte_carlo},
            {"srp_torque_monte_carlo", r.err_srp_torque_monte_carlo}}},
          {"energy",
           {{"retained", r.energy.retained},
            {"reflected_escaped", r.energy.reflected_escaped},
            {"emitted_escaped", r.energy.emitted_escaped},
            {"in_flight", r.energy.in_flight},
            {"retained_standard_error", r.energy.retained_standard_error}}}};
}

void print_text(const DirectionResult& r, bool rate) {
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
  if (!rate) return;
  auto m = [&](const Eigen::Matrix3d& x) {
    return "[" + v(x.row(0)) + ", " + v(x.row(1)) + ", " + v(x.row(2)) + "]";
  };
  std::cout << "  drag rate  d(F/q)/dOmega " << m(r.drag_rate.force) << " m^3\n"
            << "             d(T/q)/dOmega " << m(r.drag_rate.torque) << " m^4   (Omega = omega / V)\n";
}

void run(const SolveOptions& o) {
  const double pressure = check_output_options(o);
  body_rate_over_speed(o);  // bad --body-rate / --speed input fails before the model is read
  const auto directions = parse_directions(o.dirs, o.dirs_file);
  if (directions.empty()) throw InputError("solve: give at least one direction with --dir X,Y,Z or --dirs FILE");
  const Geometry geometry = load_geometry(o.model);
  SolverSettings settings = solver_settings(geometry.spec, o.rays);
  settings.rate_derivatives = o.rate_derivatives;
  settings.body_rate = body_rate_over_speed(o);
  const Solver solver(geometry, settings);
  for (const auto& w : geometry.warnings) std::cerr << "facetray: warning: " << w << "\n";
  nlohmann::json results = nlohmann::json::array();
  std::vector<BasiliskEntry> entries;
  for (const auto& d : directions) {
    const DirectionResult r = solver.solve(d);
    if (!o.format.empty()) entries.push_back({r.dir, pressure * r.srp.force, pressure * r.srp.torque});
    if (!r.tolerance_met)
      std::cerr << "facetray: warning: the tolerance is not met at the finest pixel allowed (R/4096 or the memory "
                   "budget); the error reported is the estimate reached\n";
    if (o.json) {
      results.push_back(result_json(r));
      if (o.rate_derivatives)
        results.back()["drag_rate"] = {{"force", matrix_json(r.drag_rate.force)},
                                       {"torque", matrix_json(r.drag_rate.torque)}};
    } else {
      print_text(r, o.rate_derivatives);
    }
  }
  if (o.json) std::cout << nlohmann::json{{"results", results}}.dump(2) << "\n";
  if (o.format.empty()) return;
  const Eigen::Vector3d& ref = geometry.spec.reference_point;
  write_basilisk_xml(o.out, entries,
                     {{"generator", std::string("facetray ") + FACETRAY_VERSION + " solve, format basilisk-xml"},
                      {"model_name", geometry.spec.name},
                      {"model_hash", model_hash(geometry.spec, solver.settings())},
                      {"solar_flux_1au_W_m2", text::shortest(o.solar_flux)},
                      {"pressure_1au_Pa", text::shortest(pressure)},
                      {"torque_about_m", text::shortest(ref.x()) + " " + text::shortest(ref.y()) + " " +
                                             text::shortest(ref.z())},
                      {"units", "sHat_B unit vector toward the Sun (body frame); force_B N; torque_B N m; at 1 AU"}});
  if (!o.json)
    std::cout << "wrote " << o.out << ": basilisk-xml, " << entries.size() << " directions, at 1 AU with solar flux "
              << text::shortest(o.solar_flux) << " W/m^2\n";
}

const Command solve_command("solve", "Ray-trace SRP and drag forces and torques for body-frame directions",
                            [](CLI::App& sub) {
  auto o = std::make_shared<SolveOptions>();
  sub.add_option("MODEL", o->model, "Model TOML file, or a bare mesh file")->required();
  sub.add_option("--dir", o->dirs, "Direction X,Y,Z toward the Sun / along v_rel (body frame; repeatable)");
  sub.add_option("--dirs", o->dirs_file, "File with one X,Y,Z direction per line");
  sub.add_flag("--json", o->json, "Print JSON {\"results\": [...]}");
  sub.add_option("--format", o->format, "Also write the results as: basilisk-xml (needs --out)");
  sub.add_option("--out", o->out, "Output file of --format (written atomically: temp file, then rename)");
  CLI::Option* flux = sub.add_option("--solar-flux", o->solar_flux,
                                     "Solar flux at 1 AU, W/m^2 (basilisk-xml: force = flux / c * force/P)")
                          ->capture_default_str();
  sub.add_flag("--rate-derivatives", o->rate_derivatives,
               "Also report drag_rate: d(F/q)/dOmega (m^3) and d(T/q)/dOmega (m^4), Omega = omega / V");
  sub.add_option("--body-rate", o->body_rate,
                 "Body rate X,Y,Z, rad/s, body axes: drag at the local flow dir + omega/V x (x - p) (needs --speed)");
  sub.add_option("--speed", o->speed, "Speed V relative to the air, m/s (with --body-rate)");
  add_ray_options(sub, o->rays);
  sub.callback([o, flux] {
    o->solar_flux_given = flux->count() > 0;
    run(*o);
  });
});

}  // namespace
}  // namespace facetray::cli
