#pragma once
// Earth-fixed coordinates for the atmosphere models: ECI to ECEF through GMST, and WGS-84 geodetic latitude,
// longitude and height (docs/environment.md, "Geodetic coordinates").
#include <Eigen/Core>

#include "environment/epoch.hpp"

namespace facetray::env {

inline constexpr double kWgs84Flattening = 1.0 / 298.257223563;  // NIMA TR8350.2 (2000), Table 3.1

struct Geodetic {
  double latitude = 0.0;   // rad, geodetic (normal to the ellipsoid), [-pi/2, pi/2]
  double longitude = 0.0;  // rad, east of Greenwich, (-pi, pi]
  double height = 0.0;     // m above the WGS-84 ellipsoid
};

// ECEF position of an ECI (mean of date) position: a rotation by GMST about +Z. Polar motion and the equation of
// the equinoxes (below 1e-4 rad together) are left out, as in the rest of the environment models.
Eigen::Vector3d ecef_from_eci(const Eigen::Vector3d& r_eci, const Epoch& epoch);

// The inverse rotation: ECI (mean of date) position of an ECEF one.
Eigen::Vector3d eci_from_ecef(const Eigen::Vector3d& r_ecef, const Epoch& epoch);

// Geodetic coordinates of an ECEF point, by Bowring's iteration (Montenbruck & Gill 2000, Sec. 5.5.2), converged
// to below 1e-9 m. The poles and the Earth's centre are handled.
Geodetic geodetic_from_ecef(const Eigen::Vector3d& r_ecef);

// The inverse, in closed form (Montenbruck & Gill Eq. 5.83): N = a / sqrt(1 - e^2 sin^2 phi).
Eigen::Vector3d ecef_from_geodetic(const Geodetic& g);

}  // namespace facetray::env
