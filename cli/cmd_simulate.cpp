// `facetray simulate TABLE --model MODEL --orbit ... --epoch ...`: free attitude motion under the tabulated SRP and
// drag, gravity gradient and magnetic torques, with optional RCD control (docs/simulate.md).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <filesystem>
#include <numbers>
#include <regex>
#include <sstream>

#include "builder/progress.hpp"
#include "cli/command.hpp"
#include "cli/control_file.hpp"
#include "cli/directions.hpp"
#include "cli/flight.hpp"
#include "cli/json_out.hpp"
#include "cli/simulate_plot.hpp"
#include "dynamics/simulation.hpp"
#include "environment/attitude.hpp"
#include "tables/input_error.hpp"
#include "tables/text_io.hpp"

namespace facetray::cli {
namespace {

using dyn::kSourceCount;
using dyn::SimulateResult;
using dyn::SimulationSettings;
using dyn::Source;
using dyn::source_name;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr long long kMaxRows = 2000000;  // bounds memory (each row is ~0.4 kB)
constexpr double kMaxRate = 100.0;        // rad/s: |--initial-rate| above it is a unit slip (deg/s, rpm), not a craft

struct SimulateOptions {
  FlightOptions flight;
  std::string initial_attitude = "nadir", initial_rate, initial_offset, torques = "srp,drag,gg,mag";
  std::string control = "none", reference, pointing_axis = "all", step = "10s", settle = "0s", out, plot;
  double max_step = 10.0, tolerance = 1e-10;
  bool no_damping = false, json = false, quiet = false;
};

// "srp,drag,gg,mag" -> the enabled sources; all, none, and the long names gravity_gradient and magnetic too.
std::array<bool, kSourceCount - 1> parse_torques(const std::string& list) {
  std::array<bool, kSourceCount - 1> on{};
  for (const auto& part : text::split(list, ',')) {
    const std::string name(text::trim(part));
    if (name == "none" && list == "none") return on;
    if (name == "all") {
      on.fill(true);
      on[static_cast<int>(Source::drag_damping)] = false;  // not a source to switch: it follows drag and the table
      continue;
    }
    Source s;
    if (name == "srp") s = Source::srp;
    else if (name == "albedo") s = Source::albedo;
    else if (name == "ir") s = Source::ir;
    else if (name == "drag") s = Source::drag;
    else if (name == "gg" || name == "gravity_gradient") s = Source::gravity_gradient;
    else if (name == "mag" || name == "magnetic") s = Source::magnetic;
    else
      throw InputError("--torques: unknown source '" + name +
                       "' (allowed: srp, albedo, ir, drag, gg, mag, all, or none alone)");
    on[static_cast<int>(s)] = true;
  }
  return on;
}

std::optional<Eigen::Vector3d> parse_axis_option(const std::string& text) {
  if (text == "all") return std::nullopt;
  return env::parse_body_axis(text, "--pointing-axis (or all)");
}

struct Stats {
  double mean = 0.0, rms = 0.0, max = 0.0, p95 = 0.0;
  size_t count = 0;
};

Stats stats_of(std::vector<double> v) {
  Stats s;
  s.count = v.size();
  if (v.empty()) return s;
  for (double x : v) {
    s.mean += x;
    s.rms += x * x;
    s.max = std::max(s.max, x);
  }
  s.mean /= double(v.size());
  s.rms = std::sqrt(s.rms / double(v.size()));
  std::sort(v.begin(), v.end());
  s.p95 = v[std::min(v.size() - 1, static_cast<size_t>(std::ceil(0.95 * double(v.size()))) - 1)];
  return s;
}

void write_csv(const SimulateResult& r, const SimulationSettings& s, const dyn::RigidBody& body,
               const std::filesystem::path& path) {
  text::write_atomically(path, [&](std::ostream& out) {
    out << "t_s,q_w,q_x,q_y,q_z,w_x_rad_s,w_y_rad_s,w_z_rad_s,roll_deg,pitch_deg,yaw_deg,pointing_error_deg,lit,"
           "density_kg_m3,b_x_T,b_y_T,b_z_T";
    for (int k = 0; k < kSourceCount; ++k) {
      const std::string n = source_name(static_cast<Source>(k));
      out << "," << n << "_tx_Nm," << n << "_ty_Nm," << n << "_tz_Nm";
    }
    if (s.rcd) {
      for (const auto& p : s.rcd->panels) out << ",rcd_" << p.material;
      out << ",u_x_Nm,u_y_Nm,u_z_Nm";
    }
    out << ",h_x_Nms,h_y_Nms,h_z_Nms,impulse_x_Nms,impulse_y_Nms,impulse_z_Nms,energy_J,work_J\n";
    char buf[64];
    auto put = [&](double v) {
      std::snprintf(buf, sizeof buf, ",%.12g", v);
      out << buf;
    };
    for (const auto& row : r.rows) {
      std::snprintf(buf, sizeof buf, "%.12g", row.state.t);
      out << buf;
      const Eigen::Quaterniond& q = row.state.q_bn;
      for (double v : {q.w(), q.x(), q.y(), q.z()}) put(v);
      for (int a = 0; a < 3; ++a) put(row.state.omega[a]);
      for (int a = 0; a < 3; ++a) put(row.rpy[a] / kDeg);
      put(row.pointing_error / kDeg);
      put(row.lit);
      put(row.density);
      for (int a = 0; a < 3; ++a) put(row.field_body[a]);
      for (const auto& t : row.torque)
        for (int a = 0; a < 3; ++a) put(t[a]);
      if (s.rcd) {
        for (size_t i = 0; i < s.rcd->panels.size(); ++i) out << "," << ((row.rcd_state >> i) & 1u);
        for (int a = 0; a < 3; ++a) put(row.rcd_command[a]);
      }
      const Eigen::Vector3d h = dyn::inertial_momentum(body, row.state);
      for (int a = 0; a < 3; ++a) put(h[a]);
      for (int a = 0; a < 3; ++a) put(row.impulse[a]);
      put(dyn::kinetic_energy(body, row.state));
      put(row.work);
      out << "\n";
    }
  });
}

// A redrawn line on a terminal, a plain line every 5 s in logs; silent for runs under 2 s.
class SimulateProgressPrinter {
 public:
  explicit SimulateProgressPrinter(bool tty) : tty_(tty), start_(std::chrono::steady_clock::now()) {}
  void operator()(double t, double duration) {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const bool final = t >= duration;
    if (wall < 2.0 || (!final && wall - last_ < (tty_ ? 0.1 : 5.0))) return;
    last_ = wall;
    const double eta = t > 0.0 ? wall * (duration - t) / t : NAN;
    char line[160];
    std::snprintf(line, sizeof line, "simulate: t = %.0f / %.0f s (%.1f%%), %.0f s simulated per s, ETA %s", t,
                  duration, 100.0 * t / duration, t / wall, format_duration(eta).c_str());
    std::cerr << (tty_ ? "\r\x1b[K" : "") << line << (tty_ && !final ? "" : "\n") << std::flush;
    drawn_ = true;
  }

 private:
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  double last_ = 0.0;
  bool drawn_ = false;
};

void run_simulate(const SimulateOptions& o) {
  const Flight flight = load_flight(o.flight);
  if (!flight.model.inertia)
    throw InputError(flight.model.file.string() + ": simulate needs [mass] inertia (kg m^2 about the centre of mass)");
  dyn::SimulationInputs in;
  in.loads = flight.setup();
  in.body.inertia = *flight.model.inertia;
  if (flight.model.wheel_momentum) in.body.wheel_momentum = *flight.model.wheel_momentum;
  in.duration = flight.duration;
  in.drag_rate_note = flight.drag_rate_dropped;
  for (const auto& m : flight.model.materials) in.materials[m.name] = {m.specular, m.diffuse, m.drag_cd};
  SimulationSettings s;
  s.initial_attitude = o.initial_attitude;
  if (!o.initial_rate.empty()) {
    s.initial_rate = parse_vector(o.initial_rate, "--initial-rate");
    if (s.initial_rate->norm() > kMaxRate)
      throw InputError("--initial-rate: |w| must be at most " + std::to_string(int(kMaxRate)) + " rad/s");
  }
  if (!o.initial_offset.empty()) s.initial_offset = parse_vector(o.initial_offset, "--initial-offset") * kDeg;
  s.enabled = parse_torques(o.torques);
  s.damping = !o.no_damping;
  if (o.control != "none") {
    if (o.control.rfind("rcd:", 0) != 0 || o.control.size() == 4)
      throw InputError("--control: expected rcd:FILE.toml or none, got '" + o.control + "'");
    s.rcd = load_rcd_settings(o.control.substr(4));
    if (flight.duration / s.rcd->update_interval > double(kMaxRows))
      throw InputError(s.rcd->source + ": [rcd] update_interval: more than " + std::to_string(kMaxRows) +
                       " controller updates over --duration; use a longer interval");
  }
  s.reference = o.reference;
  s.pointing_axis = parse_axis_option(o.pointing_axis);
  s.step = parse_duration(o.step, "--step", flight.period);
  if (s.step > flight.duration) throw InputError("--step: longer than --duration");
  if (flight.duration / s.step > double(kMaxRows))
    throw InputError("--step: more than " + std::to_string(kMaxRows) + " rows; use a longer step");
  // Zero is a valid settle span in any unit (parse_duration wants a positive span).
  static const std::regex zero(R"(0+(\.0*)?(s|min|h|d|orbits?))");
  const double settle = std::regex_match(o.settle, zero) ? 0.0 : parse_duration(o.settle, "--settle", flight.period);
  if (settle >= flight.duration) throw InputError("--settle: must be shorter than --duration");
  // Floors that keep t + dt > t and a run's step count bounded.
  if (!std::isfinite(o.max_step) || !(o.max_step >= 1e-3)) throw InputError("--max-step: must be >= 1e-3 s");
  if (!std::isfinite(o.tolerance) || !(o.tolerance >= 1e-14) || o.tolerance >= 1e-2)
    throw InputError("--tolerance: must be in [1e-14, 1e-2)");
  // Outputs are checked before the run: a typo must not cost a long run, nor leave one file without the other.
  for (const auto& [path, option] : {std::pair{o.out, "--out"}, std::pair{o.plot, "--plot"}}) {
    if (path.empty()) continue;
    const std::filesystem::path folder = std::filesystem::absolute(path).parent_path();
    if (!std::filesystem::is_directory(folder))
      throw InputError(std::string(option) + ": the folder " + folder.string() + " does not exist");
  }
  if (!o.out.empty() && !o.plot.empty() &&
      std::filesystem::absolute(o.out).lexically_normal() == std::filesystem::absolute(o.plot).lexically_normal())
    throw InputError("--plot: the same file as --out");
  s.integrator.max_step = o.max_step;
  s.integrator.abs_tolerance = s.integrator.rel_tolerance = o.tolerance;
  s.integrator.initial_step = std::min(0.1, o.max_step);

  SimulateProgressPrinter printer(::isatty(STDERR_FILENO) == 1);
  dyn::SimulateProgress progress;
  if (!o.quiet) progress = [&](double t, double d) { printer(t, d); };
  const SimulateResult r = dyn::run_simulation(in, s, progress);
  const dyn::RigidBody& body = in.body;
  if (!o.out.empty()) write_csv(r, s, body, o.out);
  if (!o.plot.empty()) write_simulate_plot(r, o.plot);

  std::vector<double> err, roll, pitch, yaw;
  for (const auto& row : r.rows)
    if (row.state.t >= settle) {
      err.push_back(row.pointing_error / kDeg);
      roll.push_back(std::abs(row.rpy.x()) / kDeg);
      pitch.push_back(std::abs(row.rpy.y()) / kDeg);
      yaw.push_back(std::abs(row.rpy.z()) / kDeg);
    }
  const Stats e = stats_of(err);
  const dyn::SimulateRow& first = r.rows.front();
  const dyn::SimulateRow& last = r.rows.back();
  const Eigen::Vector3d h0 = dyn::inertial_momentum(body, first.state), h1 = dyn::inertial_momentum(body, last.state);
  const Eigen::Vector3d dh = h1 - h0;
  // dH/dt = T in ECI: the change of momentum against the integrated torque (a conservation check).
  const double impulse_error = (dh - last.impulse).norm() / std::max({dh.norm(), last.impulse.norm(), 1e-300});
  const double e0 = dyn::kinetic_energy(body, first.state), e1 = dyn::kinetic_energy(body, last.state);
  // dE/dt = w . T (the rotor's torque-free spin leaves E = 1/2 w^T I w changed by the external torque only).
  // Relative to the larger energy: a run from rest starts with E = 0.
  const double energy_scale = std::max({e0, e1, std::abs(last.work), 1e-300});
  const double energy_balance = (e1 - e0 - last.work) / energy_scale;
  const double energy_change = e0 > 0.0 ? (e1 - e0) / e0 : NAN;  // JSON null from rest
  std::string sources;
  for (int k = 0; k < kSourceCount - 1; ++k)
    if (s.enabled[k]) sources += std::string(sources.empty() ? "" : ",") + source_name(static_cast<Source>(k));
  if (r.damping_used) sources += ",drag_damping";
  if (sources.empty()) sources = "none";

  if (o.json) {
    nlohmann::json panels = nlohmann::json::array();
    if (s.rcd)
      for (const auto& p : s.rcd->panels) panels.push_back(p.material);
    const nlohmann::json j = {
        {"duration_s", flight.duration},
        {"period_s", flight.period},
        {"rows", r.rows.size()},
        {"initial_attitude", r.initial_description},
        {"reference", r.reference_description},
        {"pointing_axis", o.pointing_axis},
        {"torques", sources},
        {"damping", r.damping_used},
        {"damping_note", r.damping_note},
        {"control", o.control},
        {"rcd_panels", panels},
        {"settle_s", settle},
        {"pointing_error_deg", {{"mean", e.mean}, {"rms", e.rms}, {"max", e.max}, {"p95", e.p95}}},
        {"max_abs_deg",
         {{"roll", stats_of(roll).max}, {"pitch", stats_of(pitch).max}, {"yaw", stats_of(yaw).max}}},
        {"final_rate_rad_s", vec_json(last.state.omega)},
        {"final_q", {last.state.q_bn.w(), last.state.q_bn.x(), last.state.q_bn.y(), last.state.q_bn.z()}},
        {"momentum_initial_Nms", vec_json(h0)},
        {"momentum_final_Nms", vec_json(h1)},
        {"torque_impulse_Nms", vec_json(last.impulse)},
        {"impulse_balance_error", impulse_error},
        {"energy_initial_J", e0},
        {"energy_final_J", e1},
        {"torque_work_J", last.work},
        {"energy_relative_change", std::isfinite(energy_change) ? nlohmann::json(energy_change) : nlohmann::json()},
        {"energy_balance_error", energy_balance},
        {"energy_balance_J", e1 - e0 - last.work},
        {"steps", r.steps},
        {"torque_evaluations", r.evaluations},
        {"wall_s", r.wall_seconds},
        {"out", o.out.empty() ? nlohmann::json() : nlohmann::json(o.out)}};
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << std::setprecision(5) << "simulate: " << flight.duration << " s (" << flight.duration / flight.period
            << " orbits), " << r.rows.size() << " rows every " << s.step << " s; " << r.steps << " steps, "
            << r.evaluations << " torque evaluations, " << r.wall_seconds << " s wall\n"
            << "initial attitude: " << r.initial_description << "; reference: " << r.reference_description
            << (s.pointing_axis ? "; pointing axis " + o.pointing_axis : "; whole attitude") << "\n"
            << "torques: " << sources << (r.damping_used ? "" : "  (no aerodynamic damping: " + r.damping_note + ")")
            << "; control: " << o.control << "\n\n"
            << "pointing error (deg, t >= " << settle << " s): mean " << e.mean << ", RMS " << e.rms << ", 95 % "
            << e.p95 << ", max " << e.max << "\n"
            << "max |roll|, |pitch|, |yaw| vs LVLH (deg): " << stats_of(roll).max << ", " << stats_of(pitch).max
            << ", " << stats_of(yaw).max << "\n"
            << "final body rate (rad/s): [" << last.state.omega.x() << ", " << last.state.omega.y() << ", "
            << last.state.omega.z() << "]\n"
            << "momentum (ECI, N m s): initial [" << h0.x() << ", " << h0.y() << ", " << h0.z() << "], final ["
            << h1.x() << ", " << h1.y() << ", " << h1.z() << "], |H| " << h1.norm() << "\n"
            << "  change vs integrated torque: relative difference " << impulse_error << "\n"
            << "energy (J): initial " << e0 << ", final " << e1 << " (relative change " << energy_change
            << "); torque work " << last.work << ", balance error " << e1 - e0 - last.work << " J ("
            << energy_balance << " of the larger energy)\n";
  if (!o.out.empty()) std::cout << "history written to " << o.out << "\n";
  if (!o.plot.empty()) std::cout << "plot written to " << o.plot << "\n";
}

const Command kSimulate(
    "simulate", "Free attitude motion under the table's and the environment's torques", [](CLI::App& sub) {
      auto o = std::make_shared<SimulateOptions>();
      add_flight_options(sub, o->flight);
      sub.add_option("--initial-attitude", o->initial_attitude,
                     "nadir[:yaw=DEG] | inertial:q=W,X,Y,Z | sun[:axis=AX][,secondary=AX] | "
                     "velocity[:axis=AX][,secondary=AX] | file:PATH")
          ->capture_default_str();
      sub.add_option("--initial-rate", o->initial_rate,
                     "Body rate relative to inertial space X,Y,Z (rad/s, body axes); default: the attitude's own");
      sub.add_option("--initial-offset", o->initial_offset,
                     "Roll,pitch,yaw (deg, 3-2-1) of the body from the initial attitude");
      sub.add_option("--torques", o->torques, "Sources: srp, albedo, ir, drag, gg, mag, all, or none")
          ->capture_default_str();
      sub.add_flag("--no-damping", o->no_damping, "Leave out the aerodynamic damping of drag_rate channels");
      sub.add_option("--control", o->control, "rcd:FILE.toml (reflectivity control) or none")->capture_default_str();
      sub.add_option("--reference", o->reference, "Attitude the pointing error is measured to (default: initial)");
      sub.add_option("--pointing-axis", o->pointing_axis, "all (whole attitude) or a body axis: +x, -x, ... -z")
          ->capture_default_str();
      sub.add_option("--step", o->step, "Output interval: a number with s, min, h, d or orbits")
          ->capture_default_str();
      sub.add_option("--settle", o->settle, "Leave this first span out of the pointing statistics")
          ->capture_default_str();
      sub.add_option("--max-step", o->max_step, "Longest integrator step, s")->capture_default_str();
      sub.add_option("--tolerance", o->tolerance, "Integrator tolerance, absolute and relative")
          ->capture_default_str();
      sub.add_option("--out", o->out, "History CSV to write (atomically)");
      sub.add_option("--plot", o->plot, "PNG of the attitude, rates and torques over time");
      sub.add_flag("--json", o->json, "Print the summary as JSON");
      sub.add_flag("--quiet", o->quiet, "No progress output");
      sub.callback([o] { run_simulate(*o); });
    });

}  // namespace
}  // namespace facetray::cli
