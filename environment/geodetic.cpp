// ECI to ECEF and WGS-84 geodetic coordinates (environment/geodetic.hpp).
#include "environment/geodetic.hpp"

#include <cmath>

#include "environment/constants.hpp"

namespace facetray::env {

namespace {
constexpr double kE2 = kWgs84Flattening * (2.0 - kWgs84Flattening);  // first eccentricity squared
}

Eigen::Vector3d ecef_from_eci(const Eigen::Vector3d& r_eci, const Epoch& epoch) {
  const double theta = gmst_rad(epoch);
  const double c = std::cos(theta), s = std::sin(theta);
  // R3(theta): the Earth-fixed axes have turned by GMST about +Z since they matched ECI.
  return {c * r_eci.x() + s * r_eci.y(), -s * r_eci.x() + c * r_eci.y(), r_eci.z()};
}

Eigen::Vector3d eci_from_ecef(const Eigen::Vector3d& r, const Epoch& epoch) {
  const double theta = gmst_rad(epoch);
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * r.x() - s * r.y(), s * r.x() + c * r.y(), r.z()};
}

Geodetic geodetic_from_ecef(const Eigen::Vector3d& r) {
  const double a = kEarthRadius;
  const double rho2 = r.x() * r.x() + r.y() * r.y();
  Geodetic g;
  g.longitude = (rho2 > 0.0) ? std::atan2(r.y(), r.x()) : 0.0;
  // Iterate on dz, the offset of the ellipsoid normal's crossing of the Z axis (Montenbruck & Gill Sec. 5.5.2).
  double dz = kE2 * r.z(), n = a;
  for (int k = 0; k < 50; ++k) {
    const double zdz = r.z() + dz;
    const double nh = std::sqrt(rho2 + zdz * zdz);
    const double sin_phi = (nh > 0.0) ? zdz / nh : 0.0;
    n = a / std::sqrt(1.0 - kE2 * sin_phi * sin_phi);
    const double dz_new = n * kE2 * sin_phi;
    if (std::abs(dz_new - dz) < 1e-10) {
      dz = dz_new;
      break;
    }
    dz = dz_new;
  }
  const double zdz = r.z() + dz;
  g.latitude = std::atan2(zdz, std::sqrt(rho2));
  g.height = std::sqrt(rho2 + zdz * zdz) - n;
  return g;
}

Eigen::Vector3d ecef_from_geodetic(const Geodetic& g) {
  const double sp = std::sin(g.latitude), cp = std::cos(g.latitude);
  const double n = kEarthRadius / std::sqrt(1.0 - kE2 * sp * sp);
  return {(n + g.height) * cp * std::cos(g.longitude), (n + g.height) * cp * std::sin(g.longitude),
          ((1.0 - kE2) * n + g.height) * sp};
}

}  // namespace facetray::env
