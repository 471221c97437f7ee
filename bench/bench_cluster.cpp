// Benchmark 6: cluster builds (docs/cluster.md). Strong scaling of one Aquarius table over MPI ranks x TBB
// threads, the overhead and balance of --shard K/N, and the per-direction cost a cluster plan starts from.
//
// Every row runs the real command line (`facetray build`, under mpirun for the MPI rows) as a child process;
// its CPU time is the child's rusage, which includes the ranks mpirun waits for. Each row's table is compared
// byte for byte with the one-process table. Rows with more workers (ranks x threads) than cores are marked
// oversubscribed: they measure overhead, not speed-up.
//
//   bench_cluster [--full] [--step DEG] [--tolerance T] [--json FILE] [--work DIR]
//
// Default: the Aquarius 4 deg grid (about 3 min on 2 cores); --full: the 2 deg grid (about 12 min).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "bench/common.hpp"

using namespace facetray;
using namespace facetray::bench;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

struct Run {
  double wall = 0.0, cpu = 0.0;
  int status = -1;
};

// Runs argv with stdout and stderr to `log`; wall clock and the CPU time of it and every descendant it waited for.
Run run(const std::vector<std::string>& argv, const fs::path& log) {
  const double t0 = now_s();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const FILE* f = std::freopen(log.c_str(), "w", stdout);
    (void)f;
    ::dup2(::fileno(stdout), 2);
    std::vector<char*> p;
    for (const auto& a : argv) p.push_back(const_cast<char*>(a.c_str()));
    p.push_back(nullptr);
    ::execv(p[0], p.data());
    ::_exit(127);
  }
  int raw = 0;
  rusage ru{};
  ::wait4(pid, &raw, 0, &ru);
  Run r;
  r.wall = now_s() - t0;
  r.cpu = double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) + 1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse_options(argc, argv);
  double step = o.full ? 2.0 : 4.0, tolerance = 1e-2;
  for (size_t k = 0; k + 1 < o.rest.size(); ++k) {
    if (o.rest[k] == "--step") step = std::stod(o.rest[k + 1]);
    if (o.rest[k] == "--tolerance") tolerance = std::stod(o.rest[k + 1]);
  }
  fs::create_directories(o.work / "cluster");
  const fs::path dir = o.work / "cluster";
  const ModelRef model = model_ref("aquarius", o.work);
  const int cores = int(std::thread::hardware_concurrency());
  const std::string exe = FACETRAY_EXE;
  const std::string tol = fmt(tolerance, 6);
  auto build_args = [&](const fs::path& out, int threads) {
    return std::vector<std::string>{exe, "build", model.path.string(), "--step", fmt(step, 4), "--tolerance", tol,
                                    "--out", out.string(), "--threads", std::to_string(threads), "--quiet"};
  };
  json result = {{"machine", machine_info()}, {"model", model.name}, {"step_deg", step},
                 {"tolerance", tolerance}, {"cores", cores}};

  // The one-process baseline, one thread: what every speed-up and overhead is relative to.
  const fs::path base = dir / "one-t1.exr";
  fs::remove(base);
  std::cerr << "bench_cluster: Aquarius " << step << " deg, tolerance " << tolerance << ": one process, 1 thread\n";
  const Run t1 = run(build_args(base, 1), dir / "one-t1.log");
  if (t1.status != 0) {
    std::cerr << "bench_cluster: the baseline build failed; see " << (dir / "one-t1.log") << "\n";
    return 1;
  }
  const std::string reference = bytes_of(base);

  TextTable scaling({"ranks", "threads/rank", "workers", "wall s", "cpu s", "speed-up", "efficiency", "identical",
                     "note"});
  json rows = json::array();
  auto add_row = [&](int ranks, int threads, const Run& r, const fs::path& out) {
    const int workers = ranks * threads;
    const double speedup = t1.wall / r.wall;
    const double efficiency = speedup / std::min(workers, cores);  // per core the row could use
    const bool same = r.status == 0 && bytes_of(out) == reference;
    const bool over = workers > cores;
    scaling.add({std::to_string(ranks), std::to_string(threads), std::to_string(workers), fmt(r.wall, 1),
                 fmt(r.cpu, 1), fmt(speedup, 2), fmt(efficiency, 2), same ? "yes" : "NO",
                 over ? "oversubscribed" : ""});
    rows.push_back({{"ranks", ranks}, {"threads_per_rank", threads}, {"wall_s", r.wall}, {"cpu_s", r.cpu},
                    {"speedup", speedup}, {"efficiency_per_core", efficiency}, {"byte_identical", same},
                    {"oversubscribed", over}, {"mpi", ranks > 1}});
  };
  add_row(1, 1, t1, base);
  {
    const fs::path out = dir / "one-t2.exr";
    fs::remove(out);
    std::cerr << "bench_cluster: one process, 2 threads\n";
    add_row(1, 2, run(build_args(out, 2), dir / "one-t2.log"), out);
  }
#ifdef FACETRAY_MPIEXEC
  for (int ranks : {2, 4})
    for (int threads : {1, 2}) {
      const fs::path out = dir / ("mpi-" + std::to_string(ranks) + "x" + std::to_string(threads) + ".exr");
      fs::remove(out);
      std::vector<std::string> a = {FACETRAY_MPIEXEC, "--allow-run-as-root", "--oversubscribe", "--bind-to", "none",
                                    "--mca", "btl_vader_single_copy_mechanism", "none", "-n",
                                    std::to_string(ranks)};
      for (const auto& x : build_args(out, threads)) a.push_back(x);
      std::cerr << "bench_cluster: mpirun -n " << ranks << ", " << threads << " thread(s) per rank\n";
      add_row(ranks, threads, run(a, dir / ("mpi-" + std::to_string(ranks) + "x" + std::to_string(threads) + ".log")),
              out);
    }
#else
  std::cerr << "bench_cluster: built without MPI: no mpirun rows\n";
#endif
  scaling.print("Strong scaling: Aquarius " + fmt(step, 0) + " deg table, tolerance " + tol +
                " (speed-up and efficiency against one process on one thread; efficiency per usable core)");
  result["scaling"] = rows;

  // Shards: three one-thread builds one after another, then merge. Overhead = their CPU sum over the baseline's.
  TextTable shards({"shard", "wall s", "cpu s", "cpu / mean"});
  std::vector<Run> parts;
  std::vector<std::string> merge = {exe, "merge"};
  for (int k = 0; k < 3; ++k) {
    const fs::path out = dir / ("part-" + std::to_string(k) + ".exr");
    fs::remove(out);
    auto a = build_args(out, 1);
    a.insert(a.end(), {"--shard", std::to_string(k) + "/3"});
    std::cerr << "bench_cluster: shard " << k << "/3\n";
    parts.push_back(run(a, dir / ("part-" + std::to_string(k) + ".log")));
    merge.push_back(out.string());
  }
  const fs::path merged = dir / "merged.exr";
  merge.insert(merge.end(), {"--out", merged.string(), "--quiet"});
  const Run m = run(merge, dir / "merge.log");
  double sum = 0.0, top = 0.0;
  for (const Run& r : parts) sum += r.cpu, top = std::max(top, r.cpu);
  const double mean = sum / 3.0;
  json shard_rows = json::array();
  for (int k = 0; k < 3; ++k) {
    shards.add({std::to_string(k) + "/3", fmt(parts[k].wall, 1), fmt(parts[k].cpu, 1), fmt(parts[k].cpu / mean, 3)});
    shard_rows.push_back({{"shard", k}, {"wall_s", parts[k].wall}, {"cpu_s", parts[k].cpu}});
  }
  const bool merged_same = m.status == 0 && bytes_of(merged) == reference;
  shards.add({"merge", fmt(m.wall, 2), fmt(m.cpu, 2), ""});
  shards.print("Shards: 3 x --shard K/3, one thread each; overhead (sum of shard CPU / one process's CPU) " +
               fmt(sum / t1.cpu, 3) + ", balance (max / mean shard CPU) " + fmt(top / mean, 3) +
               ", merged table identical: " + (merged_same ? "yes" : "NO"));
  result["shards"] = {{"rows", shard_rows},           {"cpu_overhead", sum / t1.cpu},
                      {"balance_max_over_mean", top / mean}, {"merge_wall_s", m.wall},
                      {"merged_byte_identical", merged_same}};

  // The per-direction cost at the default accuracy (the cluster plan's input), on a 10 deg grid, 2 threads.
  {
    const fs::path out = dir / "default-10.exr";
    fs::remove(out);
    std::vector<std::string> a = {exe, "build", model.path.string(), "--step", "10", "--out", out.string(),
                                  "--threads", "2", "--quiet"};
    std::cerr << "bench_cluster: default accuracy, 10 deg, for the per-direction cost\n";
    const Run r = run(a, dir / "default-10.log");
    const double unique = 17.0 * 36.0 + 2.0;
    std::cout << "\nPer-direction cost at the default accuracy (Aquarius, 10 deg grid, 614 directions, 2 threads): "
              << fmt(1e3 * r.cpu / unique, 1) << " CPU ms per direction (" << fmt(r.wall, 1) << " s wall)\n";
    result["default_cost"] = {{"grid_deg", 10}, {"unique_directions", unique}, {"cpu_s", r.cpu}, {"wall_s", r.wall},
                              {"cpu_ms_per_direction", 1e3 * r.cpu / unique}};
  }
  result["baseline_cpu_ms_per_direction"] =
      1e3 * t1.cpu / ((180.0 / step - 1.0) * (360.0 / step) + 2.0);
  write_json(o.json, result);
  return 0;
}
