// `facetray query` and `facetray info` end to end: JSON shapes, values against the cube's closed-form law,
// direction-file parsing and exit code 2 with file:line messages on bad input.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tables/analytic_tables.hpp"
#include "tables/exr_io.hpp"
#include "tests/run_cli.hpp"

namespace fs = std::filesystem;
using namespace facetray;

namespace {

using test::CliRun;

// Errors go to stderr, results to stdout: each check reads the stream the contract puts it on.
CliRun run_cli(const std::string& args) { return test::run_facetray(args); }

class CliTable : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("facetray_cli_table_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    table = dir / "cube.exr";
    TableData t = test::cube_table(cube, 10.0, Eigen::Vector3d::Zero(), true);
    for (const auto& e : channel::error) {
      float* p = t.add_channel(e);
      for (size_t k = 0; k < t.grid.size(); ++k) p[k] = 0.5f;
    }
    t.metadata[meta::model_name] = "cube";
    write_exr(t, table);
  }
  test::Cube cube;
  fs::path dir, table;
};

}  // namespace

TEST_F(CliTable, QueryJsonMatchesTheCubeLawAtGridNodes) {
  // +x lights the +x face only: F = -A (1 + rho_s + 2/3 rho_d) x with A = 4, rho_s 0.05, rho_d 0.1; the direction
  // is normalised by the CLI, so 2,0,0 is +x. Drag: F = -C_D A x with C_D 2.2.
  const CliRun r = run_cli("query '" + table.string() + "' --dir 2,0,0 --dir=-1,0,0 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["results"].size(), 2u);
  const auto& a = j["results"][0];
  EXPECT_DOUBLE_EQ(a["dir"][0].get<double>(), 1.0);
  EXPECT_NEAR(a["srp"]["force"][0].get<double>(), -4.0 * (1 + 0.05 + 2.0 / 3.0 * 0.1), 1e-5);
  EXPECT_NEAR(a["drag"]["force"][0].get<double>(), -2.2 * 4.0, 1e-5);
  EXPECT_NEAR(a["lit_area"].get<double>(), 4.0, 1e-6);
  const Wrench w = cube.srp({1, 0, 0}, Eigen::Vector3d::Zero());
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(a["srp"]["torque"][k].get<double>(), w.torque[k], 1e-5);
  EXPECT_NEAR(a["error"]["srp_torque"].get<double>(), 0.5, 1e-7);
  EXPECT_TRUE(a["error"].contains("drag_force"));
  EXPECT_NEAR(j["results"][1]["srp"]["force"][0].get<double>(), 4.0 * (1 + 0.05 + 2.0 / 3.0 * 0.1), 1e-5);
}

TEST_F(CliTable, QueryComMovesTorquesAndReadsDirectionFiles) {
  std::ofstream(dir / "dirs.txt") << "# directions\n\n0, 0, 3   # up\n1,0,0\n";
  const CliRun r = run_cli("query '" + table.string() + "' --dirs '" + (dir / "dirs.txt").string() + "' --com 0,0,1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["results"].size(), 2u);
  EXPECT_EQ(j["reference_point"][2].get<double>(), 1.0);
  const Wrench w = cube.srp({1, 0, 0}, {0, 0, 1});
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(j["results"][1]["srp"]["torque"][k].get<double>(), w.torque[k], 1e-5);
  EXPECT_DOUBLE_EQ(j["results"][0]["dir"][2].get<double>(), 1.0);
}

TEST_F(CliTable, BadDirectionsExitTwoNamingFileAndLine) {
  std::ofstream(dir / "bad.txt") << "1,0,0\n# fine\n0,0,0\n";
  CliRun r = run_cli("query '" + table.string() + "' --dirs '" + (dir / "bad.txt").string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad.txt:3"), std::string::npos) << r.err;
  std::ofstream(dir / "nan.txt") << "nan,0,1\n";
  r = run_cli("query '" + table.string() + "' --dirs '" + (dir / "nan.txt").string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("nan.txt:1"), std::string::npos) << r.err;
  std::ofstream(dir / "short.txt") << "\n1,0\n";
  r = run_cli("query '" + table.string() + "' --dirs '" + (dir / "short.txt").string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("short.txt:2"), std::string::npos) << r.err;
  r = run_cli("query '" + table.string() + "' --dir 1,x,0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--dir"), std::string::npos) << r.err;
  r = run_cli("query '" + table.string() + "'");
  EXPECT_EQ(r.status, 2);
  r = run_cli("query '" + (dir / "absent.exr").string() + "' --dir 1,0,0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("absent.exr"), std::string::npos) << r.err;
}

TEST_F(CliTable, InfoJsonDescribesTheTable) {
  const CliRun r = run_cli("info '" + table.string() + "' --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["grid"]["n_az"].get<int>(), 37);
  EXPECT_EQ(j["grid"]["n_el"].get<int>(), 19);
  EXPECT_EQ(j["metadata"]["model_name"], "cube");
  EXPECT_EQ(j["basis_materials"], nlohmann::json::array({"mli", "solar"}));
  EXPECT_EQ(j["attributes"]["facetray:format_version"], "1");
  bool saw_lit = false;
  for (const auto& c : j["channels"])
    if (c["name"] == "lit_area") {
      saw_lit = true;
      // A cube's cross-section ranges from one face (A = 4) to the body diagonal view, sqrt(3) A.
      EXPECT_NEAR(c["min"].get<double>(), 4.0, 1e-5);
      EXPECT_LE(c["max"].get<double>(), 4.0 * std::sqrt(3.0) + 1e-5);
      EXPECT_GT(c["max"].get<double>(), 6.0);
    }
  EXPECT_TRUE(saw_lit);
  const CliRun text = run_cli("info '" + table.string() + "'");
  EXPECT_EQ(text.status, 0);
  EXPECT_NE(text.out.find("37 azimuths x 19 elevations"), std::string::npos) << text.out;
}
