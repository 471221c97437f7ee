// `facetray orbit TABLE --model MODEL --orbit ... --epoch ...`: disturbance force and torque history along an
// orbit from an attitude table plus the environment models, and the torque budget summary (docs/orbit.md).
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "cli/command.hpp"
#include "cli/flight.hpp"
#include "cli/json_out.hpp"
#include "environment/disturbances.hpp"
#include "environment/torque_budget.hpp"
#include "geometry/model.hpp"
#include "tables/input_error.hpp"
#include "tables/table.hpp"
#include "tables/text_io.hpp"

namespace facetray::cli {
namespace {

using env::Disturbance;
using env::kDisturbanceCount;

struct OrbitOptions {
  FlightOptions flight;
  std::string attitude = "nadir", step = "10s", out;
  bool json = false;
};

constexpr long long kMaxSamples = 2000000;  // bounds memory (each sample is ~0.5 kB)

struct History {
  std::vector<double> t;
  std::vector<env::DisturbanceSample> samples;
};

void write_history_csv(const History& h, const std::filesystem::path& path) {
  text::write_atomically(path, [&](std::ostream& out) {
    out << "t_s,x_m,y_m,z_m,altitude_km,q_w,q_x,q_y,q_z,sun_x,sun_y,sun_z,lit,density_kg_m3";
    for (int d = 0; d < kDisturbanceCount; ++d) {
      const std::string n = env::disturbance_name(static_cast<Disturbance>(d));
      out << "," << n << "_fx_N," << n << "_fy_N," << n << "_fz_N," << n << "_tx_Nm," << n << "_ty_Nm," << n
          << "_tz_Nm";
    }
    out << "\n";
    char buf[64];
    auto put = [&](double v) {
      std::snprintf(buf, sizeof buf, ",%.12g", v);
      out << buf;
    };
    for (const auto& s : h.samples) {
      std::snprintf(buf, sizeof buf, "%.12g", s.t);
      out << buf;
      for (int a = 0; a < 3; ++a) put(s.state.r[a]);
      put(s.altitude / 1000.0);
      put(s.q_bn.w());
      put(s.q_bn.x());
      put(s.q_bn.y());
      put(s.q_bn.z());
      for (int a = 0; a < 3; ++a) put(s.sun_body[a]);
      put(s.lit);
      put(s.density);
      for (const auto& w : s.loads) {
        for (int a = 0; a < 3; ++a) put(w.force[a]);
        for (int a = 0; a < 3; ++a) put(w.torque[a]);
      }
      out << "\n";
    }
  });
}

std::string vec_text(const Eigen::Vector3d& v, int precision = 4) {
  std::ostringstream s;
  s << std::setprecision(precision) << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return s.str();
}

// One classic estimate beside its ray-traced peak; estimate NaN when an input is missing.
struct Classic {
  std::string name, formula;
  double estimate, ray_traced;
  nlohmann::json inputs;
};

void run_orbit(const OrbitOptions& o) {
  const Flight flight = load_flight(o.flight);
  const ModelSpec& model = flight.model;
  const Table& table = *flight.table;
  const env::Epoch& epoch = flight.epoch;
  const env::KeplerOrbit& orbit = *flight.orbit;
  const double period = flight.period;
  const double duration = flight.duration;
  const double step = parse_duration(o.step, "--step", period);
  if (step > duration) throw InputError("--step: longer than --duration");
  if (duration / step > kMaxSamples)
    throw InputError("--step: " + std::to_string(static_cast<long long>(duration / step)) + " samples exceed the " +
                     std::to_string(kMaxSamples) + " limit; use a longer step");
  const auto attitude = env::make_attitude(o.attitude, "--attitude");
  const auto& atmosphere = flight.atmosphere;

  env::DisturbanceSetup setup = flight.setup();
  setup.attitude = attitude.get();

  History h;
  const long long n = static_cast<long long>(std::floor(duration / step * (1.0 + 1e-12)));
  for (long long k = 0; k <= n; ++k) h.t.push_back(std::min(k * step, duration));
  if (duration - h.t.back() > 1e-9 * duration) h.t.push_back(duration);
  h.samples.reserve(h.t.size());
  for (double t : h.t) h.samples.push_back(env::evaluate_disturbances(setup, t));
  if (!o.out.empty()) write_history_csv(h, o.out);

  // Per-disturbance statistics and momentum.
  nlohmann::json dist = nlohmann::json::object();
  std::vector<env::TorqueStats> stats(kDisturbanceCount);
  std::vector<std::optional<env::MomentumBudget>> budgets(kDisturbanceCount);
  for (int d = 0; d < kDisturbanceCount; ++d) {
    std::vector<Eigen::Vector3d> torque;
    for (const auto& s : h.samples) torque.push_back(s.loads[d].torque);
    stats[d] = env::torque_stats(h.t, torque);
    budgets[d] = env::momentum_budget(h.t, torque, period);
    nlohmann::json j = {{"peak", stats[d].peak}, {"mean", stats[d].mean}, {"rms", stats[d].rms}};
    j["secular_per_orbit"] = budgets[d] ? vec_json(budgets[d]->secular) : nlohmann::json();
    j["cyclic_peak_to_peak"] = budgets[d] ? vec_json(budgets[d]->cyclic) : nlohmann::json();
    dist[env::disturbance_name(static_cast<Disturbance>(d))] = j;
  }

  // Classic estimates from the table and the model, with the worst values met along this orbit.
  const env::TableExtent ext = env::table_extent(table);
  double r_min = INFINITY, p_max = 0.0, rho_v2_max = 0.0, b_max = 0.0;
  for (const auto& s : h.samples) {
    r_min = std::min(r_min, s.state.r.norm());
    p_max = std::max(p_max, s.srp_pressure);
    rho_v2_max = std::max(rho_v2_max, s.density * s.speed_rel * s.speed_rel);
    b_max = std::max(b_max, s.field_body.norm());
  }
  double q = 0.0, cd = 0.0;
  for (const auto& m : model.materials) {
    q = std::max(q, m.specular + m.diffuse);
    cd = std::max(cd, m.drag_cd);
  }
  auto peak = [&](Disturbance d) { return stats[static_cast<int>(d)].peak; };
  std::vector<Classic> classic;
  {
    double est = NAN, i_max = NAN, i_min = NAN;
    if (model.inertia) {
      const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(*model.inertia).eigenvalues();
      i_max = ev.maxCoeff();
      i_min = ev.minCoeff();
      est = env::classic_gravity_gradient(env::kMuEarth, r_min, i_max, i_min);
    }
    classic.push_back({"gravity_gradient",
                       "3 mu / (2 R^3) |I_max - I_min|",
                       est,
                       peak(Disturbance::gravity_gradient),
                       {{"R_m", r_min}, {"I_max", i_max}, {"I_min", i_min}}});
  }
  classic.push_back({"srp",
                     "P A_s (1 + q) (c_ps - c_g)",
                     env::classic_srp(p_max, ext.max_lit_area, q, ext.srp_lever),
                     peak(Disturbance::srp),
                     {{"P_Pa", p_max}, {"A_s_m2", ext.max_lit_area}, {"q", q}, {"lever_m", ext.srp_lever}}});
  classic.push_back(
      {"drag",
       "1/2 rho V^2 A_s C_D (c_pa - c_g)",
       env::classic_aero(rho_v2_max, ext.max_lit_area, cd, ext.drag_lever),
       peak(Disturbance::drag),
       {{"rho_V2_max", rho_v2_max}, {"A_s_m2", ext.max_lit_area}, {"C_D", cd}, {"lever_m", ext.drag_lever}}});
  const double d_norm = model.residual_dipole ? model.residual_dipole->norm() : NAN;
  classic.push_back({"magnetic",
                     "D B_max",
                     env::classic_magnetic(d_norm, b_max),
                     peak(Disturbance::magnetic),
                     {{"D_Am2", d_norm}, {"B_max_T", b_max}}});

  int dominant = 0;
  for (int d = 1; d < kDisturbanceCount - 1; ++d)
    if (stats[d].peak > stats[dominant].peak) dominant = d;
  const std::string dominant_name = env::disturbance_name(static_cast<Disturbance>(dominant));
  const env::KeplerElements& el = orbit.elements();

  if (o.json) {
    auto num_or_null = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
    nlohmann::json cj = nlohmann::json::object();
    for (const auto& c : classic) {  // nlohmann::json writes NaN inputs (missing inertia / dipole) as null
      cj[c.name] = {{"formula", c.formula},
                    {"estimate", num_or_null(c.estimate)},
                    {"ray_traced_peak", c.ray_traced},
                    {"inputs", c.inputs}};
    }
    const nlohmann::json j = {{"orbit",
                               {{"a_m", el.a},
                                {"e", el.e},
                                {"i_deg", el.i / env::kDeg},
                                {"raan_deg", el.raan / env::kDeg},
                                {"argp_deg", el.argp / env::kDeg},
                                {"nu_deg", el.nu / env::kDeg},
                                {"j2", o.flight.j2},
                                {"period_s", period},
                                {"perigee_altitude_m", orbit.perigee_altitude()},
                                {"apogee_altitude_m", orbit.apogee_altitude()}}},
                              {"epoch", env::format_epoch(epoch)},
                              {"duration_s", duration},
                              {"step_s", step},
                              {"samples", h.samples.size()},
                              {"whole_orbits", budgets[0] ? budgets[0]->whole_orbits : 0},
                              {"attitude", attitude->describe()},
                              {"atmosphere", atmosphere->name()},
                              {"shadow", o.flight.shadow},
                              {"sun", o.flight.sun},
                              {"centre_of_mass", vec_json(table.reference_point())},
                              {"units", {{"torque", "N m"}, {"momentum", "N m s"}}},
                              {"disturbances", dist},
                              {"classic", cj},
                              {"dominant", dominant_name},
                              {"out", o.out.empty() ? nlohmann::json() : nlohmann::json(o.out)}};
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << std::setprecision(6) << "orbit: a = " << el.a / 1000.0 << " km, e = " << el.e
            << ", i = " << el.i / env::kDeg << " deg, RAAN = " << el.raan / env::kDeg
            << " deg, argp = " << el.argp / env::kDeg << " deg, nu0 = " << el.nu / env::kDeg << " deg; period "
            << period / 60.0 << " min; J2 " << (o.flight.j2 ? "on" : "off") << "\n"
            << "epoch " << env::format_epoch(epoch) << "; " << h.samples.size() << " samples over " << duration
            << " s (" << duration / period << " orbits), step " << step << " s\n"
            << "attitude: " << attitude->describe() << "; atmosphere: " << atmosphere->name()
            << "; shadow: " << o.flight.shadow << "; Sun: " << o.flight.sun << "\n"
            << "torques in body axes about the centre of mass " << vec_text(table.reference_point()) << " m\n\n";
  std::cout << std::left << std::setw(18) << "disturbance" << std::right << std::setw(12) << "peak N m" << std::setw(12)
            << "mean N m" << std::setw(12) << "RMS N m"
            << "   secular N m s/orbit [x, y, z]   cyclic p-p N m s [x, y, z]\n";
  for (int d = 0; d < kDisturbanceCount; ++d) {
    std::cout << std::left << std::setw(18) << env::disturbance_name(static_cast<Disturbance>(d)) << std::right
              << std::setprecision(4) << std::setw(12) << stats[d].peak << std::setw(12) << stats[d].mean
              << std::setw(12) << stats[d].rms << "   ";
    if (budgets[d])
      std::cout << vec_text(budgets[d]->secular, 3) << "   " << vec_text(budgets[d]->cyclic, 3) << "\n";
    else
      std::cout << "(less than one orbit simulated)\n";
  }
  std::cout << "\nclassic estimates (SMAD) beside the ray-traced peaks, N m:\n";
  for (const auto& c : classic) {
    std::cout << "  " << std::left << std::setw(18) << c.name << std::right << std::setprecision(4);
    if (std::isfinite(c.estimate))
      std::cout << std::setw(12) << c.estimate;
    else
      std::cout << std::setw(12) << "n/a";
    std::cout << "  (" << c.formula << ")  ray-traced peak " << c.ray_traced << "\n";
  }
  std::cout << "  inputs: A_s = " << ext.max_lit_area << " m^2 (max lit_area), q = " << q
            << " (max rho_s + rho_d), c_ps - c_g = " << ext.srp_lever << " m, c_pa - c_g = " << ext.drag_lever
            << " m (max |T|/|F|), C_D = " << cd << ", R_min = " << r_min / 1000.0 << " km\n";
  if (!model.inertia) std::cout << "  (no [mass] inertia in the model: gravity gradient not computed)\n";
  if (!model.residual_dipole) std::cout << "  (no [mass] residual_dipole in the model: magnetic torque not computed)\n";
  std::cout << "\ndominant disturbance: " << dominant_name << " (peak " << stats[dominant].peak << " N m)\n";
  if (!o.out.empty()) std::cout << "history written to " << o.out << "\n";
}

const Command kOrbit(
    "orbit", "Disturbance forces and torques along an orbit, and the torque budget", [](CLI::App& sub) {
      auto o = std::make_shared<OrbitOptions>();
      add_flight_options(sub, o->flight);
      sub.add_option("--attitude", o->attitude,
                     "nadir[:yaw=DEG] | inertial:q=W,X,Y,Z | sun[:axis=AX][,secondary=AX] | "
                     "velocity[:axis=AX][,secondary=AX] | file:PATH")
          ->capture_default_str();
      sub.add_option("--step", o->step, "Sample step, same units")->capture_default_str();
      sub.add_option("--out", o->out, "History CSV to write (atomically)");
      sub.add_flag("--json", o->json, "Print the summary as JSON");
      sub.callback([o] { run_orbit(*o); });
    });

}  // namespace
}  // namespace facetray::cli
