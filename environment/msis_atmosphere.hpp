#pragma once
// NRLMSISE-00 as an Atmosphere: the place and time of each query become the model's geodetic position, day of
// year, UT and local solar time; F10.7 and Ap are fixed or come from a space-weather file (docs/environment.md,
// "NRLMSISE-00").
#include <optional>
#include <string>
#include <utility>

#include "environment/atmosphere.hpp"
#include "environment/nrlmsise00.hpp"
#include "environment/space_weather.hpp"

namespace facetray::env {

class NrlmsiseAtmosphere final : public Atmosphere {
 public:
  // Fixed indices, every instant: InputError unless F10.7 and its mean are > 0 and Ap >= 0.
  NrlmsiseAtmosphere(double f107, double f107a, double ap);
  // Indices of each instant's day from the file, with the 7-value Ap history.
  explicit NrlmsiseAtmosphere(SpaceWeather weather);

  // The model input at a place and time: geodetic latitude, longitude and height (WGS-84), the UTC day of year
  // and seconds, and the local solar time UT + longitude/15 h (the model's recommended form).
  NrlmsiseInput input_at(const AtmosphereQuery& q) const;
  // The total mass density with anomalous oxygen (the model's gtd7d, the one meant for drag).
  double density(const AtmosphereQuery& q) const override;
  // The model is defined from the ground up; above about 1000 km it extrapolates its diffusive profiles.
  std::pair<double, double> range_m() const override;
  std::string name() const override;

 private:
  SolarGeomagneticIndices fixed_;
  std::optional<SpaceWeather> weather_;
};

}  // namespace facetray::env
