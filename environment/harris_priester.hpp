#pragma once
// The modified Harris-Priester atmosphere (Montenbruck & Gill, Satellite Orbits, 2000, Sec. 3.5.2): a static
// density between a night-time minimum and a day-time maximum profile, with the diurnal bulge lagging the Sun by
// 30 deg in right ascension (docs/environment.md, "Harris-Priester").
#include <string>
#include <utility>
#include <vector>

#include "environment/atmosphere.hpp"

namespace facetray::env {

class HarrisPriesterAtmosphere final : public Atmosphere {
 public:
  struct Row {
    double h_km, rho_min, rho_max;  // geodetic height; antapex and apex densities, kg/m^3
  };
  // Montenbruck & Gill Sec. 3.5.2 (mean solar activity), 100-1000 km, published in g/km^3 (1 g/km^3 = 1e-12
  // kg/m^3).
  static const std::vector<Row>& table();
  static constexpr double kLagDeg = 30.0;  // bulge apex east of the Sun's right ascension (M&G Sec. 3.5.2)

  // n: the cosine exponent, 2 for low inclinations up to 6 for polar orbits (M&G p. 91). InputError unless
  // 0 < n <= 12.
  explicit HarrisPriesterAtmosphere(double n = 4.0);

  // The density at a geodetic height h (m) where the cosine of the angle psi between the spacecraft and the bulge
  // apex is cos_psi: rho_min(h) + (rho_max(h) - rho_min(h)) cos^n(psi/2) (M&G Sec. 3.5.2).
  double density_at(double height_m, double cos_psi) const;
  double density(const AtmosphereQuery& q) const override;
  std::pair<double, double> range_m() const override { return {100e3, 1000e3}; }
  std::string name() const override;
  double exponent() const { return n_; }

 private:
  double n_;
};

}  // namespace facetray::env
