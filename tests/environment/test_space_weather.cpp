// The space-weather reader against hand-read rows, and NRLMSISE-00 behind the Atmosphere interface: its inputs
// from a place and time against the closed-form geodetic transform and a hand-counted calendar.
#include <gtest/gtest.h>

#include <cmath>

#include "environment/atmosphere.hpp"
#include "environment/geodetic.hpp"
#include "environment/msis_atmosphere.hpp"
#include "environment/space_weather.hpp"
#include "env_test_support.hpp"

using namespace facetray;
using namespace facetray::env;
using namespace facetray::env_test;

namespace {

// CelesTrak SW-All.csv's header, and four days shaped like its rows (values invented but distinct, so each index
// can be traced to its cell). The last line is a monthly prediction: no Ap, so it is skipped.
const char* kHeader =
    "DATE,BSRN,ND,KP1,KP2,KP3,KP4,KP5,KP6,KP7,KP8,KP_SUM,AP1,AP2,AP3,AP4,AP5,AP6,AP7,AP8,AP_AVG,CP,C9,ISN,"
    "F10.7_OBS,F10.7_ADJ,F10.7_DATA_TYPE,F10.7_OBS_CENTER81,F10.7_OBS_LAST81,F10.7_ADJ_CENTER81,F10.7_ADJ_LAST81\n";
std::string sample() {
  return std::string(kHeader) +
         "2026-06-18,2611,1,3,3,3,3,3,3,3,3,24,1,2,3,4,5,6,7,8,5,0.1,0,80,141.0,145.0,OBS,150.1,149.0,152.0,151.0\n"
         "2026-06-19,2611,2,3,3,3,3,3,3,3,3,24,11,12,13,14,15,16,17,18,15,0.1,0,80,142.0,145.0,OBS,150.2,149.0,152.0,151.0\n"
         "2026-06-20,2611,3,3,3,3,3,3,3,3,3,24,21,22,23,24,25,26,27,28,25,0.1,0,80,143.0,145.0,OBS,150.3,149.0,152.0,151.0\n"
         "2026-06-21,2611,4,3,3,3,3,3,3,3,3,24,31,32,33,34,35,36,37,38,35,0.1,0,80,144.0,145.0,OBS,150.4,149.0,152.0,151.0\n"
         "2026-07-01,,,,,,,,,,,,,,,,,,,,,,,,130.0,131.0,PRD,130.0,,131.0,\n";
}

}  // namespace

TEST(SpaceWeather, IndicesAtAnInstantComeFromTheRightCells) {
  const auto sw = SpaceWeather::from_csv_text(sample(), "sw.csv");
  ASSERT_EQ(sw.days().size(), 4u);
  // 2026-06-21 08:03:20 UT lies in the third 3-hour interval (06-09 h): AP3 of that day is "now".
  const SolarGeomagneticIndices ix = sw.at(parse_epoch("2026-06-21T08:03:20", "t"));
  EXPECT_EQ(ix.f107, 143.0);    // the previous day's observed flux
  EXPECT_EQ(ix.f107a, 150.4);   // the day's centred 81-day mean
  EXPECT_EQ(ix.ap, 35.0);
  EXPECT_EQ(ix.ap_history[0], 35.0);
  EXPECT_EQ(ix.ap_history[1], 33.0);  // 06-09 h
  EXPECT_EQ(ix.ap_history[2], 32.0);  // 03-06 h
  EXPECT_EQ(ix.ap_history[3], 31.0);  // 00-03 h
  EXPECT_EQ(ix.ap_history[4], 28.0);  // the day before, 21-24 h
  // 12-33 h before: the day before's AP7 .. AP1 and the day before that's AP8 (27+26+...+21+18)/8.
  EXPECT_DOUBLE_EQ(ix.ap_history[5], (27 + 26 + 25 + 24 + 23 + 22 + 21 + 18) / 8.0);
  // 36-57 h before: 06-19 AP7 .. AP1 and 06-18 AP8.
  EXPECT_DOUBLE_EQ(ix.ap_history[6], (17 + 16 + 15 + 14 + 13 + 12 + 11 + 8) / 8.0);
}

TEST(SpaceWeather, MissingDaysAndBadRowsAreNamed) {
  const auto sw = SpaceWeather::from_csv_text(sample(), "sw.csv");
  // Early on 2026-06-20 the history reaches back into 2026-06-17, which the file does not have.
  expect_input_error([&] { sw.at(parse_epoch("2026-06-20T01:00:00", "t")); },
                     {"sw.csv", "no space weather for 2026-06-17", "2026-06-18 .. 2026-06-21"});
  expect_input_error([&] { sw.at(parse_epoch("2026-06-22T12:00:00", "t")); }, {"2026-06-22"});
  expect_input_error([] { SpaceWeather::from_csv_text("DATE,AP1\n2026-01-01,3\n", "a.csv"); },
                     {"a.csv:1", "no AP2 column"});
  const std::string h(kHeader);
  const std::string row = ",2611,4,3,3,3,3,3,3,3,3,24,31,32,33,34,35,36,37,38,35,0.1,0,80,144.0,145.0,OBS,150.4,149,152,151\n";
  expect_input_error([&] { SpaceWeather::from_csv_text(h + "2026-02-30" + row, "b.csv"); },
                     {"b.csv:2", "DATE '2026-02-30'"});
  expect_input_error([&] { SpaceWeather::from_csv_text(h + "2026-03-02" + row + "2026-03-01" + row, "c.csv"); },
                     {"c.csv:3", "must increase"});
  std::string neg = h + "2026-03-02" + row;
  neg.replace(neg.find(",31,"), 4, ",-1,");
  expect_input_error([&] { SpaceWeather::from_csv_text(neg, "d.csv"); }, {"d.csv:2", "AP1 '-1'"});
  expect_input_error([&] { SpaceWeather::from_csv_text(h, "e.csv"); }, {"e.csv", "no day"});
  expect_input_error([] { SpaceWeather::from_csv("/nonexistent/sw.csv"); }, {"/nonexistent/sw.csv"});
}

TEST(NrlmsiseAtmosphere, InputsFollowFromThePlaceAndTime) {
  // The check cases' point: 60 N, 70 W, 400 km on day 172 at 29000 s UT. Build its ECI position from the
  // closed-form geodetic transform and the GMST rotation, then read the model input back.
  const Epoch epoch = parse_epoch("2026-06-21T08:03:20", "t");
  const Eigen::Vector3d ecef = ecef_from_geodetic({60.0 * kDeg, -70.0 * kDeg, 400e3});
  const double th = gmst_rad(epoch);
  AtmosphereQuery q;
  q.epoch = epoch;
  q.r_eci = Eigen::Vector3d(std::cos(th) * ecef.x() - std::sin(th) * ecef.y(),
                            std::sin(th) * ecef.x() + std::cos(th) * ecef.y(), ecef.z());
  const NrlmsiseAtmosphere atm(150, 150, 4);
  const NrlmsiseInput in = atm.input_at(q);
  EXPECT_EQ(in.day_of_year, 172);
  EXPECT_NEAR(in.seconds_ut, 29000.0, 1e-4);
  EXPECT_NEAR(in.latitude_deg, 60.0, 1e-9);
  EXPECT_NEAR(in.longitude_deg, -70.0, 1e-9);
  EXPECT_NEAR(in.altitude_km, 400.0, 1e-9);
  // Local solar time = UT + longitude / 15 h = 8.0556 - 4.6667 h.
  // (A Julian date near 2.46e6 resolves about 4e-5 s, so the time agrees to 1e-7 h.)
  EXPECT_NEAR(in.local_solar_time_h, 29000.0 / 3600.0 - 70.0 / 15.0, 1e-7);
  EXPECT_EQ(in.f107, 150.0);
  EXPECT_FALSE(in.ap_history.has_value());
  // The density is the model's total with anomalous oxygen at that input.
  EXPECT_EQ(atm.density(q), nrlmsise00(in).mass_density_with_anomalous_o);

  // With space weather the indices and the 7-value history come from the file.
  const NrlmsiseAtmosphere from_file(SpaceWeather::from_csv_text(sample(), "sw.csv"));
  const NrlmsiseInput fi = from_file.input_at(q);
  EXPECT_EQ(fi.f107, 143.0);
  ASSERT_TRUE(fi.ap_history.has_value());
  EXPECT_EQ((*fi.ap_history)[1], 33.0);
  NrlmsiseSwitches sw;
  sw[9] = -1;
  EXPECT_EQ(from_file.density(q), nrlmsise00(fi, sw).mass_density_with_anomalous_o);
}

TEST(NrlmsiseAtmosphere, SpecsAndTheirErrors) {
  EXPECT_NE(make_atmosphere("nrlmsise00", "--atmosphere")->name().find("F10.7 = 150"), std::string::npos);
  EXPECT_NE(make_atmosphere("nrlmsise00:f107=70,f107a=80,ap=15", "--atmosphere")->name().find("Ap = 15"),
            std::string::npos);
  expect_input_error([] { make_atmosphere("nrlmsise00:f107=0", "--atmosphere"); }, {"--atmosphere", "f107", "> 0"});
  expect_input_error([] { make_atmosphere("nrlmsise00:ap=-3", "--atmosphere"); }, {"ap", ">= 0"});
  expect_input_error([] { make_atmosphere("nrlmsise00:kp=3", "--atmosphere"); }, {"unknown key 'kp'"});
  expect_input_error([] { make_atmosphere("nrlmsise00:f107", "--atmosphere"); }, {"KEY=VALUE"});
  expect_input_error([] { make_atmosphere("nrlmsise00:space_weather=/x.csv,ap=3", "--atmosphere"); },
                     {"drop f107"});
  expect_input_error([] { make_atmosphere("msis", "--atmosphere"); }, {"harris-priester", "nrlmsise00"});
}
