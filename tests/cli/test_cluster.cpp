// Cluster builds as users run them (docs/cluster.md): `build --shard K/N` then `merge`, and `mpirun -n R facetray
// build`, each byte-identical to the one-process table, kill -9 then --resume included; shard files refused by
// the table readers; bad shard sets refused by merge with the file named.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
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
using facetray::test::wait_for;
using facetray::test::wait_until_exists;

std::string q(const fs::path& p) { return facetray::test::quoted(p); }

// The box on a 6 deg grid (1772 solves, about 1.5 s of CPU): long enough to kill after the first 0.2 s checkpoint.
std::vector<std::string> box_args(const fs::path& model, const fs::path& out) {
  return {"build", model.string(), "--step", "6", "--pixel", "0.03", "--out", out.string(), "--checkpoint-interval",
          "0.2", "--quiet"};
}

Finished facetray_cli(std::vector<std::string> args, const fs::path& err) {
  args.insert(args.begin(), FACETRAY_EXE);
  return wait_for(facetray::test::start_child(args, err));
}

class ClusterCli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(FACETRAY_EXE)) << FACETRAY_EXE;
    model_ = facetray::build_test::write_box_model(dir_.path);
    auto args = box_args(model_, dir_ / "one.exr");
    args.insert(args.end(), {"--threads", "2"});
    const Finished f = facetray_cli(args, dir_ / "one.err");
    ASSERT_EQ(f.status, 0) << f.err;
  }
  // Shard k of n, built by one process.
  fs::path shard(uint32_t k, uint32_t n, const std::string& extra = "") {
    const fs::path out = dir_ / ("part-" + std::to_string(k) + "-of-" + std::to_string(n) + ".exr");
    auto args = box_args(model_, out);
    args.insert(args.end(), {"--shard", std::to_string(k) + "/" + std::to_string(n), "--threads", "1"});
    if (!extra.empty()) args.push_back(extra);
    const Finished f = facetray_cli(args, dir_ / "shard.err");
    EXPECT_EQ(f.status, 0) << f.err;
    return out;
  }
  TempDir dir_{"cluster-cli"};
  fs::path model_;
};

TEST_F(ClusterCli, ThreeShardsThenMergeGiveTheOneProcessBytes) {
  const fs::path a = shard(0, 3), b = shard(1, 3), c = shard(2, 3);
  const auto r = run_facetray("merge " + q(c) + " " + q(a) + " " + q(b) + " --out " + q(dir_ / "merged.exr"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "from 3 shards")) << r.err;
  EXPECT_TRUE(read_bytes(dir_ / "merged.exr") == read_bytes(dir_ / "one.exr")) << "merged table differs";
}

TEST_F(ClusterCli, KillNineDuringAShardThenResumeGivesTheSameBytes) {
  const fs::path out = dir_ / "killed.exr", ckpt = dir_ / "killed.exr.partial";
  auto args = box_args(model_, out);
  args.insert(args.begin(), FACETRAY_EXE);
  args.insert(args.end(), {"--shard", "1/2", "--threads", "1"});
  const auto child = facetray::test::start_child(args, dir_ / "killed.err");
  ASSERT_TRUE(wait_until_exists(ckpt, 30.0)) << "no checkpoint appeared";
  ::kill(child.pid, SIGKILL);
  EXPECT_EQ(wait_for(child).signal, SIGKILL);
  EXPECT_FALSE(fs::exists(out)) << "a killed shard build must not leave a shard file";
  args.push_back("--resume");
  args.erase(args.begin());
  const Finished f = facetray_cli(args, dir_ / "resumed.err");
  ASSERT_EQ(f.status, 0) << f.err;
  EXPECT_FALSE(fs::exists(ckpt));
  const auto r = run_facetray("merge " + q(shard(0, 2)) + " " + q(out) + " --out " + q(dir_ / "merged.exr"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(read_bytes(dir_ / "merged.exr") == read_bytes(dir_ / "one.exr")) << "resumed shard differs";
}

TEST_F(ClusterCli, TableReadersRefuseAShardFileAndSayWhatToDo) {
  const fs::path s = shard(0, 2);
  for (const std::string cmd : {"info " + q(s), "query " + q(s) + " --dir 1,0,0",
                                "export " + q(s) + " --format csv --out " + q(dir_ / "x.csv")}) {
    const auto r = run_facetray(cmd);
    EXPECT_EQ(r.status, 2) << cmd << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, "is a facetray shard file")) << cmd << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, "facetray merge")) << cmd << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "x.csv"));
}

TEST_F(ClusterCli, MergeAndBuildRefuseBadShardSets) {
  const fs::path a = shard(0, 3), c = shard(2, 3);
  auto r = run_facetray("merge " + q(a) + " " + q(c) + " --out " + q(dir_ / "m.exr"));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "missing shard 1/3")) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "m.exr"));
  r = run_facetray("merge " + q(a) + " " + q(a) + " --out " + q(dir_ / "m.exr"));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "repeats shard 0/3")) << r.err;
  r = run_facetray("merge " + q(dir_ / "one.exr") + " --out " + q(dir_ / "m.exr"));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "not a facetray shard file")) << r.err;
  r = run_facetray("build " + q(model_) + " --step 30 --shard 3/3 --out " + q(dir_ / "m.exr"));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "--shard 3/3")) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "m.exr"));
}

// examples/cluster/slurm-array.sh as submitted, with a stand-in `sbatch` that runs each job at once (array tasks
// in order, then the merge): the table it leaves is the one-process table, and a resubmission skips done shards.
TEST_F(ClusterCli, SlurmArrayExampleGivesTheOneProcessTable) {
  const fs::path bin = dir_ / "bin";
  fs::create_directories(bin);
  facetray::build_test::write_text(bin / "sbatch", R"(#!/usr/bin/env bash
array=""; wrap=""
while [ $# -gt 0 ]; do
  case "$1" in --array=*) array="${1#--array=}" ;; --wrap) wrap="$2"; shift ;; esac
  shift
done
if [ -n "$array" ]; then
  for i in $(seq "${array%-*}" "${array#*-}"); do
    SLURM_ARRAY_TASK_ID=$i SLURM_CPUS_PER_TASK=1 bash -c "$wrap" >/dev/null || exit 1
  done
else
  bash -c "$wrap" >/dev/null || exit 1
fi
echo 4242
)");
  fs::permissions(bin / "sbatch", fs::perms::owner_all);
  const fs::path script = fs::path(FACETRAY_TEST_DATA).parent_path().parent_path() / "examples" / "cluster" /
                          "slurm-array.sh";
  const std::string cmd = "PATH=" + q(bin) + ":\"$PATH\" FACETRAY=" + q(FACETRAY_EXE) + " bash " + q(script) + " " +
                          q(model_) + " 6 " + q(dir_ / "slurm.exr") + " 3 >" + q(dir_ / "slurm.out") + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_bytes(dir_ / "slurm.out");
  EXPECT_TRUE(contains(read_bytes(dir_ / "slurm.out"), "submitted shards 4242")) << read_bytes(dir_ / "slurm.out");
  // The example passes no ray options: its reference is a one-process build at the model's defaults.
  const auto r = run_facetray("build " + q(model_) + " --step 6 --out " + q(dir_ / "default.exr") + " --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(read_bytes(dir_ / "slurm.exr") == read_bytes(dir_ / "default.exr")) << "the example's table differs";
  // Submitted again: every shard file exists, so no shard is rebuilt, and the merge gives the same table.
  const auto before = fs::last_write_time(dir_ / "slurm.parts" / "part-0.shard");
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_bytes(dir_ / "slurm.out");
  EXPECT_EQ(fs::last_write_time(dir_ / "slurm.parts" / "part-0.shard"), before);
  EXPECT_TRUE(read_bytes(dir_ / "slurm.exr") == read_bytes(dir_ / "default.exr"));
}

#ifdef FACETRAY_MPIEXEC
// mpirun as root needs --allow-run-as-root, more ranks than cores --oversubscribe; single-copy shared memory
// (CMA) is off because containers often forbid the ptrace it needs.
std::vector<std::string> mpirun(int ranks) {
  std::vector<std::string> argv;
#ifdef FACETRAY_SANITIZED
  // Open MPI's start-up leaks are suppressed by library name (scripts/lsan.supp), which needs whole stacks through
  // its uninstrumented code: the slow unwinder, for the ranks only.
  const char* asan = std::getenv("ASAN_OPTIONS");
  argv = {"/usr/bin/env", std::string("ASAN_OPTIONS=") + (asan ? asan : "") + ":fast_unwind_on_malloc=0"};
#endif
  for (const std::string& a : {std::string(FACETRAY_MPIEXEC), std::string("--allow-run-as-root"),
                               std::string("--oversubscribe"), std::string("--bind-to"), std::string("none"),
                               std::string("--mca"), std::string("btl_vader_single_copy_mechanism"),
                               std::string("none"), std::string("-n"), std::to_string(ranks),
                               std::string(FACETRAY_EXE)})
    argv.push_back(a);
  return argv;
}

// The processes whose parent is `parent` (from /proc).
std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    std::getline(stat, line);
    const size_t close = line.rfind(')');  // "pid (comm) state ppid ..."
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent) out.push_back(static_cast<pid_t>(std::stoi(name)));
  }
  return out;
}

Finished mpi_build(int ranks, std::vector<std::string> args, const fs::path& err) {
  std::vector<std::string> argv = mpirun(ranks);
  argv.insert(argv.end(), args.begin(), args.end());
  return wait_for(facetray::test::start_child(argv, err));
}

TEST_F(ClusterCli, TwoAndThreeMpiRanksGiveTheOneProcessBytes) {
  for (int ranks : {2, 3}) {
    const fs::path out = dir_ / ("mpi" + std::to_string(ranks) + ".exr");
    auto args = box_args(model_, out);
    args.erase(std::find(args.begin(), args.end(), "--quiet"));
    args.insert(args.end(), {"--threads", ranks == 2 ? "2" : "1"});
    const Finished f = mpi_build(ranks, args, dir_ / "mpi.err");
    ASSERT_EQ(f.status, 0) << f.err;
    EXPECT_TRUE(contains(f.err, "on " + std::to_string(ranks) + " MPI ranks")) << f.err;
    EXPECT_TRUE(contains(f.err, "build: 1891/1891 directions (100.0%)")) << "rank 0 reports the whole run\n" << f.err;
    EXPECT_TRUE(read_bytes(out) == read_bytes(dir_ / "one.exr")) << ranks << " ranks: table differs";
  }
}

// kill -9 of the whole run (every rank, then mpirun) at a checkpoint, then --resume on another rank count: the
// very same bytes.
TEST_F(ClusterCli, KillNineUnderMpiThenResumeGivesTheSameBytes) {
  const fs::path out = dir_ / "mpi-killed.exr", ckpt = dir_ / "mpi-killed.exr.partial";
  auto args = box_args(model_, out);
  args.insert(args.end(), {"--threads", "1"});
  std::vector<std::string> argv = mpirun(2);
  argv.insert(argv.end(), args.begin(), args.end());
  const auto child = facetray::test::start_child(argv, dir_ / "mpi-killed.err");
  ASSERT_TRUE(wait_until_exists(ckpt, 60.0)) << "no checkpoint appeared";
  // Every rank at once, as a node failure would (mpirun starts them in their own process groups), then mpirun.
  for (pid_t rank : children_of(child.pid)) ::kill(rank, SIGKILL);
  ::kill(child.pid, SIGKILL);
  wait_for(child);
  // The ranks are mpirun's children, not ours: wait until rank 0 has died and the kernel has dropped its lock.
  for (int k = 0; k < 3000; ++k) {
    const int fd = ::open((out.string() + ".lock").c_str(), O_RDWR | O_CLOEXEC);
    const bool free = fd < 0 || ::flock(fd, LOCK_EX | LOCK_NB) == 0;
    if (fd >= 0) ::close(fd);
    if (free) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_FALSE(fs::exists(out));
  args.push_back("--resume");
  const Finished f = mpi_build(3, args, dir_ / "mpi-resumed.err");
  ASSERT_EQ(f.status, 0) << f.err;
  EXPECT_TRUE(read_bytes(out) == read_bytes(dir_ / "one.exr")) << "resumed MPI table differs";
}

TEST_F(ClusterCli, MpiAndShardTogetherAndBadInputOnEveryRankAreOneCleanError) {
  auto args = box_args(model_, dir_ / "x.exr");
  args.insert(args.end(), {"--shard", "0/2"});
  Finished f = mpi_build(2, args, dir_ / "both.err");
  EXPECT_NE(f.status, 0);
  EXPECT_TRUE(contains(f.err, "--shard and mpirun")) << f.err;
  f = mpi_build(2, {"build", (dir_ / "missing.toml").string(), "--step", "30", "--out", (dir_ / "x.exr").string()},
                dir_ / "missing.err");
  EXPECT_NE(f.status, 0);
  EXPECT_TRUE(contains(f.err, "missing.toml")) << f.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.exr"));
}
#else
// Without MPI a launcher's ranks must not each build the whole table.
TEST_F(ClusterCli, MpiLaunchWithoutMpiIsRefused) {
  const auto r = run_facetray("build " + q(model_) + " --step 30 --out " + q(dir_ / "x.exr"), {});
  (void)r;
  const auto e = std::system(("OMPI_COMM_WORLD_SIZE=2 '" + std::string(FACETRAY_EXE) + "' build " + q(model_) +
                              " --step 30 --out " + q(dir_ / "y.exr") + " 2>" + q(dir_ / "y.err")).c_str());
  EXPECT_EQ(WEXITSTATUS(e), 2);
  EXPECT_TRUE(contains(read_bytes(dir_ / "y.err"), "built without MPI")) << read_bytes(dir_ / "y.err");
  EXPECT_FALSE(fs::exists(dir_ / "y.exr"));
}
#endif

}  // namespace
