// Atmosphere models against Vallado's Table 7-4 and worked example, the published 10-1000 km table, and
// hand-computed log-linear midpoints.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "environment/atmosphere.hpp"
#include "tables/input_error.hpp"
#include "env_test_support.hpp"

using namespace facetray;
using namespace facetray::env;
using namespace facetray::env_test;

TEST(ExponentialAtmosphere, BandBaseDensitiesAreVallado74) {
  // Vallado Table 7-4: (h0 km, rho0 kg/m^3), typed from the book.
  const double table[28][2] = {{0, 1.225},       {25, 3.899e-2},   {30, 1.774e-2},   {40, 3.972e-3},   {50, 1.057e-3},
                               {60, 3.206e-4},   {70, 8.770e-5},   {80, 1.905e-5},   {90, 3.396e-6},   {100, 5.297e-7},
                               {110, 9.661e-8},  {120, 2.438e-8},  {130, 8.484e-9},  {140, 3.845e-9},  {150, 2.070e-9},
                               {180, 5.464e-10}, {200, 2.789e-10}, {250, 7.248e-11}, {300, 2.418e-11}, {350, 9.158e-12},
                               {400, 3.725e-12}, {450, 1.585e-12}, {500, 6.967e-13}, {600, 1.454e-13}, {700, 3.614e-14},
                               {800, 1.170e-14}, {900, 5.245e-15}, {1000, 3.019e-15}};
  ExponentialAtmosphere atm;
  for (const auto& row : table) EXPECT_NEAR(atm.density(row[0] * 1000.0), row[1], 1e-12 * row[1]) << row[0];
}

TEST(ExponentialAtmosphere, ValladoWorkedExample) {
  // Vallado's example: h = 747.2119 km gives rho = 2.121985e-14 kg/m^3 (700 km band).
  EXPECT_NEAR(ExponentialAtmosphere().density(747.2119e3), 2.121985e-14, 1e-6 * 2.121985e-14);
}

TEST(ExponentialAtmosphere, BandAppliesUpToTheNextBase) {
  // Just below 25 km the 0 km band still applies: 1.225 exp(-24.999/7.249); above 1000 km the last band continues.
  ExponentialAtmosphere atm;
  EXPECT_NEAR(atm.density(24999.0), 1.225 * std::exp(-24.999 / 7.249), 1e-12);
  EXPECT_NEAR(atm.density(1500e3), 3.019e-15 * std::exp(-500.0 / 268.0), 1e-27);
  expect_input_error([&] { atm.density(-1.0); }, {"below the surface"});
  expect_input_error([&] { atm.density(std::nan("")); }, {"exponential"});
}

TEST(TabulatedAtmosphere, BuiltinNodesAreThePublishedValuesTimes1000) {
  // Published in g/cm^3; 1 g/cm^3 = 1000 kg/m^3.
  const auto atm = TabulatedAtmosphere::builtin();
  EXPECT_NEAR(atm.density(10e3), 4.02e-4 * 1000, 1e-12);
  EXPECT_NEAR(atm.density(100e3), 5.17e-10 * 1000, 1e-18);
  EXPECT_NEAR(atm.density(400e3), 2.72e-15 * 1000, 1e-24);
  EXPECT_NEAR(atm.density(1000e3), 5.02e-18 * 1000, 1e-27);
  EXPECT_EQ(atm.altitudes_m().size(), 100u);
}

TEST(TabulatedAtmosphere, LogLinearMidpointIsTheGeometricMean) {
  // Half way between nodes, log-linear interpolation gives sqrt(rho_k rho_k+1), computed by hand:
  // sqrt(0.402 * 0.0834) = 0.1831032 kg/m^3 at 15 km; sqrt(2.72e-12 * 2.25e-12) = 2.473863e-12 at 405 km.
  const auto atm = TabulatedAtmosphere::builtin();
  EXPECT_NEAR(atm.density(15e3), 0.1831032, 1e-7);
  EXPECT_NEAR(atm.density(405e3), 2.473863e-12, 1e-18);
}

TEST(TabulatedAtmosphere, OutOfRangeIsAnError) {
  const auto atm = TabulatedAtmosphere::builtin();
  expect_input_error([&] { atm.density(5e3); }, {"outside the table's range", "5 km"});
  expect_input_error([&] { atm.density(1001e3); }, {"outside the table's range", "1001 km"});
}

TEST(TabulatedAtmosphere, CsvLoadsAndInterpolates) {
  const auto path =
      write_temp("atm_ok.csv", "# altitude, density\naltitude_km,density_kg_m3\n200, 1e-9\n\n300, 1e-11\n400,1e-12\n");
  const auto atm = TabulatedAtmosphere::from_csv(path);
  EXPECT_NEAR(atm.density(250e3), 1e-10, 1e-22);  // geometric mean of 1e-9 and 1e-11
  EXPECT_NEAR(atm.density(400e3), 1e-12, 1e-24);
  const auto via_spec = make_atmosphere("file:" + path.string(), "--atmosphere");
  // Through the interface: a place 350 km above the spherical Earth, whatever the time and the Sun.
  AtmosphereQuery q;
  q.r_eci = Eigen::Vector3d(0.0, -(kEarthRadius + 350e3), 0.0);
  EXPECT_NEAR(via_spec->density(q), std::sqrt(1e-11 * 1e-12), 1e-24);
}

TEST(TabulatedAtmosphere, CsvErrorsNameFileAndLine) {
  const auto bad_number = write_temp("atm_bad1.csv", "altitude_km,density\n200,1e-9\n300,abc\n");
  expect_input_error([&] { TabulatedAtmosphere::from_csv(bad_number); }, {bad_number.string() + ":3", "'abc'"});
  const auto non_increasing = write_temp("atm_bad2.csv", "200,1e-9\n300,1e-10\n300,1e-11\n");
  expect_input_error([&] { TabulatedAtmosphere::from_csv(non_increasing); },
                     {non_increasing.string() + ":3", "increase"});
  const auto negative = write_temp("atm_bad3.csv", "200,1e-9\n300,0\n");
  expect_input_error([&] { TabulatedAtmosphere::from_csv(negative); }, {negative.string() + ":2", "positive"});
  const auto columns = write_temp("atm_bad4.csv", "200,1e-9\n300,1e-10,7\n");
  expect_input_error([&] { TabulatedAtmosphere::from_csv(columns); }, {columns.string() + ":2", "3 fields"});
  const auto one_row = write_temp("atm_bad5.csv", "200,1e-9\n");
  expect_input_error([&] { TabulatedAtmosphere::from_csv(one_row); }, {"at least two"});
  expect_input_error([&] { TabulatedAtmosphere::from_csv("/nonexistent/atm.csv"); },
                     {"/nonexistent/atm.csv", "cannot open"});
  expect_input_error([&] { make_atmosphere("msis", "--atmosphere"); }, {"--atmosphere", "msis"});
}
