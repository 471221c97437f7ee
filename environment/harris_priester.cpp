// The modified Harris-Priester density model (environment/harris_priester.hpp).
#include "environment/harris_priester.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "environment/geodetic.hpp"
#include "tables/input_error.hpp"

namespace facetray::env {

const std::vector<HarrisPriesterAtmosphere::Row>& HarrisPriesterAtmosphere::table() {
  // Montenbruck & Gill (2000), the table of Sec. 3.5.2, mean solar activity: h km, rho_min, rho_max (kg/m^3).
  static const std::vector<Row> rows = {
      {100, 4.974e-07, 4.974e-07}, {120, 2.490e-08, 2.490e-08}, {130, 8.377e-09, 8.710e-09},
      {140, 3.899e-09, 4.059e-09}, {150, 2.122e-09, 2.215e-09}, {160, 1.263e-09, 1.344e-09},
      {170, 8.008e-10, 8.758e-10}, {180, 5.283e-10, 6.010e-10}, {190, 3.617e-10, 4.297e-10},
      {200, 2.557e-10, 3.162e-10}, {210, 1.839e-10, 2.396e-10}, {220, 1.341e-10, 1.853e-10},
      {230, 9.949e-11, 1.455e-10}, {240, 7.488e-11, 1.157e-10}, {250, 5.709e-11, 9.308e-11},
      {260, 4.403e-11, 7.555e-11}, {270, 3.430e-11, 6.182e-11}, {280, 2.697e-11, 5.095e-11},
      {290, 2.139e-11, 4.226e-11}, {300, 1.708e-11, 3.526e-11}, {320, 1.099e-11, 2.511e-11},
      {340, 7.214e-12, 1.819e-11}, {360, 4.824e-12, 1.337e-11}, {380, 3.274e-12, 9.955e-12},
      {400, 2.249e-12, 7.492e-12}, {420, 1.558e-12, 5.684e-12}, {440, 1.091e-12, 4.355e-12},
      {460, 7.701e-13, 3.362e-12}, {480, 5.474e-13, 2.612e-12}, {500, 3.916e-13, 2.042e-12},
      {520, 2.819e-13, 1.605e-12}, {540, 2.042e-13, 1.267e-12}, {560, 1.488e-13, 1.005e-12},
      {580, 1.092e-13, 7.997e-13}, {600, 8.070e-14, 6.390e-13}, {620, 6.012e-14, 5.123e-13},
      {640, 4.519e-14, 4.121e-13}, {660, 3.430e-14, 3.325e-13}, {680, 2.632e-14, 2.691e-13},
      {700, 2.043e-14, 2.185e-13}, {720, 1.607e-14, 1.779e-13}, {740, 1.281e-14, 1.452e-13},
      {760, 1.036e-14, 1.190e-13}, {780, 8.496e-15, 9.776e-14}, {800, 7.069e-15, 8.059e-14},
      {840, 4.680e-15, 5.741e-14}, {880, 3.200e-15, 4.210e-14}, {920, 2.210e-15, 3.130e-14},
      {960, 1.560e-15, 2.360e-14}, {1000, 1.150e-15, 1.810e-14}};
  return rows;
}

HarrisPriesterAtmosphere::HarrisPriesterAtmosphere(double n) : n_(n) {
  if (!std::isfinite(n) || !(n > 0.0) || n > 12.0)
    throw InputError("harris-priester: n = " + std::to_string(n) +
                     ": the cosine exponent must be > 0 and at most 12 (2 for low inclinations up to 6 for polar "
                     "orbits, Montenbruck & Gill)");
}

double HarrisPriesterAtmosphere::density_at(double height_m, double cos_psi) const {
  const auto [lo, hi] = range_m();
  // A millimetre of slack: the geodetic iteration's rounding must not refuse a point on the 1000 km boundary.
  if (!(height_m >= lo - 1e-3 && height_m <= hi + 1e-3)) {
    std::ostringstream s;
    s.precision(6);
    s << "harris-priester: geodetic height " << height_m / 1000.0
      << " km is outside the model's 100 .. 1000 km (Montenbruck & Gill Sec. 3.5.2)";
    throw InputError(s.str());
  }
  const auto& t = table();
  const double h = std::clamp(height_m, lo, hi) / 1000.0;
  // The table interval [h_i, h_i+1] holding h (the last interval for h = 1000 km).
  auto it = std::upper_bound(t.begin(), t.end(), h, [](double x, const Row& r) { return x < r.h_km; });
  const size_t i = std::min<size_t>(static_cast<size_t>(it - t.begin()), t.size() - 1) - 1;
  const Row& a = t[i];
  const Row& b = t[i + 1];
  // Exponential between nodes with the interval's own scale height H = (h_i - h_i+1) / ln(rho_i+1 / rho_i)
  // (M&G Sec. 3.5.2).
  auto between = [&](double ra, double rb) {
    return ra * std::exp((a.h_km - h) / ((a.h_km - b.h_km) / std::log(rb / ra)));
  };
  const double rho_min = between(a.rho_min, b.rho_min);
  const double rho_max = between(a.rho_max, b.rho_max);
  // cos^n(psi/2) = ((1 + cos psi) / 2)^(n/2) (M&G Sec. 3.5.2).
  const double half = std::clamp(0.5 + 0.5 * cos_psi, 0.0, 1.0);
  return rho_min + (rho_max - rho_min) * std::pow(half, 0.5 * n_);
}

double HarrisPriesterAtmosphere::density(const AtmosphereQuery& q) const {
  const Geodetic g = geodetic_from_ecef(ecef_from_eci(q.r_eci, q.epoch));
  const Eigen::Vector3d s = q.r_sun_eci.normalized();
  // The apex: the Sun's declination, and its right ascension plus the 30 deg lag (M&G Sec. 3.5.2).
  const double ra = std::atan2(s.y(), s.x()) + kLagDeg * kDeg;
  const double dec = std::asin(std::clamp(s.z(), -1.0, 1.0));
  const Eigen::Vector3d apex(std::cos(dec) * std::cos(ra), std::cos(dec) * std::sin(ra), std::sin(dec));
  return density_at(g.height, apex.dot(q.r_eci.normalized()));
}

std::string HarrisPriesterAtmosphere::name() const {
  std::ostringstream s;
  s << "harris-priester (Montenbruck & Gill Sec. 3.5.2, n = " << n_ << ")";
  return s.str();
}

}  // namespace facetray::env
