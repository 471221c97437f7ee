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
  std::string table, model, orbit, epoch, attitude = "nadir", duration = "1orbits", step = "10s", out;
  std::string atmosphere = "exponential", shadow = "conical", sun = "ephemeris";
  double solar_flux = env::kSolarFlux1AU;
  bool j2 = false, json = false;
};

constexpr long long kMaxSamples = 2000000;  // bounds memory (each sample is ~0.5 kB)

double parse_number(const std::string& text, const std::string& where) {
  const auto v = text::parse_double(text);
  if (!v) throw InputError(where + ": '" + text + "' is not a finite number");
  return *v;
}

// --orbit "alt=400,e=0,i=51.6,raan=0,argp=0,nu=0": a (km) or alt (km, a - R_E) or hp + ha (perigee and apogee
// altitudes, km); e, i, raan, argp, nu (deg) default to 0.
env::KeplerElements parse_orbit(const std::string& spec, const env::Epoch& epoch) {
  const std::string where = "--orbit";
  std::map<std::string, double> kv;
  for (const auto& part : text::split(spec, ',')) {
    const std::string item(text::trim(part));
    const auto eq = item.find('=');
    if (item.empty() || eq == std::string::npos)
      throw InputError(where + ": '" + item + "' is not key=value (e.g. alt=400,e=0,i=51.6,raan=0,argp=0,nu=0)");
    const std::string key = item.substr(0, eq);
    static const std::vector<std::string> keys = {"a", "alt", "hp", "ha", "e", "i", "raan", "argp", "nu"};
    if (std::find(keys.begin(), keys.end(), key) == keys.end())
      throw InputError(where + ": unknown key '" + key +
                       "' (allowed: a, alt, hp, ha [km]; e; i, raan, argp, nu [deg])");
    if (kv.count(key)) throw InputError(where + ": key '" + key + "' given twice");
    kv[key] = parse_number(item.substr(eq + 1), where + " key '" + key + "'");
  }
  const int forms = static_cast<int>(kv.count("a")) + static_cast<int>(kv.count("alt")) +
                    static_cast<int>(kv.count("hp") || kv.count("ha"));
  if (forms != 1) throw InputError(where + ": give exactly one of a=KM, alt=KM or hp=KM,ha=KM");
  env::KeplerElements el;
  el.e = kv.count("e") ? kv["e"] : 0.0;
  if (kv.count("a")) el.a = kv["a"] * 1000.0;
  if (kv.count("alt")) el.a = env::kEarthRadius + kv["alt"] * 1000.0;
  if (kv.count("hp") || kv.count("ha")) {
    if (!kv.count("hp") || !kv.count("ha")) throw InputError(where + ": hp and ha go together");
    if (kv.count("e")) throw InputError(where + ": e follows from hp and ha; do not give it too");
    const double rp = env::kEarthRadius + kv["hp"] * 1000.0, ra = env::kEarthRadius + kv["ha"] * 1000.0;
    if (ra < rp) throw InputError(where + ": ha must not be below hp");
    el.a = 0.5 * (rp + ra);
    el.e = (ra - rp) / (ra + rp);
  }
  el.i = (kv.count("i") ? kv["i"] : 0.0) * env::kDeg;
  el.raan = (kv.count("raan") ? kv["raan"] : 0.0) * env::kDeg;
  el.argp = (kv.count("argp") ? kv["argp"] : 0.0) * env::kDeg;
  el.nu = (kv.count("nu") ? kv["nu"] : 0.0) * env::kDeg;
  el.epoch = epoch;
  return el;
}

// "3orbits", "90min", "5400s", "1.5h", "2d": a positive number and a unit.
double parse_duration(const std::string& text, const std::string& where, double period) {
  size_t k = 0;
  while (k < text.size() && (std::isdigit(static_cast<unsigned char>(text[k])) || text[k] == '.' || text[k] == 'e' ||
                             text[k] == 'E' || text[k] == '+' || text[k] == '-'))
    ++k;
  // "1e3s" parses greedily; step back over an 'e' that is not followed by a digit or sign.
  while (k > 0 && (text[k - 1] == 'e' || text[k - 1] == 'E')) --k;
  const std::string number = text.substr(0, k), unit = text.substr(k);
  static const std::map<std::string, double> seconds = {{"s", 1.0},     {"min", 60.0},  {"h", 3600.0},
                                                        {"d", 86400.0}, {"orbit", 0.0}, {"orbits", 0.0}};
  const auto it = seconds.find(unit);
  if (number.empty() || it == seconds.end())
    throw InputError(where + ": '" + text + "' needs a number and a unit: s, min, h, d or orbits (e.g. 3orbits, 10s)");
  const double x = parse_number(number, where);
  const double value = x * (it->second > 0.0 ? it->second : period);
  if (!(value > 0.0)) throw InputError(where + ": '" + text + "' must be positive");
  return value;
}

env::SunModel make_sun(const std::string& spec, const env::Epoch& epoch) {
  if (spec == "ephemeris") return env::SunModel::ephemeris(epoch);
  const auto parts = text::split(spec, ',');
  if (parts.size() != 3) throw InputError("--sun: '" + spec + "' (expected ephemeris or a fixed ECI direction X,Y,Z)");
  Eigen::Vector3d d;
  for (int a = 0; a < 3; ++a) d[a] = parse_number(std::string(text::trim(parts[a])), "--sun");
  if (d.norm() == 0.0) throw InputError("--sun: the fixed direction must be nonzero");
  return env::SunModel::fixed(d);
}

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
  const ModelSpec model = load_model_spec(o.model);
  Table table = Table::load(o.table);
  if ((table.reference_point() - model.reference_point).norm() > 1e-12) table = table.about(model.reference_point);
  const env::Epoch epoch = env::parse_epoch(o.epoch, "--epoch");
  const env::KeplerOrbit orbit(parse_orbit(o.orbit, epoch), o.j2, "--orbit");
  const double period = orbit.period();
  const double duration = parse_duration(o.duration, "--duration", period);
  const double step = parse_duration(o.step, "--step", period);
  if (step > duration) throw InputError("--step: longer than --duration");
  if (duration / step > kMaxSamples)
    throw InputError("--step: " + std::to_string(static_cast<long long>(duration / step)) + " samples exceed the " +
                     std::to_string(kMaxSamples) + " limit; use a longer step");
  if (!std::isfinite(o.solar_flux) || !(o.solar_flux > 0.0)) throw InputError("--solar-flux: must be > 0 W/m^2");
  const auto atmosphere = env::make_atmosphere(o.atmosphere, "--atmosphere");
  const auto [h_lo, h_hi] = atmosphere->range_m();
  if (orbit.perigee_altitude() < h_lo || orbit.apogee_altitude() > h_hi)
    throw InputError("--atmosphere: " + atmosphere->name() + " covers " + std::to_string(h_lo / 1000.0) + " .. " +
                     std::to_string(h_hi / 1000.0) + " km, but the orbit spans " +
                     std::to_string(orbit.perigee_altitude() / 1000.0) + " .. " +
                     std::to_string(orbit.apogee_altitude() / 1000.0) + " km");
  const auto attitude = env::make_attitude(o.attitude, "--attitude");
  const env::SunModel sun = make_sun(o.sun, epoch);
  if (model.inertia) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(*model.inertia);
    if (eig.eigenvalues().minCoeff() <= 0.0)
      throw InputError(model.file.string() + ": [mass] inertia is not positive definite");
  }

  env::DisturbanceSetup setup;
  setup.table = &table;
  setup.orbit = &orbit;
  setup.sun = &sun;
  setup.attitude = attitude.get();
  setup.atmosphere = atmosphere.get();
  setup.shadow = env::shadow_model_from_string(o.shadow, "--shadow");
  setup.solar_flux_1au = o.solar_flux;
  setup.inertia = model.inertia;
  setup.dipole = model.residual_dipole;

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
                                {"j2", o.j2},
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
                              {"shadow", o.shadow},
                              {"sun", o.sun},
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
            << period / 60.0 << " min; J2 " << (o.j2 ? "on" : "off") << "\n"
            << "epoch " << env::format_epoch(epoch) << "; " << h.samples.size() << " samples over " << duration
            << " s (" << duration / period << " orbits), step " << step << " s\n"
            << "attitude: " << attitude->describe() << "; atmosphere: " << atmosphere->name()
            << "; shadow: " << o.shadow << "; Sun: " << o.sun << "\n"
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
      sub.add_option("table", o->table, "Attitude table file (OpenEXR or CSV)")->required();
      sub.add_option("--model", o->model, "Model file (reference point = centre of mass, [mass] inertia and dipole)")
          ->required();
      sub.add_option("--orbit", o->orbit, "Elements: alt=KM | a=KM | hp=KM,ha=KM, then e=, i=, raan=, argp=, nu= (deg)")
          ->required();
      sub.add_option("--epoch", o->epoch, "UTC epoch, ISO-8601: 2026-03-20T00:00:00[Z]")->required();
      sub.add_option("--attitude", o->attitude,
                     "nadir[:yaw=DEG] | inertial:q=W,X,Y,Z | sun[:axis=AX][,secondary=AX] | "
                     "velocity[:axis=AX][,secondary=AX] | file:PATH")
          ->capture_default_str();
      sub.add_option("--duration", o->duration, "Span: a number with s, min, h, d or orbits")->capture_default_str();
      sub.add_option("--step", o->step, "Sample step, same units")->capture_default_str();
      sub.add_option("--out", o->out, "History CSV to write (atomically)");
      sub.add_option("--atmosphere", o->atmosphere,
                     "exponential | table | file:PATH (altitude_km, density_kg_m3) | harris-priester[:n=N] | "
                     "nrlmsise00[:f107=F,f107a=F,ap=A] | nrlmsise00:space_weather=PATH (docs/environment.md)")
          ->capture_default_str();
      sub.add_option("--shadow", o->shadow, "conical | cylindrical | none")->capture_default_str();
      sub.add_option("--sun", o->sun, "ephemeris, or a fixed ECI direction X,Y,Z (1 AU)")->capture_default_str();
      sub.add_option("--solar-flux", o->solar_flux, "Solar flux at 1 AU, W/m^2")->capture_default_str();
      sub.add_flag("--j2", o->j2, "Secular J2 drift of RAAN and argument of perigee");
      sub.add_flag("--json", o->json, "Print the summary as JSON");
      sub.callback([o] { run_orbit(*o); });
    });

}  // namespace
}  // namespace facetray::cli
