#pragma once
// What `orbit` and `simulate` share: the table, model, orbit, epoch, duration and environment options, parsed and
// checked once (docs/orbit.md, "Options"; docs/simulate.md).
#include <CLI/CLI.hpp>

#include <memory>
#include <optional>
#include <string>

#include "environment/disturbances.hpp"
#include "geometry/model.hpp"
#include "tables/table.hpp"

namespace facetray::cli {

struct FlightOptions {
  std::string table, model, orbit, epoch, duration = "1orbits";
  std::string atmosphere = "exponential", shadow = "conical", sun = "ephemeris";
  double solar_flux = env::kSolarFlux1AU;
  bool j2 = false;
};

// Adds TABLE and --model, --orbit, --epoch, --duration, --atmosphere, --shadow, --sun, --solar-flux, --j2.
void add_flight_options(CLI::App& sub, FlightOptions& o);

double parse_number(const std::string& text, const std::string& where);
// --orbit "alt=400,e=0,i=51.6,raan=0,argp=0,nu=0": a (km) or alt (km, a - R_E) or hp + ha (perigee and apogee
// altitudes, km); e, i, raan, argp, nu (deg) default to 0.
env::KeplerElements parse_orbit(const std::string& spec, const env::Epoch& epoch);
// "3orbits", "90min", "5400s", "1.5h", "2d": a positive number and a unit (orbits = the two-body period).
double parse_duration(const std::string& text, const std::string& where, double period);

// Everything parsed and checked: the table moved to the model's reference point (the centre of mass), the orbit
// inside the atmosphere's range, the inertia positive definite when given.
struct Flight {
  ModelSpec model;
  std::optional<Table> table;
  env::Epoch epoch;
  std::optional<env::KeplerOrbit> orbit;
  double period = 0.0, duration = 0.0;
  std::unique_ptr<env::Atmosphere> atmosphere;
  std::optional<env::SunModel> sun;
  env::ShadowModel shadow = env::ShadowModel::conical;
  double solar_flux = env::kSolarFlux1AU;
  // Set when the table had drag_rate.* channels about its own reference point and lost them on the move to the
  // model's centre of mass (Table::about): says so, with both points.
  std::string drag_rate_dropped;

  // The loads' inputs (no attitude provider; the caller sets one or evaluates at its own attitude).
  env::DisturbanceSetup setup() const;
};
// keep_table_point: leave the table's torques about its own reference point (the caller moves them).
Flight load_flight(const FlightOptions& o, bool keep_table_point = false);

}  // namespace facetray::cli
