// NRLMSISE-00 behind the Atmosphere interface (environment/msis_atmosphere.hpp).
#include "environment/msis_atmosphere.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "environment/geodetic.hpp"
#include "tables/input_error.hpp"

namespace facetray::env {

NrlmsiseAtmosphere::NrlmsiseAtmosphere(double f107, double f107a, double ap) {
  auto check = [](double v, bool positive, const char* key) {
    if (!std::isfinite(v) || (positive ? !(v > 0.0) : !(v >= 0.0)))
      throw InputError(std::string("nrlmsise00: ") + key + " = " + std::to_string(v) + " must be " +
                       (positive ? "> 0 (solar flux units)" : ">= 0"));
  };
  check(f107, true, "f107");
  check(f107a, true, "f107a");
  check(ap, false, "ap");
  fixed_.f107 = f107;
  fixed_.f107a = f107a;
  fixed_.ap = ap;
}

NrlmsiseAtmosphere::NrlmsiseAtmosphere(SpaceWeather weather) : weather_(std::move(weather)) {}

NrlmsiseInput NrlmsiseAtmosphere::input_at(const AtmosphereQuery& q) const {
  const Geodetic g = geodetic_from_ecef(ecef_from_eci(q.r_eci, q.epoch));
  const CivilTime c = civil_time(q.epoch);
  NrlmsiseInput in;
  in.year = c.year;
  in.day_of_year = c.day_of_year;
  in.seconds_ut = c.seconds_of_day;
  in.altitude_km = g.height / 1000.0;
  in.latitude_deg = g.latitude / kDeg;
  in.longitude_deg = g.longitude / kDeg;
  // Local solar time from UT and longitude, the form the model's own notes recommend.
  in.local_solar_time_h = std::fmod(c.seconds_of_day / 3600.0 + in.longitude_deg / 15.0 + 48.0, 24.0);
  if (weather_) {
    const SolarGeomagneticIndices ix = weather_->at(q.epoch);
    in.f107 = ix.f107;
    in.f107a = ix.f107a;
    in.ap = ix.ap;
    in.ap_history = ix.ap_history;
  } else {
    in.f107 = fixed_.f107;
    in.f107a = fixed_.f107a;
    in.ap = fixed_.ap;
  }
  return in;
}

double NrlmsiseAtmosphere::density(const AtmosphereQuery& q) const {
  NrlmsiseInput in = input_at(q);
  if (!(in.altitude_km >= 0.0)) {
    std::ostringstream s;
    s.precision(6);
    s << "nrlmsise00: geodetic height " << in.altitude_km << " km is below the surface";
    throw InputError(s.str());
  }
  NrlmsiseSwitches sw;
  if (in.ap_history) sw[9] = -1;  // the 3-hour Ap history drives the geomagnetic terms
  return nrlmsise00(in, sw).mass_density_with_anomalous_o;
}

std::pair<double, double> NrlmsiseAtmosphere::range_m() const {
  return {0.0, std::numeric_limits<double>::infinity()};
}

std::string NrlmsiseAtmosphere::name() const {
  std::ostringstream s;
  if (weather_)
    s << "nrlmsise00 (space weather " << weather_->source() << ")";
  else
    s << "nrlmsise00 (F10.7 = " << fixed_.f107 << ", F10.7A = " << fixed_.f107a << ", Ap = " << fixed_.ap << ")";
  return s.str();
}

}  // namespace facetray::env
