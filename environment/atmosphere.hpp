#pragma once
// Neutral-atmosphere density models for drag (docs/environment.md, "Atmosphere"): Vallado's exponential bands, a
// built-in 10-1000 km table or a user CSV, which depend on altitude alone, and Harris-Priester and NRLMSISE-00,
// which also depend on where the Sun is, the place and the time (harris_priester.hpp, msis_atmosphere.hpp).
#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "environment/constants.hpp"
#include "environment/epoch.hpp"

namespace facetray::env {

// Where and when a density is wanted: the spacecraft and the Sun in ECI (mean of date), and the UTC epoch.
struct AtmosphereQuery {
  Eigen::Vector3d r_eci = Eigen::Vector3d(kEarthRadius + 400e3, 0.0, 0.0);  // m
  Epoch epoch;
  Eigen::Vector3d r_sun_eci = Eigen::Vector3d(kAstronomicalUnit, 0.0, 0.0);  // m, Earth to Sun
  // Height above the spherical Earth of radius kEarthRadius: what the altitude-only models are keyed by.
  double spherical_altitude() const { return r_eci.norm() - kEarthRadius; }
};

class Atmosphere {
 public:
  virtual ~Atmosphere() = default;
  // Mass density in kg/m^3 at a place and time. Throws InputError outside range_m(): never an invented value.
  virtual double density(const AtmosphereQuery& q) const = 0;
  // The heights (m) where density() is defined, in the model's own height (spherical for the altitude-only
  // models, geodetic for Harris-Priester and NRLMSISE-00); second may be +infinity.
  virtual std::pair<double, double> range_m() const = 0;
  virtual std::string name() const = 0;
};

// rho = rho0 exp(-(h - h0)/H) with the 28 bands of Vallado, Fundamentals of Astrodynamics and Applications,
// Table 7-4 (after Wertz 1978).
// A band applies from its h0 up to the next band's h0; the last (1000 km) band is open-ended. Defined for h >= 0.
class ExponentialAtmosphere final : public Atmosphere {
 public:
  struct Band {
    double h0_km, rho0, scale_height_km;  // base altitude, base density (kg/m^3), scale height
  };
  static const std::vector<Band>& bands();
  // At the spherical altitude h (m).
  double density(double altitude_m) const;
  double density(const AtmosphereQuery& q) const override { return density(q.spherical_altitude()); }
  std::pair<double, double> range_m() const override;
  std::string name() const override { return "exponential (Vallado Table 7-4)"; }
};

// Log-linear interpolation of (altitude, density) nodes: ln(rho) is linear in h between nodes. Outside the first
// and last node density() throws InputError (no extrapolation).
class TabulatedAtmosphere final : public Atmosphere {
 public:
  // Nodes: strictly increasing altitudes (m) and positive densities (kg/m^3); at least two. `source` names them.
  TabulatedAtmosphere(std::vector<double> altitude_m, std::vector<double> density, std::string source);

  // The built-in data set: 10-1000 km every 10 km (US Standard Atmosphere 1976 low, CIRA-72 high), stored in
  // g/cm^3 as published and converted x1000 to kg/m^3.
  static TabulatedAtmosphere builtin();
  // A CSV of altitude [km], density [kg/m^3]; InputError with file:line for bad rows, altitudes that do not
  // strictly increase and densities that are not positive.
  static TabulatedAtmosphere from_csv(const std::filesystem::path& path);
  // The same from the file's bytes; `name` labels the messages.
  static TabulatedAtmosphere from_csv_text(std::string_view bytes, const std::filesystem::path& name);

  // At the spherical altitude h (m).
  double density(double altitude_m) const;
  double density(const AtmosphereQuery& q) const override { return density(q.spherical_altitude()); }
  std::pair<double, double> range_m() const override;
  std::string name() const override { return source_; }
  const std::vector<double>& altitudes_m() const { return h_; }
  const std::vector<double>& densities() const { return rho_; }

 private:
  std::vector<double> h_, rho_, log_rho_;
  std::string source_;
};

// "exponential" | "table" | "file:PATH" (a CSV as in TabulatedAtmosphere::from_csv) | "harris-priester[:n=N]" |
// "nrlmsise00[:f107=,f107a=,ap=]" | "nrlmsise00:space_weather=PATH" (docs/environment.md). `where` prefixes
// messages.
std::unique_ptr<Atmosphere> make_atmosphere(const std::string& spec, const std::string& where);

}  // namespace facetray::env
