// Option parsing and checks shared by `orbit` and `simulate` (cli/flight.hpp).
#include "cli/flight.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <map>
#include <sstream>
#include <vector>

#include "tables/input_error.hpp"
#include "tables/text_io.hpp"

namespace facetray::cli {

void add_flight_options(CLI::App& sub, FlightOptions& o) {
  sub.add_option("table", o.table, "Attitude table file (OpenEXR or CSV)")->required();
  sub.add_option("--model", o.model, "Model file (reference point = centre of mass, [mass] inertia and dipole)")
      ->required();
  sub.add_option("--orbit", o.orbit, "Elements: alt=KM | a=KM | hp=KM,ha=KM, then e=, i=, raan=, argp=, nu= (deg)")
      ->required();
  sub.add_option("--epoch", o.epoch, "UTC epoch, ISO-8601: 2026-03-20T00:00:00[Z]")->required();
  sub.add_option("--duration", o.duration, "Span: a number with s, min, h, d or orbits")->capture_default_str();
  sub.add_option("--atmosphere", o.atmosphere,
                 "exponential | table | file:PATH (altitude_km, density_kg_m3) | harris-priester[:n=N] | "
                 "nrlmsise00[:f107=F,f107a=F,ap=A] | nrlmsise00:space_weather=PATH (docs/environment.md)")
      ->capture_default_str();
  sub.add_option("--shadow", o.shadow, "conical | cylindrical | none")->capture_default_str();
  sub.add_option("--sun", o.sun, "ephemeris, or a fixed ECI direction X,Y,Z (1 AU)")->capture_default_str();
  sub.add_option("--solar-flux", o.solar_flux, "Solar flux at 1 AU, W/m^2")->capture_default_str();
  sub.add_flag("--j2", o.j2, "Secular J2 drift of RAAN and argument of perigee");
}

double parse_number(const std::string& text, const std::string& where) {
  const auto v = text::parse_double(text);
  if (!v) throw InputError(where + ": '" + text + "' is not a finite number");
  return *v;
}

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

namespace {

env::SunModel make_sun(const std::string& spec, const env::Epoch& epoch) {
  if (spec == "ephemeris") return env::SunModel::ephemeris(epoch);
  const auto parts = text::split(spec, ',');
  if (parts.size() != 3) throw InputError("--sun: '" + spec + "' (expected ephemeris or a fixed ECI direction X,Y,Z)");
  Eigen::Vector3d d;
  for (int a = 0; a < 3; ++a) d[a] = parse_number(std::string(text::trim(parts[a])), "--sun");
  if (d.norm() == 0.0) throw InputError("--sun: the fixed direction must be nonzero");
  return env::SunModel::fixed(d);
}

}  // namespace

Flight load_flight(const FlightOptions& o, bool keep_table_point) {
  Flight f;
  f.model = load_model_spec(o.model);
  f.table.emplace(Table::load(o.table));
  if (!keep_table_point && (f.table->reference_point() - f.model.reference_point).norm() > 1e-12) {
    if (f.table->has_drag_rate()) {
      std::ostringstream why;
      why << "the table's drag_rate channels are about its reference point (" << f.table->reference_point().transpose()
          << ") m, not the model's centre of mass (" << f.model.reference_point.transpose()
          << ") m; rebuild the table from this model";
      f.drag_rate_dropped = why.str();
    }
    f.table.emplace(f.table->about(f.model.reference_point));
  }
  f.epoch = env::parse_epoch(o.epoch, "--epoch");
  f.orbit.emplace(parse_orbit(o.orbit, f.epoch), o.j2, "--orbit");
  f.period = f.orbit->period();
  f.duration = parse_duration(o.duration, "--duration", f.period);
  if (!std::isfinite(o.solar_flux) || !(o.solar_flux > 0.0)) throw InputError("--solar-flux: must be > 0 W/m^2");
  f.solar_flux = o.solar_flux;
  f.atmosphere = env::make_atmosphere(o.atmosphere, "--atmosphere");
  const auto [h_lo, h_hi] = f.atmosphere->range_m();
  if (f.orbit->perigee_altitude() < h_lo || f.orbit->apogee_altitude() > h_hi)
    throw InputError("--atmosphere: " + f.atmosphere->name() + " covers " + std::to_string(h_lo / 1000.0) + " .. " +
                     std::to_string(h_hi / 1000.0) + " km, but the orbit spans " +
                     std::to_string(f.orbit->perigee_altitude() / 1000.0) + " .. " +
                     std::to_string(f.orbit->apogee_altitude() / 1000.0) + " km");
  f.sun.emplace(make_sun(o.sun, f.epoch));
  f.shadow = env::shadow_model_from_string(o.shadow, "--shadow");
  if (f.model.inertia) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(*f.model.inertia);
    if (eig.eigenvalues().minCoeff() <= 0.0)
      throw InputError(f.model.file.string() + ": [mass] inertia is not positive definite");
  }
  return f;
}

env::DisturbanceSetup Flight::setup() const {
  env::DisturbanceSetup s;
  s.table = &*table;
  s.orbit = &*orbit;
  s.sun = &*sun;
  s.atmosphere = atmosphere.get();
  s.shadow = shadow;
  s.solar_flux_1au = solar_flux;
  s.inertia = model.inertia;
  s.dipole = model.residual_dipole;
  return s;
}

}  // namespace facetray::cli
