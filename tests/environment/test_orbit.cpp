// Kepler orbit, epochs and GMST against conservation laws, independent geometry and Vallado's worked examples.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "environment/constants.hpp"
#include "environment/epoch.hpp"
#include "environment/frames.hpp"
#include "environment/orbit.hpp"
#include "tables/input_error.hpp"
#include "env_test_support.hpp"

using namespace facetray;
using namespace facetray::env;
using namespace facetray::env_test;

namespace {

constexpr double kMu = 3.986004418e14, kRe = 6378137.0, kD = M_PI / 180.0;

KeplerElements elements(double a, double e, double i_deg, double raan_deg, double argp_deg, double nu_deg) {
  KeplerElements el;
  el.a = a;
  el.e = e;
  el.i = i_deg * kD;
  el.raan = raan_deg * kD;
  el.argp = argp_deg * kD;
  el.nu = nu_deg * kD;
  return el;
}

}  // namespace

TEST(Kepler, ValladoExample2_1) {
  // Vallado Example 2-1: M = 235.4 deg, e = 0.4 -> E = 220.512074767522 deg.
  EXPECT_NEAR(solve_kepler(235.4 * kD, 0.4) / kD, 220.512074767522, 1e-9);
}

TEST(Kepler, SolvesTheEquationToMachinePrecision) {
  for (double e : {0.0, 0.01, 0.3, 0.7, 0.9, 0.99, 0.999}) {
    for (int k = 0; k < 64; ++k) {
      const double M = k * 2.0 * M_PI / 64.0;
      const double E = solve_kepler(M, e);
      EXPECT_NEAR(std::remainder(E - e * std::sin(E) - M, 2.0 * M_PI), 0.0, 1e-14) << "e " << e << " M " << M;
    }
  }
}

TEST(Orbit, EnergyAndAngularMomentumConservedOverManyOrbits) {
  const auto el = elements(kRe + 800e3, 0.1, 63.0, 40.0, 120.0, 10.0);
  const KeplerOrbit orbit(el, false);
  const double energy = -kMu / (2.0 * el.a);                     // vis-viva: v^2/2 - mu/r = -mu/(2a)
  const double h = std::sqrt(kMu * el.a * (1.0 - el.e * el.e));  // |r x v| = sqrt(mu p)
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * 50.0 * orbit.period() / 2000.0 + 0.37 * k;  // 50 orbits, irregular phase
    const auto s = orbit.at(t);
    const double eps = 0.5 * s.v.squaredNorm() - kMu / s.r.norm();
    EXPECT_NEAR(eps / energy, 1.0, 1e-12) << t;
    EXPECT_NEAR(s.r.cross(s.v).norm() / h, 1.0, 1e-12) << t;
  }
}

TEST(Orbit, PeriodIsKeplersThirdLaw) {
  const auto el = elements(kRe + 400e3, 0.02, 51.6, 0, 0, 0);
  const KeplerOrbit orbit(el, false);
  EXPECT_NEAR(orbit.period(), 2.0 * M_PI * std::sqrt(el.a * el.a * el.a / kMu), 1e-9);
  const auto s0 = orbit.at(0.0), s1 = orbit.at(orbit.period());
  EXPECT_LT((s1.r - s0.r).norm(), 1e-5);
}

TEST(Orbit, InitialStateMatchesPerifocalGeometryPolarCase) {
  // i = 90, RAAN = 90, argp = 0, nu = 0: perigee on the ascending node, which lies along ECI +Y; the orbit plane is
  // the Y-Z plane and the motion at the node is towards +Z. r = a(1-e) Y, v = sqrt(mu/p)(1+e) Z.
  const double a = kRe + 1000e3, e = 0.05;
  const KeplerOrbit orbit(elements(a, e, 90, 90, 0, 0), false);
  const auto s = orbit.at(0.0);
  EXPECT_NEAR((s.r - Eigen::Vector3d(0, a * (1 - e), 0)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((s.v - Eigen::Vector3d(0, 0, std::sqrt(kMu / (a * (1 - e * e))) * (1 + e))).norm(), 0.0, 1e-9);
  // argp = 90: perigee a quarter turn further, at the north pole of the orbit: r along +Z, v along -Y.
  const auto s2 = KeplerOrbit(elements(a, e, 90, 90, 90, 0), false).at(0.0);
  EXPECT_NEAR((s2.r - Eigen::Vector3d(0, 0, a * (1 - e))).norm(), 0.0, 1e-6);
  EXPECT_LT(s2.v.normalized().dot(-Eigen::Vector3d::UnitY()) - 1.0, 1e-12);
}

TEST(Orbit, InitialStateMatchesExplicitPerifocalVectors) {
  // Perifocal unit vectors written out component by component (the PQW unit vectors written out, as in Vallado Ch. 2):
  // P = (cO cw - sO sw ci, sO cw + cO sw ci, sw si), Q = (-cO sw - sO cw ci, -sO sw + cO cw ci, cw si).
  const double a = 12000e3, e = 0.3, i = 37 * kD, O = 123 * kD, w = 211 * kD, nu = 77 * kD;
  const auto s = KeplerOrbit(elements(a, e, 37, 123, 211, 77), false).at(0.0);
  const double cO = std::cos(O), sO = std::sin(O), cw = std::cos(w), sw = std::sin(w), ci = std::cos(i),
               si = std::sin(i);
  const Eigen::Vector3d P(cO * cw - sO * sw * ci, sO * cw + cO * sw * ci, sw * si);
  const Eigen::Vector3d Q(-cO * sw - sO * cw * ci, -sO * sw + cO * cw * ci, cw * si);
  const double p = a * (1 - e * e), r = p / (1 + e * std::cos(nu));
  const Eigen::Vector3d r_exp = r * (std::cos(nu) * P + std::sin(nu) * Q);
  const Eigen::Vector3d v_exp = std::sqrt(kMu / p) * (-std::sin(nu) * P + (e + std::cos(nu)) * Q);
  EXPECT_LT((s.r - r_exp).norm(), 1e-6);
  EXPECT_LT((s.v - v_exp).norm(), 1e-9);
  EXPECT_NEAR(s.nu, nu, 1e-12);
}

TEST(Orbit, J2SunSynchronousNodeRate) {
  // A 700 km circular orbit at i = 98.19 deg is Sun-synchronous: the node advances 360 deg per tropical year
  // (0.9856 deg/day; e.g. Wertz & Larson, SMAD). The propagated angular momentum shows the same drift.
  const KeplerOrbit orbit(elements(kRe + 700e3, 0.0, 98.19, 10.0, 0, 0), true);
  const double per_day = orbit.raan_rate() * 86400.0 / kD;
  EXPECT_NEAR(per_day, 360.0 / 365.2422, 0.003);
  const auto s = orbit.at(86400.0);
  const Eigen::Vector3d h = s.r.cross(s.v);
  const double raan = std::atan2(h.x(), -h.y()) / kD;
  EXPECT_NEAR(raan - 10.0, per_day, 1e-6);
}

TEST(Orbit, J2CriticalInclinationFreezesPerigee) {
  // At i = 63.4349 deg (sin^2 i = 4/5) the argument of perigee does not drift.
  const KeplerOrbit orbit(elements(kRe + 1000e3, 0.1, std::asin(std::sqrt(0.8)) / kD, 0, 0, 0), true);
  EXPECT_NEAR(orbit.argp_rate(), 0.0, 1e-20);
  EXPECT_LT(orbit.raan_rate(), 0.0);  // prograde orbit: the node regresses
  EXPECT_EQ(KeplerOrbit(elements(kRe + 1000e3, 0.1, 63.4, 0, 0, 0), false).raan_rate(), 0.0);
}

TEST(Orbit, BadElementsAreInputErrors) {
  expect_input_error([] { KeplerOrbit(elements(8000e3, 1.0, 0, 0, 0, 0), false, "--orbit"); }, {"--orbit", "< 1"});
  expect_input_error([] { KeplerOrbit(elements(8000e3, 1.5, 0, 0, 0, 0), false); }, {"eccentricity"});
  expect_input_error([] { KeplerOrbit(elements(8000e3, -0.1, 0, 0, 0, 0), false); }, {"eccentricity"});
  expect_input_error([] { KeplerOrbit(elements(7000e3, 0.1, 0, 0, 0, 0), false); }, {"perigee", "below"});
  expect_input_error([] { KeplerOrbit(elements(6000e3, 0.0, 0, 0, 0, 0), false); }, {"perigee", "below"});
  expect_input_error([] { KeplerOrbit(elements(std::nan(""), 0.0, 0, 0, 0, 0), false); }, {"'a'", "finite"});
  expect_input_error([] { KeplerOrbit(elements(8000e3, 0.0, 0, std::nan(""), 0, 0), false); }, {"raan", "finite"});
  expect_input_error([] { KeplerOrbit(elements(8000e3, 0.0, 190, 0, 0, 0), false); }, {"inclination"});
}

TEST(Orbit, RelativeVelocityEquatorialCircular) {
  // Prograde equatorial circular orbit: omega_E x r is parallel to v, so |v_rel| = sqrt(mu/a) - omega_E a.
  const double a = kRe + 400e3;
  const auto s = KeplerOrbit(elements(a, 0.0, 0, 0, 0, 33), false).at(1234.0);
  EXPECT_NEAR(relative_velocity(s.r, s.v).norm(), std::sqrt(kMu / a) - 7.2921e-5 * a, 1e-6);
  // Retrograde (i = 180): the atmosphere adds.
  const auto r = KeplerOrbit(elements(a, 0.0, 180, 0, 0, 0), false).at(0.0);
  EXPECT_NEAR(relative_velocity(r.r, r.v).norm(), std::sqrt(kMu / a) + 7.2921e-5 * a, 1e-6);
}

TEST(Epoch, JulianDatesOfKnownInstants) {
  EXPECT_DOUBLE_EQ(parse_epoch("2000-01-01T12:00:00", "t").jd, 2451545.0);  // J2000.0
  // Vallado Example 3-4: 1996 October 26, 14:20:00 UT -> JD 2450383.09722222.
  EXPECT_NEAR(parse_epoch("1996-10-26T14:20:00Z", "t").jd, 2450383.09722222, 1e-8);
  EXPECT_NEAR(julian_date(1957, 10, 4, 19, 26, 24.0), 2436116.31, 1e-8);  // Meeus Example 7.a (Sputnik 1)
  EXPECT_EQ(parse_epoch("2026-03-20T00:00:00", "t").jd, parse_epoch("2026-03-20T00:00:00Z", "t").jd);
  EXPECT_EQ(parse_epoch("2026-03-20", "t").jd, parse_epoch("2026-03-20T00:00:00", "t").jd);
  EXPECT_NEAR(parse_epoch("2026-03-20T06:00:00.5", "t").jd - parse_epoch("2026-03-20", "t").jd,
              (6 * 3600 + 0.5) / 86400.0, 1e-9);
  EXPECT_NO_THROW(parse_epoch("2024-02-29T00:00:00", "t"));  // leap year
  EXPECT_EQ(format_epoch(parse_epoch("2026-03-20T23:59:59.250Z", "t")), "2026-03-20T23:59:59.250Z");
  EXPECT_EQ(format_epoch(Epoch{2451545.0}), "2000-01-01T12:00:00.000Z");
}

TEST(Epoch, BadEpochsAreInputErrors) {
  for (const char* bad :
       {"garbage", "2026-13-01T00:00:00", "2026-02-30T00:00:00", "2023-02-29T00:00:00", "2026-03-20T25:00:00",
        "2026-03-20T00:61:00", "2026-03-20T00:00:60", "2026-3-20T00:00:00", "2026-03-20T00:00", ""}) {
    expect_input_error([&] { parse_epoch(bad, "--epoch"); }, {"--epoch", "epoch '" + std::string(bad) + "'"});
  }
  expect_input_error([] { parse_epoch("2026-03-20T00:00:00+02:00", "--epoch"); }, {"only UTC"});
}

TEST(Epoch, GmstValladoExample3_5) {
  // Vallado Example 3-5: 1992 August 20, 12:14:00 UT1 -> GMST = 152.578787810 deg.
  EXPECT_NEAR(gmst_rad(Epoch{julian_date(1992, 8, 20, 12, 14, 0.0)}) / kD, 152.578787810, 1e-6);
  // One sidereal day (86164.0905 s) later GMST is back to the same angle.
  const Epoch e0 = parse_epoch("2026-03-20T00:00:00", "t");
  EXPECT_NEAR(std::remainder(gmst_rad(e0.plus_seconds(86164.0905)) - gmst_rad(e0), 2 * M_PI), 0.0, 2e-6);
}
