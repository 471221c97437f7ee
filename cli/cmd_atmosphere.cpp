// `facetray atmosphere --atmosphere SPEC [--atmosphere SPEC ...] --epoch E [--altitudes FROM:TO:STEP] [--lat DEG]
// [--lon DEG] [--out FILE]`: density profiles of one or more atmosphere models over one place and time, as CSV,
// to compare the models before an orbit run (docs/environment.md, "Comparing the models").
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli/command.hpp"
#include "environment/atmosphere.hpp"
#include "environment/geodetic.hpp"
#include "environment/sun.hpp"
#include "tables/input_error.hpp"
#include "tables/text_io.hpp"

namespace facetray::cli {
namespace {

struct AtmosphereOptions {
  std::vector<std::string> models;
  std::string epoch, altitudes = "200:1000:50", out;
  double lat = 0.0, lon = 0.0;
};

struct Range {
  double from, to, step;  // km
};

Range parse_range(const std::string& s) {
  const auto parts = text::split(s, ':');
  auto fail = [&] { throw InputError("--altitudes: '" + s + "' (expected FROM:TO:STEP in km, e.g. 200:1000:50)"); };
  if (parts.size() != 3) fail();
  Range r{};
  double* v[3] = {&r.from, &r.to, &r.step};
  for (int k = 0; k < 3; ++k) {
    const auto x = text::parse_double(parts[k]);
    if (!x) fail();
    *v[k] = *x;
  }
  if (!(r.step > 0.0) || !(r.to >= r.from)) fail();
  if ((r.to - r.from) / r.step > 100000) throw InputError("--altitudes: more than 100000 heights; use a larger STEP");
  return r;
}

void run_atmosphere(const AtmosphereOptions& o) {
  if (!(std::abs(o.lat) <= 90.0)) throw InputError("--lat: must be within -90 .. 90 deg");
  if (!std::isfinite(o.lon)) throw InputError("--lon: must be finite");
  const env::Epoch epoch = env::parse_epoch(o.epoch, "--epoch");
  const Range r = parse_range(o.altitudes);
  std::vector<std::unique_ptr<env::Atmosphere>> models;
  for (const auto& m : o.models) models.push_back(env::make_atmosphere(m, "--atmosphere"));
  const Eigen::Vector3d r_sun = env::SunModel::ephemeris(epoch).position(0.0);
  std::ostringstream csv;
  csv << "# facetray atmosphere: geodetic latitude " << o.lat << " deg, longitude " << o.lon << " deg, epoch "
      << env::format_epoch(epoch) << "\n# densities in kg/m^3; heights geodetic for harris-priester and nrlmsise00, "
      << "spherical (above 6378.137 km) for exponential and tables\naltitude_km";
  // A spec with commas (nrlmsise00:f107=70,f107a=70) is quoted as RFC 4180 has it.
  for (const auto& m : o.models) csv << "," << (m.find(',') == std::string::npos ? m : "\"" + m + "\"");
  csv << "\n";
  const long long n = static_cast<long long>(std::floor((r.to - r.from) / r.step * (1.0 + 1e-12)));
  for (long long k = 0; k <= n; ++k) {
    const double h_km = r.from + static_cast<double>(k) * r.step;
    const Eigen::Vector3d ecef = env::ecef_from_geodetic({o.lat * env::kDeg, o.lon * env::kDeg, h_km * 1000.0});
    env::AtmosphereQuery q;
    q.epoch = epoch;
    q.r_sun_eci = r_sun;
    q.r_eci = env::eci_from_ecef(ecef, epoch);
    csv << text::shortest(h_km);
    for (const auto& m : models) {
      // The altitude-only models read the spherical height: give them the geodetic one so the columns align.
      double rho = 0.0;
      if (const auto* e = dynamic_cast<const env::ExponentialAtmosphere*>(m.get()))
        rho = e->density(h_km * 1000.0);
      else if (const auto* t = dynamic_cast<const env::TabulatedAtmosphere*>(m.get()))
        rho = t->density(h_km * 1000.0);
      else
        rho = m->density(q);
      csv << "," << text::shortest(rho);
    }
    csv << "\n";
  }
  if (o.out.empty()) {
    std::cout << csv.str();
  } else {
    text::write_atomically(o.out, [&](std::ostream& f) { f << csv.str(); });
    std::cout << "wrote " << o.out << ": " << n + 1 << " heights x " << models.size() << " models\n";
  }
}

const Command kAtmosphere("atmosphere", "Density profiles of atmosphere models at one place and time (CSV)",
                          [](CLI::App& sub) {
                            auto o = std::make_shared<AtmosphereOptions>();
                            sub.add_option("--atmosphere", o->models,
                                           "exponential | table | file:PATH | harris-priester[:n=N] | "
                                           "nrlmsise00[:f107=,f107a=,ap=] | nrlmsise00:space_weather=PATH "
                                           "(repeatable: one column each)")
                                ->required();
                            sub.add_option("--epoch", o->epoch, "UTC epoch, ISO-8601")->required();
                            sub.add_option("--altitudes", o->altitudes, "FROM:TO:STEP, km")->capture_default_str();
                            sub.add_option("--lat", o->lat, "Geodetic latitude, deg")->capture_default_str();
                            sub.add_option("--lon", o->lon, "East longitude, deg")->capture_default_str();
                            sub.add_option("--out", o->out, "CSV file to write (atomically); default stdout");
                            sub.callback([o] { run_atmosphere(*o); });
                          });

}  // namespace
}  // namespace facetray::cli
