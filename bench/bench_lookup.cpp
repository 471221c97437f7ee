// Benchmark 3 (Google Benchmark): runtime cost of a table query against summing the facet laws directly.
//
// The table is a 1 deg grid (65,341 nodes, the size a real build writes) of smooth synthetic values, written to
// EXR and read back through Table::load and facetray_open, so the query path is exactly the users'. Query cost
// does not depend on the values. Directions are random unit vectors, cycled from a fixed 4096-entry array (or
// streamed from 2^20 of them, where the table's lines come from L3 or memory). BM_OldTableSrpDrag is the query
// code as it was before the node records (commit 164fade), kept here so old and new run in the same process.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <iostream>
#include <random>

#include "bench/common.hpp"
#include "solver/facet_laws.hpp"
#include "tables/exr_io.hpp"
#include "tables/facetray_c.h"
#include "tables/fast_atan2.hpp"
#include "tables/table.hpp"

using namespace facetray;
namespace fs = std::filesystem;

namespace {

fs::path g_table_path;
constexpr size_t kDirs = 4096, kManyDirs = size_t(1) << 20;

std::vector<Eigen::Vector3d> make_directions(size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Eigen::Vector3d> v(n);
  for (auto& x : v) x = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
  return v;
}

const std::vector<Eigen::Vector3d>& random_directions() {
  static const std::vector<Eigen::Vector3d> d = make_directions(kDirs, 12345);
  return d;
}

// A second independent set: the Sun and the velocity are different directions in a simulation.
const std::vector<Eigen::Vector3d>& other_directions() {
  static const std::vector<Eigen::Vector3d> d = make_directions(kDirs, 777);
  return d;
}

// 0: the 4096 random directions; 1: 2^20 random directions (24 MB, streamed: the table's lines are rarely in
// L2); 2: a direction turning 0.01 deg per query, as an attitude between integrator steps (the stencil's nodes
// stay in cache: the arithmetic cost without memory latency), precomputed so no sin / cos is timed.
const std::vector<Eigen::Vector3d>& direction_set(int64_t set) {
  static const std::vector<Eigen::Vector3d> many = make_directions(kManyDirs, 4242);
  static const std::vector<Eigen::Vector3d> turning = [] {
    std::vector<Eigen::Vector3d> v(kManyDirs);
    for (size_t k = 0; k < kManyDirs; ++k) {
      const double a = 0.3 + double(k) * 0.01 * M_PI / 180.0;
      v[k] = Eigen::Vector3d(std::cos(a) * 0.8, std::sin(a) * 0.8, 0.6);
    }
    return v;
  }();
  return set == 0 ? random_directions() : set == 1 ? many : turning;
}
const char* const kSetNames[] = {"random 4096", "random 2^20", "turning 0.01 deg"};

// The bilinear query as it was before the node records, on the same Table's planes: libm atan2 and hypot per
// query, a division per axis, Grid::n_az() (lround) per stencil node, one plane per channel.
namespace old_path {
struct Stencil {
  size_t node[4];
  double weight[4];
};
void locate(double x, int n_nodes, int& i, double& f) {
  const int last_cell = std::max(n_nodes - 2, 0);
  const double c = std::floor(x);
  i = c < 0.0 ? 0 : (c > last_cell ? last_cell : static_cast<int>(c));
  f = std::clamp(x - i, 0.0, 1.0);
}
void sample(const TableData& t, const Eigen::Vector3d& dir, const size_t* planes, double* out) {
  const double m = dir.cwiseAbs().maxCoeff();
  if (!(m > 0.0) || !std::isfinite(m)) {
    for (int c = 0; c < 6; ++c) out[c] = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  const double az = std::atan2(dir.y(), dir.x()) * (180.0 / M_PI);
  const double el = std::atan2(dir.z(), std::hypot(dir.x(), dir.y())) * (180.0 / M_PI);
  const Grid& g = t.grid;
  int i, j;
  double fx, fy;
  locate((az + 180.0) / g.az_step_deg, g.n_az(), i, fx);
  locate((el + 90.0) / g.el_step_deg, g.n_el(), j, fy);
  const int i1 = std::min(i + 1, g.n_az() - 1), j1 = std::min(j + 1, g.n_el() - 1);
  const Stencil s{{g.index(i, j), g.index(i1, j), g.index(i, j1), g.index(i1, j1)},
                  {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy}};
  for (int c = 0; c < 6; ++c) {
    const float* p = t.values.data() + planes[c];
    double sum = 0.0;
    for (int k = 0; k < 4; ++k) sum += s.weight[k] * p[s.node[k]];
    out[c] = sum;
  }
}
struct Planes {
  size_t srp[6], drag[6];
  explicit Planes(const TableData& t) {
    auto offset = [&](const std::string& n) {
      return size_t(std::find(t.channels.begin(), t.channels.end(), n) - t.channels.begin()) * t.grid.size();
    };
    for (int a = 0; a < 3; ++a) {
      srp[a] = offset(channel::srp_force[a]), srp[3 + a] = offset(channel::srp_torque[a]);
      drag[a] = offset(channel::drag_force[a]), drag[3 + a] = offset(channel::drag_torque[a]);
    }
  }
};
Wrench query(const TableData& t, const size_t* planes, const Eigen::Vector3d& d) {
  double v[6];
  sample(t, d, planes, v);
  return {{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
}
}  // namespace old_path


const Table& table(Interpolation mode) {
  static Table bilinear = Table::load(g_table_path);
  static Table bicubic = [] {
    Table t = Table::load(g_table_path);
    t.set_interpolation(Interpolation::bicubic);
    return t;
  }();
  return mode == Interpolation::bilinear ? bilinear : bicubic;
}

// One srp() + one drag() query (force and torque each) per iteration.
void BM_TableSrpDrag(benchmark::State& state) {
  const Table& t = table(state.range(0) == 0 ? Interpolation::bilinear : Interpolation::bicubic);
  const auto& dirs = random_directions();
  size_t k = 0;
  for (auto _ : state) {
    const Eigen::Vector3d& d = dirs[k++ & (kDirs - 1)];
    Wrench s = t.srp(d), w = t.drag(d);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(w);
  }
  state.SetLabel(state.range(0) == 0 ? "bilinear" : "bicubic");
}
BENCHMARK(BM_TableSrpDrag)->Arg(0)->Arg(1);

// Bilinear srp + drag at one direction per iteration. Arg 0, the code: 0 the pre-record code (old_path, the
// baseline of this run), 1 srp() + drag(), 2 srp_drag(). Arg 1, the directions (direction_set).
void BM_Lookup(benchmark::State& state) {
  const Table& t = table(Interpolation::bilinear);
  const old_path::Planes p(t.data());
  const int64_t code = state.range(0);
  const auto& dirs = direction_set(state.range(1));
  const size_t mask = dirs.size() - 1;  // a power of two
  size_t k = 0;
  for (auto _ : state) {
    const Eigen::Vector3d& d = dirs[k++ & mask];
    if (code == 2) {
      SrpDrag r = t.srp_drag(d);
      benchmark::DoNotOptimize(r);
      continue;
    }
    Wrench s = code == 0 ? old_path::query(t.data(), p.srp, d) : t.srp(d);
    Wrench w = code == 0 ? old_path::query(t.data(), p.drag, d) : t.drag(d);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(w);
  }
  static const char* const codes[] = {"old srp+drag", "srp()+drag()", "srp_drag()"};
  state.SetLabel(std::string(codes[code]) + ", " + kSetNames[state.range(1)]);
}
BENCHMARK(BM_Lookup)->ArgsProduct({{0, 1, 2}, {0, 1, 2}});

// srp_drag(): both wrenches (and lit_area) in one query.
void BM_TableSrpDragCombined(benchmark::State& state) {
  const Table& t = table(state.range(0) == 0 ? Interpolation::bilinear : Interpolation::bicubic);
  const auto& dirs = random_directions();
  size_t k = 0;
  for (auto _ : state) {
    SrpDrag r = t.srp_drag(dirs[k++ & (kDirs - 1)]);
    benchmark::DoNotOptimize(r);
  }
  state.SetLabel(state.range(0) == 0 ? "bilinear" : "bicubic");
}
BENCHMARK(BM_TableSrpDragCombined)->Arg(0)->Arg(1);

// What a simulation asks: srp at the Sun direction and drag at the velocity direction, two unrelated directions.
void BM_TableSrpDragTwoDirections(benchmark::State& state) {
  const Table& t = table(Interpolation::bilinear);
  const auto& sun = random_directions();
  const auto& air = other_directions();
  size_t k = 0;
  for (auto _ : state) {
    const size_t i = k++ & (kDirs - 1);
    Wrench s = t.srp(sun[i]), w = t.drag(air[i]);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(w);
  }
}
BENCHMARK(BM_TableSrpDragTwoDirections);

// Batch queries, 4096 directions a call (the kernels prefetch one direction ahead); the time is per direction.
// Arg 0: srp_drag_batch (0) or srp_batch + drag_batch (1). Arg 1: the direction set (direction_set; 1 streams
// through the 2^20 directions 4096 at a time).
void BM_TableSrpDragBatch(benchmark::State& state) {
  const Table& t = table(Interpolation::bilinear);
  const bool separate = state.range(0) == 1;
  const auto& dirs = direction_set(state.range(1));
  std::vector<double> in, sf(3 * kDirs), st(3 * kDirs), df(3 * kDirs), dt(3 * kDirs);
  for (const auto& d : dirs) in.insert(in.end(), {d.x(), d.y(), d.z()});
  const size_t chunks = dirs.size() / kDirs;
  size_t c = 0;
  for (auto _ : state) {
    const double* chunk = in.data() + 3 * kDirs * (c++ % chunks);
    if (separate) {
      t.srp_batch(chunk, kDirs, sf.data(), st.data());
      t.drag_batch(chunk, kDirs, df.data(), dt.data());
    } else {
      t.srp_drag_batch(chunk, kDirs, sf.data(), st.data(), df.data(), dt.data());
    }
    benchmark::ClobberMemory();
  }
  // Seconds per direction (printed as e.g. 33.4n).
  state.counters["per_dir"] =
      benchmark::Counter(double(kDirs), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(std::string(separate ? "srp_batch+drag_batch, " : "srp_drag_batch, ") + kSetNames[state.range(1)]);
}
BENCHMARK(BM_TableSrpDragBatch)->ArgsProduct({{0, 1}, {0, 1}});

// Only the direction -> (azimuth, elevation) conversion a query starts with: two atan2 and a hypot, from libm
// (Arg 0, the old path) or fast_atan2_pair and sqrt (Arg 1, the current path).
void BM_AnglesOnly(benchmark::State& state) {
  const auto& dirs = random_directions();
  const bool fast = state.range(0) == 1;
  size_t k = 0;
  for (auto _ : state) {
    const Eigen::Vector3d& d = dirs[k++ & (kDirs - 1)];
    double az, el;
    if (fast) {
      fast_atan2_pair(d.y(), d.x(), d.z(), std::sqrt(d.x() * d.x() + d.y() * d.y()), az, el);
    } else {
      az = std::atan2(d.y(), d.x());
      el = std::atan2(d.z(), std::hypot(d.x(), d.y()));
    }
    benchmark::DoNotOptimize(az);
    benchmark::DoNotOptimize(el);
  }
  state.SetLabel(fast ? "fast_atan2_pair" : "libm");
}
BENCHMARK(BM_AnglesOnly)->Arg(0)->Arg(1);

void BM_TableSrpOnly(benchmark::State& state) {
  const Table& t = table(Interpolation::bilinear);
  const auto& dirs = random_directions();
  size_t k = 0;
  for (auto _ : state) {
    Wrench s = t.srp(dirs[k++ & (kDirs - 1)]);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_TableSrpOnly);

// The same pair of queries through the C API: facetray_srp + facetray_drag (Arg 0) or facetray_srp_drag (Arg 1).
void BM_CApiSrpDrag(benchmark::State& state) {
  facetray_table* t = facetray_open(g_table_path.c_str());
  if (t == nullptr) {
    state.SkipWithError(facetray_last_error());
    return;
  }
  const auto& dirs = random_directions();
  const bool combined = state.range(0) == 1;
  size_t k = 0;
  double f[3], tq[3], g[3], u[3];
  for (auto _ : state) {
    const double* d = dirs[k++ & (kDirs - 1)].data();
    if (combined) {
      benchmark::DoNotOptimize(facetray_srp_drag(t, d, f, tq, g, u));
    } else {
      benchmark::DoNotOptimize(facetray_srp(t, d, f, tq));
      benchmark::DoNotOptimize(facetray_drag(t, d, g, u));
    }
    benchmark::ClobberMemory();
  }
  facetray_close(t);
  state.SetLabel(combined ? "facetray_srp_drag" : "facetray_srp + facetray_drag");
}
BENCHMARK(BM_CApiSrpDrag)->Arg(0)->Arg(1);

// What a facet model without shadowing (Basilisk's facet SRP and drag effectors) does every step: the SRP and
// flat-plate drag laws summed over every facet facing the direction, with their torques about the origin.
void BM_FacetSum(benchmark::State& state) {
  const size_t n = size_t(state.range(0));
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> a(0.01, 0.1);
  std::vector<Eigen::Vector3d> normal(n), centroid(n);
  std::vector<double> area(n);
  for (size_t i = 0; i < n; ++i) {
    normal[i] = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    centroid[i] = Eigen::Vector3d(g(rng), g(rng), g(rng));
    area[i] = a(rng);
  }
  Material mat;
  mat.specular = 0.1;
  mat.diffuse = 0.5;
  const physics::DragEnvironment env;  // flat plate
  const auto& dirs = random_directions();
  size_t k = 0;
  for (auto _ : state) {
    const Eigen::Vector3d& d = dirs[k++ & (kDirs - 1)];
    Eigen::Vector3d fs = Eigen::Vector3d::Zero(), ts = fs, fd = fs, td = fs;
    for (size_t i = 0; i < n; ++i) {
      const double c = normal[i].dot(d);
      if (c <= 0.0) continue;
      const Eigen::Vector3d f = physics::srp_facet(d, normal[i], c, area[i] * c, mat.specular, mat.diffuse);
      const Eigen::Vector3d q = physics::facet_drag(env, mat, normal[i], d, area[i]);
      fs += f;
      ts += centroid[i].cross(f);
      fd += q;
      td += centroid[i].cross(q);
    }
    benchmark::DoNotOptimize(fs);
    benchmark::DoNotOptimize(ts);
    benchmark::DoNotOptimize(fd);
    benchmark::DoNotOptimize(td);
  }
  state.counters["facets"] = double(n);
}
BENCHMARK(BM_FacetSum)->Arg(1000)->Arg(10000)->Arg(100000);

}  // namespace

int main(int argc, char** argv) {
  try {
    const bench::Options o = bench::parse_options(argc, argv);
    fs::create_directories(o.work);
    g_table_path = o.work / "lookup-1deg.exr";
    bench::write_synthetic_table(g_table_path, 1.0, Eigen::Vector3d(0.1, -0.2, 0.3));
    // --json FILE becomes Google Benchmark's own JSON output; other flags pass through (--benchmark_filter=...).
    std::vector<std::string> args = {argv[0]};
    for (const std::string& r : o.rest) args.push_back(r);
    // Google Benchmark writes the file as it goes: give it a temporary name, rename once complete.
    const fs::path tmp = o.json.empty() ? fs::path() : fs::path(o.json.string() + ".tmp");
    if (!o.json.empty()) {
      args.push_back("--benchmark_out=" + tmp.string());
      args.push_back("--benchmark_out_format=json");
    }
    if (!o.full) args.push_back("--benchmark_min_time=0.2");
    else args.push_back("--benchmark_repetitions=5");
    std::vector<char*> cargv;
    for (auto& s : args) cargv.push_back(s.data());
    int cargc = int(cargv.size());
    benchmark::Initialize(&cargc, cargv.data());
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    if (!o.json.empty()) fs::rename(tmp, o.json);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_lookup: " << e.what() << "\n";
    return 1;
  }
}
