// `facetray atmosphere`: the exponential column against Vallado's Table 7-4 band bases, the Harris-Priester
// column against Montenbruck & Gill's table at the bulge's antapex and apex, and the NRLMSISE-00 column against
// the model at the same place and time; bad input exits with status 2 and writes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "environment/msis_atmosphere.hpp"
#include "tests/run_cli.hpp"

namespace fs = std::filesystem;
using facetray::test::CliRun;
using facetray::test::run_facetray;

namespace {

// Data rows of the CSV on stdout: altitude, then one density per model.
std::vector<std::vector<double>> rows_of(const std::string& out) {
  std::vector<std::vector<double>> rows;
  std::stringstream s(out);
  std::string line;
  while (std::getline(s, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("altitude_km", 0) == 0) continue;
    std::vector<double> v;
    std::stringstream ls(line);
    for (std::string f; std::getline(ls, f, ',');) v.push_back(std::stod(f));
    rows.push_back(v);
  }
  return rows;
}

}  // namespace

TEST(AtmosphereCli, ColumnsMatchThePublishedTables) {
  const CliRun r = run_facetray(
      "atmosphere --atmosphere exponential --atmosphere harris-priester --atmosphere nrlmsise00 "
      "--epoch 2026-03-20T12:00:00 --altitudes 200:1000:100 --lat 0 --lon 0");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("altitude_km,exponential,harris-priester,nrlmsise00"), std::string::npos) << r.out;
  const auto rows = rows_of(r.out);
  ASSERT_EQ(rows.size(), 9u);
  // Vallado Table 7-4 base densities at 200, 300, ... 1000 km, each a band's base.
  const double vallado[9] = {2.789e-10, 2.418e-11, 3.725e-12, 6.967e-13, 1.454e-13, 3.614e-14, 1.170e-14,
                             5.245e-15, 3.019e-15};
  // Montenbruck & Gill's Harris-Priester table (rho_min, rho_max) at the same heights.
  const double hp[9][2] = {{2.557e-10, 3.162e-10}, {1.708e-11, 3.526e-11}, {2.249e-12, 7.492e-12},
                           {3.916e-13, 2.042e-12}, {8.070e-14, 6.390e-13}, {2.043e-14, 2.185e-13},
                           {7.069e-15, 8.059e-14}, {0.0, 0.0} /* 900 km is not tabulated */,
                           {1.150e-15, 1.810e-14}};
  for (size_t k = 0; k < rows.size(); ++k) {
    ASSERT_EQ(rows[k].size(), 4u);
    EXPECT_DOUBLE_EQ(rows[k][0], 200.0 + 100.0 * k);
    EXPECT_NEAR(rows[k][1], vallado[k], 1e-12 * vallado[k]) << rows[k][0];
    // Noon at Greenwich near the equinox: the point is 30 deg west of the bulge apex, so its density lies
    // between the table's min and max, closer to the max (cos^4(15 deg) = 0.87 of the way).
    if (hp[k][1] > 0.0) {
      EXPECT_GT(rows[k][2], hp[k][0] + 0.8 * (hp[k][1] - hp[k][0])) << rows[k][0];
      EXPECT_LT(rows[k][2], hp[k][0] + 0.95 * (hp[k][1] - hp[k][0])) << rows[k][0];
    }
    EXPECT_GT(rows[k][3], 0.0);
  }
  // The NRLMSISE-00 column is the model's drag density at that geodetic point, day 79, 43200 s UT.
  facetray::env::NrlmsiseInput in;
  in.day_of_year = 79;
  in.seconds_ut = 43200.0;
  in.altitude_km = 400.0;
  in.local_solar_time_h = 12.0;
  EXPECT_NEAR(rows[2][3], facetray::env::nrlmsise00(in).mass_density_with_anomalous_o, 1e-9 * rows[2][3]);
}

TEST(AtmosphereCli, BadInputExitsWithStatus2) {
  const fs::path out = fs::temp_directory_path() / "facetray_atmosphere_never.csv";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--atmosphere msis --epoch 2026-01-01", "unknown atmosphere 'msis'"},
      {"--atmosphere harris-priester --epoch 2026-01-01 --altitudes 50:200:10", "outside the model's 100 .. 1000"},
      {"--atmosphere exponential --epoch 2026-01-01 --altitudes 300:200:10", "--altitudes"},
      {"--atmosphere exponential --epoch 2026-01-01 --lat 91", "--lat"},
      {"--atmosphere exponential --epoch tomorrow", "--epoch"},
  };
  for (const auto& [args, fragment] : cases) {
    fs::remove(out);
    const CliRun r = run_facetray("atmosphere " + args + " --out '" + out.string() + "'");
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}
