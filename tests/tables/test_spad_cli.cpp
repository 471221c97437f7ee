// `facetray import-spad`, `export` and `check-spad`: the JWST file through EXR and back, extension dispatch, and
// exit status 2 with a located message for bad input (no output file left behind).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>

#include "table_test_support.hpp"
#include "tables/csv_io.hpp"
#include "tables/spad_io.hpp"
#include "tests/run_cli.hpp"

namespace facetray {
namespace {

using namespace facetray::test;

// Runs in the scratch folder, so relative output names land there.
CliRun facetray_cli(const ScratchDir& dir, const std::string& args) { return run_facetray(args, dir.path); }

class SpadCli : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(fs::exists(FACETRAY_EXE)) << "build the facetray target: " << FACETRAY_EXE; }
  ScratchDir dir;
  const std::string jwst = data_file("spad/JWST-10cm1R.spo").string();
};

TEST_F(SpadCli, JwstThroughExrAndBack) {
  CliRun r = facetray_cli(dir, "import-spad '" + jwst + "' --out jwst.exr");
  ASSERT_EQ(r.status, 0) << r.err;
  r = facetray_cli(dir, "export jwst.exr --format spad-srp --out back.spo");
  ASSERT_EQ(r.status, 0) << r.err;
  r = facetray_cli(dir, "check-spad back.spo '" + jwst + "'");
  EXPECT_EQ(r.status, 0) << r.out;
  // Every record comes back as the file printed it (2 decimals), through float storage.
  const SpadRecords a = parse_spad(jwst), b = parse_spad(dir / "back.spo");
  ASSERT_EQ(a.area.size(), b.area.size());
  for (size_t k = 0; k < a.area.size(); ++k) {
    ASSERT_LT((a.area[k] - b.area[k]).norm(), 1e-4) << "record " << k;
    ASSERT_LT((a.torque[k] - b.torque[k]).norm(), 1e-4) << "record " << k;
  }
  EXPECT_EQ(b.header.at("System"), "JWST");
  EXPECT_EQ(*b.center_of_mass, *a.center_of_mass);
}

TEST_F(SpadCli, ExportDispatchesOnTheExtension) {
  CliRun r = facetray_cli(dir, "export '" + jwst + "' --format csv --out j.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const TableData t = read_csv(dir / "j.csv");
  // First JWST row (az -180, el -90): Force 31.20 0.27 287.13.
  EXPECT_NEAR(t.find("srp.force.x")[0], 31.20, 1e-5);
  EXPECT_NEAR(t.find("srp.force.y")[0], 0.27, 1e-5);
  EXPECT_NEAR(t.find("srp.force.z")[0], 287.13, 1e-4);
  r = facetray_cli(dir, "export j.csv --format spad-srp --sign stk --out s.spo");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NEAR(parse_spad(dir / "s.spo").area[0].z(), -287.13, 1e-4);  // STK sign: minus the force
}

TEST_F(SpadCli, BadInputExitsTwoWithALocatedMessageAndNoFile) {
  spit(dir / "broken.spo", "Version : 1\nAnalysis Type : Drag\n");
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {"import-spad broken.spo --out out.exr", "broken.spo:2: key 'Analysis Type'"},
      {"import-spad '" + jwst + "' --out out.exr --kind lift", "--kind"},
      {"import-spad '" + jwst + "' --out out.exr --sign up", "--sign"},
      {"export '" + jwst + "' --format spad --out out.spo", "--format"},
      {"export '" + jwst + "' --format csv --sign negative --out out.csv", "--sign"},
      {"export missing.exr --format csv --out out.csv", "missing.exr"},
      {"export broken.spo --format csv --out out.csv", "broken.spo:2:"},
      {"check-spad broken.spo", "fail the check"},
  };
  for (const auto& c : cases) {
    const CliRun r = facetray_cli(dir, c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
  }
  for (const char* f : {"out.exr", "out.spo", "out.csv"}) EXPECT_FALSE(fs::exists(dir / f)) << f;
}

}  // namespace
}  // namespace facetray
