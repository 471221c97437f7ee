// `build --rate-derivatives` and `solve --rate-derivatives / --body-rate`: the 18 drag_rate.* channels in the
// EXR, listed by `info`, kept by CSV export, shards + merge, resume and the table runtime, equal to what `solve`
// reports at a node; a zero body rate printing the plain solve's numbers; bad --body-rate / --speed refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include <signal.h>

#include "tables/csv_io.hpp"
#include "tables/exr_io.hpp"
#include "tables/table.hpp"
#include "tests/cli/child_process.hpp"
#include "tests/cli/scratch_dir.hpp"
#include "tests/run_cli.hpp"
#include "tests/solver/build_test_models.hpp"

namespace fs = std::filesystem;
using facetray::test::quoted;
using facetray::test::run_facetray;

namespace {

class RateCli : public facetray::test::ScratchDirTest {
 protected:
  RateCli() : ScratchDirTest("rate") {}
  // Two panels, the smaller shadowing the larger for many directions, off the reference point.
  fs::path model() { return facetray::build_test::write_plates_model(dir_); }
};

const char* const kAxes[] = {"x", "y", "z"};

}  // namespace

TEST_F(RateCli, BuildStoresTheChannelsThatInfoListsAndSolveReports) {
  const fs::path m = model(), t = dir_ / "t.exr";
  // Steps of no special angle: at 45 deg the panels' shadow edges fall on sample rows, and the rays' answer then
  // jumps with the last bit of the direction (the direction printed below is the node's to 17 digits, not bits).
  const auto b = run_facetray("build " + quoted(m) + " --az-step 40 --el-step 36 --pixel 0.04 --rate-derivatives "
                              "--quiet --out " + quoted(t));
  ASSERT_EQ(b.status, 0) << b.err;
  const auto info = run_facetray("info " + quoted(t));
  ASSERT_EQ(info.status, 0) << info.err;
  int listed = 0;
  for (const char* q : {"force", "torque"})
    for (const char* i : kAxes)
      for (const char* k : kAxes) {
        const std::string name = std::string("drag_rate.") + q + "." + i + "." + k;
        if (info.out.find(name) != std::string::npos) ++listed;
      }
  EXPECT_EQ(listed, 18) << info.out;
  EXPECT_NE(info.out.find("\"rate_derivatives\":true"), std::string::npos) << info.out;  // solver_settings

  // The table at a node holds (as floats) what `solve --rate-derivatives` prints for that direction.
  const facetray::Table table = facetray::Table::load(t);
  ASSERT_TRUE(table.has_drag_rate());
  const facetray::Grid& grid = table.grid();
  const Eigen::Vector3d dir = grid.direction(2, 2);  // az -100, el -18
  char text[128];
  std::snprintf(text, sizeof text, "%.17g,%.17g,%.17g", dir.x(), dir.y(), dir.z());
  const auto s = run_facetray("solve " + quoted(m) + " --pixel 0.04 --rate-derivatives --json --dir " + text);
  ASSERT_EQ(s.status, 0) << s.err;
  const auto j = nlohmann::json::parse(s.out)["results"][0]["drag_rate"];
  const facetray::DragRate d = table.drag_rate(dir);
  double scale = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) scale = std::max(scale, std::abs(j["torque"][i][k].get<double>()));
  ASSERT_GT(scale, 0.0);
  // The table holds floats of the solve at the node: equal to float rounding.
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(d.force(i, k), j["force"][i][k].get<double>(), 1e-6 * scale) << i << k;
      EXPECT_NEAR(d.torque(i, k), j["torque"][i][k].get<double>(), 1e-6 * scale) << i << k;
    }

  // CSV export keeps all 18 columns with the same floats.
  const fs::path csv = dir_ / "t.csv";
  const auto e = run_facetray("export " + quoted(t) + " --format csv --out " + quoted(csv));
  ASSERT_EQ(e.status, 0) << e.err;
  const facetray::TableData a = facetray::read_exr(t), c = facetray::read_csv(csv);
  for (const auto& name : facetray::channel::drag_rate()) {
    ASSERT_TRUE(c.has(name)) << name;
    for (size_t n = 0; n < a.grid.size(); ++n) EXPECT_EQ(a.find(name)[n], c.find(name)[n]) << name;
  }
}

TEST_F(RateCli, ShardsMergeToTheWholeBuild) {
  const fs::path m = model(), whole = dir_ / "whole.exr", merged = dir_ / "merged.exr";
  const std::string common = "build " + quoted(m) + " --step 60 --pixel 0.05 --rate-derivatives --quiet";
  ASSERT_EQ(run_facetray(common + " --out " + quoted(whole)).status, 0);
  for (int k = 0; k < 2; ++k) {
    const auto r = run_facetray(common + " --shard " + std::to_string(k) + "/2 --out " +
                                quoted(dir_ / ("s" + std::to_string(k) + ".shard")));
    ASSERT_EQ(r.status, 0) << r.err;
  }
  const auto r = run_facetray("merge " + quoted(dir_ / "s0.shard") + " " + quoted(dir_ / "s1.shard") +
                              " --quiet --out " + quoted(merged));
  ASSERT_EQ(r.status, 0) << r.err;
  const facetray::TableData a = facetray::read_exr(whole), b = facetray::read_exr(merged);
  EXPECT_EQ(a.channels, b.channels);
  EXPECT_EQ(a.values, b.values);
  EXPECT_TRUE(a.has("drag_rate.force.y.z"));
}

TEST_F(RateCli, ZeroBodyRatePrintsThePlainSolve) {
  const fs::path m = model();
  const std::string solve = "solve " + quoted(m) + " --pixel 0.04 --json --dir 0.3,-0.4,0.86 --dir -1,0.2,0.1";
  const auto plain = run_facetray(solve);
  const auto zero = run_facetray(solve + " --body-rate 0,0,0 --speed 7600");
  ASSERT_EQ(plain.status, 0) << plain.err;
  ASSERT_EQ(zero.status, 0) << zero.err;
  EXPECT_EQ(plain.out, zero.out);
  // A real rate changes the drag torque (the panels are off the reference point).
  const auto turning = run_facetray(solve + " --body-rate 0.2,0,0 --speed 7600");
  ASSERT_EQ(turning.status, 0) << turning.err;
  EXPECT_NE(plain.out, turning.out);
}

TEST_F(RateCli, BadBodyRateInputIsRefusedByName) {
  const fs::path m = model();
  const std::string solve = "solve " + quoted(m) + " --dir 0,0,1";
  struct Bad {
    std::string args, names;
  };
  const Bad cases[] = {{" --body-rate 1,2 --speed 7600", "--body-rate"},
                       {" --body-rate nan,0,0 --speed 7600", "--body-rate"},
                       {" --body-rate 0,0,0.1", "--speed"},
                       {" --body-rate 0,0,0.1 --speed 0", "--speed"},
                       {" --body-rate 0,0,0.1 --speed -7600", "--speed"},
                       {" --body-rate 0,0,0.1 --speed inf", "--speed"},
                       {" --speed 7600", "--speed"}};
  for (const Bad& c : cases) {
    const auto r = run_facetray(solve + c.args);
    EXPECT_NE(r.status, 0) << c.args;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << c.args << ": " << r.err;
  }
}

// An interrupted --rate-derivatives build resumes to the uninterrupted bytes, and only with the flag: the
// checkpoint's settings and channels say what it holds.
TEST_F(RateCli, InterruptedBuildResumesOnlyWithTheFlag) {
  const fs::path m = facetray::build_test::write_box_model(dir_);
  const fs::path whole = dir_ / "whole.exr", out = dir_ / "out.exr", ckpt = dir_ / "out.exr.partial";
  auto args = [&](const fs::path& o) {
    return std::vector<std::string>{m.string(), "--step", "6", "--pixel", "0.03", "--rate-derivatives", "--out",
                                    o.string(), "--checkpoint-interval", "0.2", "--quiet"};
  };
  auto build = [&](std::vector<std::string> a, const std::string& err) {
    a.insert(a.begin(), {FACETRAY_EXE, "build"});
    return facetray::test::start_child(a, dir_ / err);
  };
  ASSERT_EQ(facetray::test::wait_for(build(args(whole), "whole.err")).status, 0);
  auto one = args(out);
  one.insert(one.end(), {"--threads", "1"});
  const facetray::test::Child c = build(one, "out.err");
  ASSERT_TRUE(facetray::test::wait_until_exists(ckpt, 30.0)) << "no checkpoint appeared";
  ::kill(c.pid, SIGTERM);
  const facetray::test::Finished f = facetray::test::wait_for(c);
  EXPECT_EQ(f.status, 128 + SIGTERM) << f.err;
  EXPECT_TRUE(facetray::test::contains(f.err, "--rate-derivatives")) << f.err;  // the resume command keeps it
  ASSERT_TRUE(fs::exists(ckpt));

  const auto refused = run_facetray("build " + quoted(m) + " --step 6 --pixel 0.03 --quiet --resume --out " +
                                    quoted(out));
  EXPECT_EQ(refused.status, 2) << refused.err;
  EXPECT_TRUE(facetray::test::contains(refused.err, "\"rate_derivatives\":true")) << refused.err;
  EXPECT_TRUE(fs::exists(ckpt));
  auto again = args(out);
  again.push_back("--resume");
  const facetray::test::Finished r = facetray::test::wait_for(build(again, "resume.err"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(facetray::build_test::read_bytes(out) == facetray::build_test::read_bytes(whole));
}
