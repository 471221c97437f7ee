// Faults survived with nothing lost (docs/reliability.md): a full disk (RLIMIT_FSIZE, SIGXFSZ ignored) while
// writing a table, a SPAD file or a checkpoint; a final table write that fails after the work is done; damaged
// checkpoints; two builds of one output at once.
#include <gtest/gtest.h>

#include <signal.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/cli/child_process.hpp"
#include "tests/run_cli.hpp"
#include "tests/solver/build_test_models.hpp"

namespace {

namespace fs = std::filesystem;
using facetray::build_test::read_bytes;
using facetray::build_test::TempDir;
using facetray::test::contains;
using facetray::test::Finished;
using facetray::test::run_facetray;

std::string q(const fs::path& p) { return facetray::test::quoted(p); }

// `facetray ARGS` under `ulimit -f KB` (1 KiB blocks in bash), stderr captured.
Finished with_file_limit(int kb, const std::string& args, const fs::path& err) {
  const std::string cmd = "ulimit -f " + std::to_string(kb) + "; exec '" + std::string(FACETRAY_EXE) + "' " + args;
  return facetray::test::wait_for(facetray::test::start_child({"/bin/bash", "-c", cmd}, err));
}

// Files in `dir` whose names contain "tmp": what a torn write would leave behind.
std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find("tmp") != std::string::npos) out.push_back(e.path().string());
  return out;
}

class Faults : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = facetray::build_test::write_box_model(dir_.path);
    const auto r = run_facetray("build " + q(model_) + " --step 30 --pixel 0.05 --out " + q(dir_ / "t.exr") + " --quiet");
    ASSERT_EQ(r.status, 0) << r.err;
    before_ = read_bytes(dir_ / "t.exr");
  }
  TempDir dir_{"faults"};
  fs::path model_;
  std::string before_;
};

TEST_F(Faults, DiskFullDuringATableBuildKeepsTheEarlierTable) {
  const Finished f = with_file_limit(
      1, "build " + q(model_) + " --step 30 --pixel 0.04 --out " + q(dir_ / "t.exr") + " --quiet", dir_ / "e");
  EXPECT_EQ(f.signal, 0) << "SIGXFSZ must not kill facetray";
  EXPECT_EQ(f.status, 2) << f.err;
  EXPECT_TRUE(contains(f.err, "File too large")) << f.err;
  EXPECT_EQ(read_bytes(dir_ / "t.exr"), before_) << "the earlier table must survive";
  EXPECT_EQ(leftovers(dir_.path), std::vector<std::string>{});
}

TEST_F(Faults, DiskFullDuringASpadExportKeepsTheEarlierFile) {
  auto r = run_facetray("export " + q(dir_ / "t.exr") + " --format spad-srp --out " + q(dir_ / "t.spo"));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string spad = read_bytes(dir_ / "t.spo");
  const Finished f =
      with_file_limit(4, "export " + q(dir_ / "t.exr") + " --format spad-drag --out " + q(dir_ / "t.spo"), dir_ / "e");
  EXPECT_EQ(f.signal, 0);
  EXPECT_EQ(f.status, 2) << f.err;
  EXPECT_EQ(read_bytes(dir_ / "t.spo"), spad);
  EXPECT_EQ(leftovers(dir_.path), std::vector<std::string>{});
}

// The table write fails after every direction is solved (a folder now sits where the table goes): the message
// says the work is kept, and --resume writes the table without solving anything.
TEST_F(Faults, AFailedFinalWriteKeepsTheWorkAndResumeOnlyWrites) {
  const fs::path out = dir_ / "late.exr";
  const std::vector<std::string> args = {FACETRAY_EXE, "build", model_.string(), "--step", "6", "--pixel", "0.03",
                                         "--out", out.string(), "--threads", "1", "--checkpoint-interval", "0.2"};
  const auto child = facetray::test::start_child(args, dir_ / "late.err");
  ASSERT_TRUE(facetray::test::wait_until_exists(fs::path(out.string() + ".partial"), 30.0));
  fs::create_directories(out / "in-the-way");
  const Finished f = facetray::test::wait_for(child);
  EXPECT_EQ(f.status, 2) << f.err;
  EXPECT_TRUE(contains(f.err, "--resume writes the file without solving again")) << f.err;
  fs::remove_all(out);
  const auto r = run_facetray("build " + q(model_) + " --step 6 --pixel 0.03 --out " + q(out) + " --resume");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.err, " 0 solved in this run")) << r.err;
  const auto ref = run_facetray("build " + q(model_) + " --step 6 --pixel 0.03 --out " + q(dir_ / "ref.exr") + " --quiet");
  ASSERT_EQ(ref.status, 0) << ref.err;
  EXPECT_TRUE(read_bytes(out) == read_bytes(dir_ / "ref.exr"));
}

TEST_F(Faults, TruncatedOrFlippedCheckpointsAreRefused) {
  const fs::path out = dir_ / "c.exr", ckpt = dir_ / "c.exr.partial";
  const std::vector<std::string> args = {FACETRAY_EXE, "build", model_.string(), "--step", "6", "--pixel", "0.03",
                                         "--out", out.string(), "--threads", "1", "--checkpoint-interval", "0.2"};
  const auto child = facetray::test::start_child(args, dir_ / "c.err");
  ASSERT_TRUE(facetray::test::wait_until_exists(ckpt, 30.0));
  ::kill(child.pid, SIGKILL);
  facetray::test::wait_for(child);
  const std::string good = read_bytes(ckpt);
  for (const std::string& damaged : {good.substr(0, good.size() / 2), good.substr(0, good.size() - 1),
                                     [&] { std::string b = good; b[b.size() / 3] ^= 1; return b; }()}) {
    facetray::build_test::write_text(ckpt, damaged);
    const auto r = run_facetray("build " + q(model_) + " --step 6 --pixel 0.03 --out " + q(out) + " --resume");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_TRUE(contains(r.err, "checkpoint is truncated or corrupted")) << r.err;
    EXPECT_FALSE(fs::exists(out)) << "never a table from a damaged checkpoint";
  }
}

TEST_F(Faults, TwoBuildsOfOneOutputCannotMix) {
  const fs::path out = dir_ / "both.exr";
  const std::vector<std::string> args = {FACETRAY_EXE, "build", model_.string(), "--step", "6", "--pixel", "0.03",
                                         "--out", out.string(), "--threads", "1", "--quiet"};
  const auto first = facetray::test::start_child(args, dir_ / "first.err");
  ASSERT_TRUE(facetray::test::wait_until_exists(fs::path(out.string() + ".lock"), 30.0));
  const Finished second = facetray::test::wait_for(facetray::test::start_child(args, dir_ / "second.err"));
  EXPECT_EQ(second.status, 2) << second.err;
  EXPECT_TRUE(contains(second.err, "another facetray build is writing this output")) << second.err;
  const Finished one = facetray::test::wait_for(first);
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_FALSE(fs::exists(out.string() + ".lock"));
  const auto ref = run_facetray("build " + q(model_) + " --step 6 --pixel 0.03 --out " + q(dir_ / "ref.exr") + " --quiet");
  ASSERT_EQ(ref.status, 0);
  EXPECT_TRUE(read_bytes(out) == read_bytes(dir_ / "ref.exr")) << "the winner's table is whole";
}

}  // namespace
