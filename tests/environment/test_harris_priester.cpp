// Harris-Priester against Montenbruck & Gill's coefficient table (Sec. 3.5.2, typed from the book): the apex and
// antapex densities at tabulated heights, the 30 deg lag, the exponential interpolation and the cosine exponent.
#include <gtest/gtest.h>

#include <cmath>

#include "environment/atmosphere.hpp"
#include "environment/harris_priester.hpp"
#include "env_test_support.hpp"

using namespace facetray;
using namespace facetray::env;
using namespace facetray::env_test;

namespace {

// On the equator geodetic height is r - a, and with the Sun at the equinox (declination 0) the bulge apex is on
// the equator too: the query is the spacecraft at right ascension `ra_deg` and height h with the Sun on ECI +X.
// The Earth's rotation does not enter (the bulge is fixed to the Sun, not the ground).
AtmosphereQuery equator(double ra_deg, double h_m) {
  AtmosphereQuery q;
  q.epoch = Epoch{2461000.5};
  q.r_sun_eci = Eigen::Vector3d(kAstronomicalUnit, 0, 0);
  q.r_eci = (kEarthRadius + h_m) * Eigen::Vector3d(std::cos(ra_deg * kDeg), std::sin(ra_deg * kDeg), 0.0);
  return q;
}

}  // namespace

TEST(HarrisPriester, ApexAndAntapexAreTheTabulatedMaxAndMin) {
  // Montenbruck & Gill's table in g/km^3 (1 g/km^3 = 1e-12 kg/m^3): h km, rho_min, rho_max.
  const double rows[][3] = {{120, 24900, 24900}, {200, 255.7, 316.2}, {400, 2.249, 7.492},
                            {600, 0.08070, 0.6390}, {800, 0.007069, 0.08059}, {1000, 0.001150, 0.01810}};
  const HarrisPriesterAtmosphere hp(4.0);
  for (const auto& r : rows) {
    const double h = r[0] * 1000.0;
    EXPECT_NEAR(hp.density(equator(30.0, h)), r[2] * 1e-12, 1e-9 * r[2] * 1e-12) << r[0];
    EXPECT_NEAR(hp.density(equator(210.0, h)), r[1] * 1e-12, 1e-9 * r[1] * 1e-12) << r[0];
  }
}

TEST(HarrisPriester, TheBulgeLagsTheSunByThirtyDegrees) {
  const HarrisPriesterAtmosphere hp(2.0);
  double best_ra = 0.0, best = 0.0;
  for (int k = -1800; k < 1800; ++k) {
    const double ra = 0.1 * k;
    const double rho = hp.density(equator(ra, 500e3));
    if (rho > best) best = rho, best_ra = ra;
  }
  EXPECT_NEAR(best_ra, 30.0, 1e-9);
  // The subsolar point itself is below the maximum: cos^2(15 deg) of the way from min to max (n = 2).
  const double lo = 0.3916e-12, hi = 2.042e-12;
  EXPECT_NEAR(hp.density(equator(0.0, 500e3)), lo + (hi - lo) * std::pow(std::cos(15 * kDeg), 2), 1e-9 * hi);
}

TEST(HarrisPriester, ExponentialBetweenTabulatedHeights) {
  const HarrisPriesterAtmosphere hp;
  // Half way between 400 and 420 km an exponential profile gives the geometric mean of the nodes.
  EXPECT_NEAR(hp.density(equator(210.0, 410e3)), std::sqrt(2.249e-12 * 1.558e-12), 1e-9 * 2e-12);
  EXPECT_NEAR(hp.density(equator(30.0, 410e3)), std::sqrt(7.492e-12 * 5.684e-12), 1e-9 * 7e-12);
  // A quarter of the way between 840 and 880 km: rho_840 (rho_880/rho_840)^(1/4).
  EXPECT_NEAR(hp.density(equator(210.0, 850e3)), 4.680e-15 * std::pow(3.200e-15 / 4.680e-15, 0.25), 1e-9 * 5e-15);
}

TEST(HarrisPriester, CosineExponentWeighsTheBulge) {
  // 90 deg from the apex: cos^n(45 deg) = 2^(-n/2) of the way from rho_min to rho_max.
  const double lo = 2.249e-12, hi = 7.492e-12;
  for (double n : {2.0, 4.0, 6.0}) {
    const HarrisPriesterAtmosphere hp(n);
    EXPECT_NEAR(hp.density(equator(120.0, 400e3)), lo + (hi - lo) * std::pow(2.0, -n / 2), 1e-9 * hi) << n;
  }
}

TEST(HarrisPriester, RefusesHeightsOutsideTheTableAndBadExponents) {
  const HarrisPriesterAtmosphere hp;
  expect_input_error([&] { hp.density(equator(0.0, 99e3)); }, {"harris-priester", "99 km", "100 .. 1000 km"});
  expect_input_error([&] { hp.density(equator(0.0, 1001e3)); }, {"1001 km"});
  expect_input_error([] { HarrisPriesterAtmosphere(0.0); }, {"cosine exponent"});
  expect_input_error([] { HarrisPriesterAtmosphere(std::nan("")); }, {"cosine exponent"});
  expect_input_error([] { make_atmosphere("harris-priester:n=x", "--atmosphere"); }, {"--atmosphere", "'x'"});
  expect_input_error([] { make_atmosphere("harris-priester:m=2", "--atmosphere"); }, {"unknown key 'm'", "n"});
  const auto six = make_atmosphere("harris-priester:n=6", "--atmosphere");
  EXPECT_NE(six->name().find("n = 6"), std::string::npos);
  EXPECT_NEAR(six->density(equator(120.0, 400e3)), 2.249e-12 + (7.492e-12 - 2.249e-12) / 8, 1e-20);
}
