// `facetray build` as users run it: grid size, byte-identical files for any --threads, Ctrl-C / SIGTERM /
// kill -9 followed by --resume giving the very same bytes, and refusals with clear messages.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "tables/exr_io.hpp"
#include "tests/cli/child_process.hpp"
#include "tests/solver/build_test_models.hpp"

namespace {

namespace fs = std::filesystem;
using facetray::build_test::read_bytes;
using facetray::build_test::TempDir;

using facetray::test::Child;
using facetray::test::contains;
using facetray::test::Finished;
using facetray::test::wait_for;
using facetray::test::wait_until_exists;

// Starts `facetray build ARGS...` with stdout discarded and stderr captured in a file.
Child start_build(const std::vector<std::string>& args, const fs::path& err) {
  std::vector<std::string> argv = {FACETRAY_EXE, "build"};
  argv.insert(argv.end(), args.begin(), args.end());
  return facetray::test::start_child(argv, err);
}

Finished build_cli(const std::vector<std::string>& args, const fs::path& err) {
  return wait_for(start_build(args, err));
}

// The box on a 6 deg grid (1772 solves): about 1.5 s of CPU on one thread, long enough to interrupt after the
// first 0.2 s checkpoint, short enough for a test.
std::vector<std::string> slow_args(const fs::path& model, const fs::path& out) {
  return {model.string(), "--step", "6", "--pixel", "0.03", "--out", out.string(), "--checkpoint-interval", "0.2"};
}

class BuildCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("cli");
    model_ = new fs::path(facetray::build_test::write_box_model(dir_->path));
  }
  static void TearDownTestSuite() {
    delete model_;
    delete dir_;
  }
  void SetUp() override { ASSERT_TRUE(fs::exists(FACETRAY_EXE)) << "build the facetray target first: " << FACETRAY_EXE; }
  // The uninterrupted two-thread build, made once per process by the first test that needs it (ctest runs each
  // test in its own process, so tests that do not need it do not pay for it).
  static fs::path reference() {
    const fs::path out = dir_->path / "reference.exr";
    if (reference_ < 0) {
      auto args = slow_args(*model_, out);
      args.insert(args.end(), {"--threads", "2"});
      reference_ = build_cli(args, dir_->path / "reference.err").status;
    }
    EXPECT_EQ(reference_, 0) << read_bytes(dir_->path / "reference.err");
    return out;
  }

  // Interrupts a --threads 1 build with `sig` once its first checkpoint exists, then resumes it.
  void interrupt_and_resume(int sig, const std::string& name) {
    const fs::path out = dir_->path / (name + ".exr"), ckpt = dir_->path / (name + ".exr.partial");
    auto args = slow_args(*model_, out);
    args.insert(args.end(), {"--threads", "1"});
    const Child c = start_build(args, dir_->path / (name + ".err"));
    ASSERT_TRUE(wait_until_exists(ckpt, 30.0)) << "no checkpoint appeared";
    ::kill(c.pid, sig);
    const Finished f = wait_for(c);
    if (sig == SIGKILL) {
      EXPECT_EQ(f.signal, SIGKILL);
    } else {
      EXPECT_EQ(f.status, 128 + sig) << f.err;  // 130 for SIGINT, 143 for SIGTERM
      EXPECT_TRUE(contains(f.err, "interrupted")) << f.err;
      EXPECT_TRUE(contains(f.err, "--resume")) << f.err;
      EXPECT_TRUE(contains(f.err, ckpt.string())) << f.err;
    }
    EXPECT_FALSE(fs::exists(out)) << "an interrupted build must not leave a table";
    ASSERT_TRUE(fs::exists(ckpt));

    args = slow_args(*model_, out);
    args.insert(args.end(), {"--threads", "2", "--resume"});
    const Finished r = build_cli(args, dir_->path / (name + "-resume.err"));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(contains(r.err, "resuming")) << r.err;
    EXPECT_FALSE(fs::exists(ckpt));
    EXPECT_TRUE(read_bytes(out) == read_bytes(reference())) << name << ": resumed table differs";
  }

  static TempDir* dir_;
  static fs::path* model_;
  static int reference_;
};
TempDir* BuildCli::dir_ = nullptr;
fs::path* BuildCli::model_ = nullptr;
int BuildCli::reference_ = -1;

TEST_F(BuildCli, GridSizeAndProgressLines) {
  const fs::path ref = reference();
  ASSERT_TRUE(fs::exists(ref));
  const facetray::TableData t = facetray::read_exr(ref);
  EXPECT_EQ(t.grid.n_az(), 61);
  EXPECT_EQ(t.grid.n_el(), 31);
  EXPECT_EQ(t.grid.size(), 61u * 31u);
  // stderr is not a terminal here: plain lines, the last one complete.
  const std::string err = read_bytes(dir_->path / "reference.err");
  EXPECT_TRUE(contains(err, "build: 1891/1891 directions (100.0%)")) << err;
  EXPECT_FALSE(contains(err, "\r")) << "no bar redraws in a log";
}

TEST_F(BuildCli, SeparateAzimuthAndElevationSteps) {
  const fs::path out = dir_->path / "steps.exr";
  const Finished f = build_cli({model_->string(), "--az-step", "30", "--el-step", "15", "--pixel", "0.05", "--out",
                                out.string(), "--quiet"},
                               dir_->path / "steps.err");
  ASSERT_EQ(f.status, 0) << f.err;
  EXPECT_TRUE(f.err.empty()) << "--quiet: " << f.err;
  const facetray::TableData t = facetray::read_exr(out);
  EXPECT_EQ(t.grid.n_az(), 13);
  EXPECT_EQ(t.grid.n_el(), 13);
}

TEST_F(BuildCli, OneThreadGivesTheSameBytesAsTwo) {
  const fs::path out = dir_->path / "one.exr";
  auto args = slow_args(*model_, out);
  args.insert(args.end(), {"--threads", "1", "--quiet"});
  ASSERT_EQ(build_cli(args, dir_->path / "one.err").status, 0);
  EXPECT_TRUE(read_bytes(out) == read_bytes(reference()));
}

TEST_F(BuildCli, CtrlCThenResumeGivesTheSameBytes) { interrupt_and_resume(SIGINT, "sigint"); }
TEST_F(BuildCli, SigtermThenResumeGivesTheSameBytes) { interrupt_and_resume(SIGTERM, "sigterm"); }
TEST_F(BuildCli, KillNineThenResumeGivesTheSameBytes) { interrupt_and_resume(SIGKILL, "sigkill"); }

TEST_F(BuildCli, ExistingCheckpointAndChangedModelAreRefused) {
  TempDir dir("cli-refuse");
  const fs::path model = facetray::build_test::write_box_model(dir.path);
  const fs::path out = dir / "t.exr", ckpt = dir / "t.exr.partial";
  auto args = slow_args(model, out);
  args.insert(args.end(), {"--threads", "1"});
  const Child c = start_build(args, dir / "a.err");
  ASSERT_TRUE(wait_until_exists(ckpt, 30.0));
  ::kill(c.pid, SIGKILL);
  wait_for(c);

  // No --resume: the checkpoint is kept and the user is told what to do.
  Finished f = build_cli(args, dir / "b.err");
  EXPECT_EQ(f.status, 2) << f.err;
  EXPECT_TRUE(contains(f.err, ckpt.string())) << f.err;
  EXPECT_TRUE(contains(f.err, "--resume")) << f.err;

  // The model changed since the checkpoint: refused, nothing written.
  facetray::build_test::write_box_model(dir.path, {0.6, 0.1, 2.2});
  args.push_back("--resume");
  f = build_cli(args, dir / "c.err");
  EXPECT_EQ(f.status, 2) << f.err;
  EXPECT_TRUE(contains(f.err, "different model")) << f.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::exists(ckpt));
}

TEST_F(BuildCli, BadStepIsBadInput) {
  Finished f = build_cli({model_->string(), "--step", "7", "--out", (dir_->path / "x.exr").string()},
                         dir_->path / "bad.err");
  EXPECT_EQ(f.status, 2) << f.err;
  EXPECT_TRUE(contains(f.err, "--step 7")) << f.err;
  EXPECT_TRUE(contains(f.err, "divide")) << f.err;
  f = build_cli({model_->string(), "--out", (dir_->path / "x.exr").string()}, dir_->path / "nostep.err");
  EXPECT_EQ(f.status, 2) << f.err;
  EXPECT_TRUE(contains(f.err, "--step")) << f.err;
  EXPECT_FALSE(fs::exists(dir_->path / "x.exr"));
}

// The shared ray options are checked, not silently ignored, by both commands that take them.
TEST_F(BuildCli, BadRayOptionsAreBadInput) {
  const std::string out = (dir_->path / "x.exr").string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--pixel", "-0.1"}, "--pixel -0.1"}, {{"--tolerance", "1.5"}, "--tolerance 1.5"},
      {{"--max-depth", "9"}, "--max-depth 9"}, {{"--method", "fast"}, "--method fast"}};
  for (const auto& [opts, text] : cases) {
    std::vector<std::string> args = {model_->string(), "--step", "30", "--out", out};
    args.insert(args.end(), opts.begin(), opts.end());
    const Finished f = build_cli(args, dir_->path / "ray.err");
    EXPECT_EQ(f.status, 2) << f.err;
    EXPECT_TRUE(contains(f.err, text)) << f.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

}  // namespace
