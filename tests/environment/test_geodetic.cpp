// Geodetic coordinates against WGS-84's closed-form forward transform and exact points, and the civil calendar of
// epochs against hand-counted dates.
#include <gtest/gtest.h>

#include <cmath>

#include "environment/constants.hpp"
#include "environment/epoch.hpp"
#include "environment/geodetic.hpp"

using namespace facetray::env;

TEST(Geodetic, EquatorAndPoleAreExact) {
  const double a = kEarthRadius, b = a * (1.0 - kWgs84Flattening);  // b = 6356752.3142 m (NIMA TR8350.2)
  EXPECT_NEAR(b, 6356752.3142, 1e-4);
  const Geodetic eq = geodetic_from_ecef({a + 400e3, 0.0, 0.0});
  EXPECT_NEAR(eq.latitude, 0.0, 1e-15);
  EXPECT_NEAR(eq.height, 400e3, 1e-6);
  const Geodetic pole = geodetic_from_ecef({0.0, 0.0, -(b + 250e3)});
  EXPECT_NEAR(pole.latitude, -kPi / 2, 1e-12);
  EXPECT_NEAR(pole.height, 250e3, 1e-6);
}

TEST(Geodetic, InvertsTheClosedFormForwardTransform) {
  for (double lat_deg : {-89.9, -60.0, -23.4, 0.3, 45.0, 71.0, 89.0})
    for (double lon_deg : {-179.0, -70.0, 0.0, 33.0, 150.0})
      for (double h : {0.0, 120e3, 400e3, 1000e3}) {
        const Geodetic g{lat_deg * kDeg, lon_deg * kDeg, h};
        const Geodetic back = geodetic_from_ecef(ecef_from_geodetic(g));
        EXPECT_NEAR(back.latitude, g.latitude, 1e-12) << lat_deg << " " << lon_deg << " " << h;
        EXPECT_NEAR(back.longitude, g.longitude, 1e-12);
        EXPECT_NEAR(back.height, h, 1e-6);
      }
}

TEST(Geodetic, LatitudeFortyFiveOnTheEllipsoid) {
  // N = a / sqrt(1 - e^2/2) at 45 deg; x = N cos 45, z = (1 - e^2) N sin 45 (Montenbruck & Gill Eq. 5.83).
  const double e2 = kWgs84Flattening * (2 - kWgs84Flattening);
  const double n = kEarthRadius / std::sqrt(1 - e2 / 2);
  const Geodetic g = geodetic_from_ecef({n * std::sqrt(0.5), 0.0, (1 - e2) * n * std::sqrt(0.5)});
  EXPECT_NEAR(g.latitude, kPi / 4, 1e-13);
  EXPECT_NEAR(g.height, 0.0, 1e-6);
  // Geocentric latitude there is 44.8076 deg: geodetic and geocentric differ by about 0.19 deg at 45 deg.
  EXPECT_NEAR(std::atan2((1 - e2) * n, n) / kDeg, 44.8076, 1e-4);
}

TEST(Geodetic, EciToEcefTurnsByGmst) {
  const Epoch e{2460000.25};
  const double theta = gmst_rad(e);
  const Eigen::Vector3d r = ecef_from_eci({7000e3, 0.0, 1000e3}, e);
  // A point on ECI +X lies at longitude -GMST.
  EXPECT_NEAR(std::atan2(r.y(), r.x()), std::remainder(-theta, 2 * kPi), 1e-12);
  EXPECT_NEAR(r.norm(), std::hypot(7000e3, 1000e3), 1e-6);
  EXPECT_DOUBLE_EQ(r.z(), 1000e3);
}

TEST(CivilTime, DayOfYearAndSecondsAreCountedByHand) {
  // 2026-06-21 is day 31+28+31+30+31+21 = 172; 08:03:20 is 29000 s (the NRLMSISE-00 check cases' day and time).
  CivilTime c = civil_time(parse_epoch("2026-06-21T08:03:20", "t"));
  EXPECT_EQ(c.year, 2026);
  EXPECT_EQ(c.day_of_year, 172);
  EXPECT_NEAR(c.seconds_of_day, 29000.0, 1e-4);
  // 2024 is a leap year: 31 December is day 366.
  c = civil_time(parse_epoch("2024-12-31T23:59:59", "t"));
  EXPECT_EQ(c.day_of_year, 366);
  EXPECT_NEAR(c.seconds_of_day, 86399.0, 1e-4);
  EXPECT_EQ(civil_time(parse_epoch("2025-01-01", "t")).day_number - c.day_number, 1);
  EXPECT_EQ(civil_time(parse_epoch("2026-03-01", "t")).day_of_year, 60);
}
