// Dividing a table build (docs/cluster.md): tiles that cover every direction once and never straddle shards,
// longest-processing-time-first shards within Graham's bound, the cost model's closed form on a box, shard files
// that reject damage, and merged shards byte-identical to the one-process table on Aquarius, LRO and the sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <numeric>
#include <random>
#include <set>

#include "builder/build.hpp"
#include "builder/merge.hpp"
#include "builder/partition.hpp"
#include "builder/shard_file.hpp"
#include "tables/input_error.hpp"
#include "tables/table.hpp"
#include "tests/solver/build_test_models.hpp"
#include "tests/solver/real_models.hpp"

namespace facetray {
namespace {

namespace fs = std::filesystem;
using build_test::read_bytes;
using build_test::grid_of;
using build_test::TempDir;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(Tiling, EveryUniqueDirectionInExactlyOneTileOfAtMostFourByFourNodes) {
  for (const Grid& g : {grid_of(10, 10), grid_of(7.5, 15), grid_of(1, 1), grid_of(90, 90)}) {
    const GridNodes nodes(g);
    const Tiling tiling(nodes);
    std::vector<int> seen(nodes.unique_count(), 0);
    for (size_t t = 0; t < tiling.count(); ++t) {
      ASSERT_FALSE(tiling.nodes(t).empty());
      int i_min = 1 << 30, i_max = -1, j_min = 1 << 30, j_max = -1;
      for (size_t u : tiling.nodes(t)) {
        ++seen[u];
        int i, j;
        nodes.node_of(u, i, j);
        i_min = std::min(i_min, i), i_max = std::max(i_max, i), j_min = std::min(j_min, j), j_max = std::max(j_max, j);
      }
      if (t == 0) continue;  // the poles
      EXPECT_LT(i_max - i_min, kTileSide);
      EXPECT_LT(j_max - j_min, kTileSide);
    }
    for (size_t u = 0; u < seen.size(); ++u) ASSERT_EQ(seen[u], 1) << "direction " << u;
  }
}

// Graham (1969): list scheduling onto the least-loaded shard never exceeds the mean load by more than the
// largest job. Checked on Aquarius's own expected costs, and each shard is a union of whole tiles.
TEST(Shards, LongestFirstStaysWithinGrahamsBoundOnAquarius) {
  const Geometry g = fixtures::real_mesh("aquarius");
  const Solver solver(g, settings_from_model(g.spec));
  const GridNodes nodes(grid_of(5, 5));
  const Tiling tiling(nodes);
  const std::vector<uint64_t> cost =
      tile_costs(tiling, [&](size_t u) { return solver.expected_cost(nodes.direction(u)); });
  const double total = std::accumulate(cost.begin(), cost.end(), 0.0);
  const double largest = double(*std::max_element(cost.begin(), cost.end()));
  EXPECT_GT(largest, 2.0 * double(*std::min_element(cost.begin(), cost.end()))) << "costs should vary on Aquarius";
  for (uint32_t n : {1u, 2u, 3u, 8u, 64u}) {
    const std::vector<uint32_t> shard_of = assign_shards(cost, n);
    std::vector<double> load(n, 0.0);
    for (size_t t = 0; t < cost.size(); ++t) load[shard_of[t]] += double(cost[t]);
    EXPECT_LE(*std::max_element(load.begin(), load.end()), total / n + largest) << n << " shards";
    std::vector<int> owner(nodes.unique_count(), -1);
    for (uint32_t k = 0; k < n; ++k)
      for (size_t u : shard_nodes(tiling, shard_of, k)) {
        ASSERT_EQ(owner[u], -1) << "direction " << u << " in two shards";
        owner[u] = int(k);
      }
    EXPECT_EQ(std::count(owner.begin(), owner.end(), -1), 0) << n << " shards leave gaps";
    for (size_t t = 0; t < tiling.count(); ++t)
      for (size_t u : tiling.nodes(t)) ASSERT_EQ(owner[u], int(shard_of[t])) << "a tile straddles shards";
  }
}

// The cost model is the exposed area facing dir: on a box, sum_i A_i max(0, n_i . d) (exact; the box's normals
// are axis-aligned, one cube-map bin each).
TEST(Shards, ExpectedCostIsTheBoxsFacingArea) {
  TempDir dir("cost-box");
  const Geometry g = load_geometry(build_test::write_box_model(dir.path));  // half sizes 0.5, 1, 1.5
  const Solver solver(g, settings_from_model(g.spec));
  const Eigen::Vector3d d = Eigen::Vector3d(1, -2, 2) / 3.0;
  EXPECT_NEAR(solver.expected_cost(d), 6.0 / 3 + 3.0 * 2 / 3 + 2.0 * 2 / 3, 1e-12);
  EXPECT_NEAR(solver.expected_cost(Eigen::Vector3d(0, 0, -5)), 2.0, 1e-12);
}

TEST(Shards, ShardSpecParsesKOfNAndRefusesTheRest) {
  const ShardSpec s = parse_shard("2/5");
  EXPECT_EQ(s.index, 2u);
  EXPECT_EQ(s.count, 5u);
  for (const char* bad : {"5/5", "1", "a/3", "1/0", "-1/3", "1/3x", "/3", "1/"})
    EXPECT_TRUE(contains(error_of([&] { parse_shard(bad); }), "--shard " + std::string(bad))) << bad;
}

Shard small_shard() {
  Shard s;
  s.header = ShardHeader{{"0.1.0", "0123456789abcdef", "{}", 30, 30, 62, {"a", "b"}}, {{"k", "v"}},
                         Eigen::Vector3d(0.1, 0.2, 0.3), 1, 3, kPartitionRecipe};
  s.nodes = {3, 7, 61};
  s.values = {1, 2, 3, 4, 5, 6};
  return s;
}

TEST(ShardFile, RoundTripsAndRejectsDamage) {
  TempDir dir("shard-file");
  const fs::path p = dir / "s.shard";
  const Shard s = small_shard();
  write_shard(p, s);
  const Shard r = read_shard(p);
  EXPECT_EQ(r.nodes, s.nodes);
  EXPECT_EQ(r.values, s.values);
  EXPECT_EQ(r.header.metadata, s.header.metadata);
  EXPECT_EQ(r.header.reference_point, s.header.reference_point);
  EXPECT_EQ(r.header.index, 1u);
  EXPECT_EQ(r.header.count, 3u);

  const std::string bytes = read_bytes(p);
  build_test::write_text(dir / "short", bytes.substr(0, bytes.size() - 9));
  EXPECT_TRUE(contains(error_of([&] { read_shard(dir / "short"); }), "truncated or corrupted"));
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x40;
  build_test::write_text(dir / "flipped", flipped);
  EXPECT_TRUE(contains(error_of([&] { read_shard(dir / "flipped"); }), "truncated or corrupted"));
  build_test::write_text(dir / "other", "not a shard at all");
  EXPECT_TRUE(contains(error_of([&] { read_shard(dir / "other"); }), "not a facetray shard file"));
  // A table reader names what the file is and what to do.
  EXPECT_TRUE(contains(error_of([&] { Table::load(p); }), "facetray merge"));
}

SolverSettings coarse(const Geometry& g) {
  SolverSettings s = settings_from_model(g.spec);
  s.tolerance = 0.0;
  s.pixel = 0.0;  // R/128, depth 2: a fixed pixel, quick
  return s;
}

BuildOutcome build(const Geometry& g, const SolverSettings& s, const Grid& grid, const fs::path& out,
                   ShardSpec shard = {}, int threads = 2, bool resume = false,
                   const std::atomic<bool>* stop = nullptr) {
  BuildConfig cfg;
  cfg.grid = grid;
  cfg.output = out;
  cfg.shard = shard;
  cfg.threads = threads;
  cfg.resume = resume;
  cfg.stop = stop;
  return build_table(g, s, cfg);
}

// The contract: merged shards are the one-process table, byte for byte, for any shard count and thread count.
TEST(Merge, ThreeShardsGiveTheOneProcessTableOnEveryRealModel) {
  for (const char* name : fixtures::kRealModels) {
    TempDir dir(std::string("merge-") + name);
    const Geometry g = fixtures::real_mesh(name);
    const SolverSettings s = coarse(g);
    const Grid grid = grid_of(30, 30);
    ASSERT_TRUE(build(g, s, grid, dir / "one.exr").complete);
    std::vector<fs::path> parts;
    size_t nodes = 0;
    for (uint32_t k = 0; k < 3; ++k) {
      parts.push_back(dir / ("part-" + std::to_string(k) + ".exr"));
      const BuildOutcome o = build(g, s, grid, parts.back(), {k, 3}, int(k % 2) + 1);
      ASSERT_TRUE(o.complete);
      EXPECT_GT(o.solved, 0u) << name << " shard " << k << " is empty";
      nodes += read_shard(parts.back()).nodes.size();
    }
    EXPECT_EQ(nodes, GridNodes(grid).unique_count());
    std::reverse(parts.begin(), parts.end());  // any order
    const MergeOutcome m = merge_shards(parts, dir / "merged.exr");
    EXPECT_EQ(m.shards, 3u);
    EXPECT_TRUE(read_bytes(dir / "merged.exr") == read_bytes(dir / "one.exr")) << name;
    // One shard of one is the table too.
    ASSERT_TRUE(build(g, s, grid, dir / "all.shard", {0, 1}).complete);
    merge_shards({dir / "all.shard"}, dir / "merged1.exr");
    EXPECT_TRUE(read_bytes(dir / "merged1.exr") == read_bytes(dir / "one.exr")) << name;
  }
}

// Reflections followed on: the diffuse samples are seeded per grid node and cell, never per thread, so the
// contract holds for them too (docs/physics.md, "Error bars").
TEST(Merge, ReflectionTablesAreTheSameBytesForAnyShardAndThreadCount) {
  for (const char* name : {"lro", "sample"}) {
    TempDir dir(std::string("merge-bounces-") + name);
    const Geometry g = fixtures::real_mesh(name);
    SolverSettings s = coarse(g);
    s.pixel = 0.5 * g.bbox().diagonal().norm() / 64.0;  // coarse: the chains multiply each ray's cost
    s.bounces = 2;
    s.diffuse_samples = 4;
    const Grid grid = grid_of(30, 30);
    ASSERT_TRUE(build(g, s, grid, dir / "one.exr", {}, 1).complete);
    ASSERT_TRUE(build(g, s, grid, dir / "two.exr", {}, 2).complete);
    EXPECT_TRUE(read_bytes(dir / "two.exr") == read_bytes(dir / "one.exr")) << name;
    std::vector<fs::path> parts;
    for (uint32_t k = 0; k < 3; ++k) {
      parts.push_back(dir / ("part-" + std::to_string(k) + ".exr"));
      ASSERT_TRUE(build(g, s, grid, parts.back(), {k, 3}, int(k % 2) + 1).complete);
    }
    merge_shards(parts, dir / "merged.exr");
    EXPECT_TRUE(read_bytes(dir / "merged.exr") == read_bytes(dir / "one.exr")) << name;
    // The chains did something: the table differs from the classic law's.
    s.bounces = 0;
    ASSERT_TRUE(build(g, s, grid, dir / "classic.exr", {}, 2).complete);
    EXPECT_FALSE(read_bytes(dir / "classic.exr") == read_bytes(dir / "one.exr")) << name;
  }
}

class MergeRefusals : public ::testing::Test {
 protected:
  void SetUp() override {
    g_ = std::make_unique<Geometry>(load_geometry(build_test::write_box_model(dir_.path)));
    s_ = coarse(*g_);
    for (uint32_t k = 0; k < 3; ++k) {
      parts_.push_back(dir_ / ("p" + std::to_string(k)));
      ASSERT_TRUE(build(*g_, s_, grid_of(30, 30), parts_.back(), {k, 3}).complete);
    }
  }
  std::string merge(const std::vector<fs::path>& files) {
    const std::string e = error_of([&] { merge_shards(files, dir_ / "out.exr"); });
    EXPECT_FALSE(fs::exists(dir_ / "out.exr")) << "a refused merge must write nothing";
    return e;
  }
  TempDir dir_{"merge-refusals"};
  std::unique_ptr<Geometry> g_;
  SolverSettings s_;
  std::vector<fs::path> parts_;
};

TEST_F(MergeRefusals, MissingRepeatedTruncatedAndForeignShards) {
  std::string e = merge({parts_[0], parts_[2]});
  EXPECT_TRUE(contains(e, "2 of 3 shards given; missing shard 1/3")) << e;
  e = merge({parts_[0], parts_[1], parts_[1], parts_[2]});
  EXPECT_TRUE(contains(e, parts_[1].string() + ": repeats shard 1/3")) << e;

  const std::string bytes = read_bytes(parts_[2]);
  build_test::write_text(dir_ / "cut", bytes.substr(0, bytes.size() / 2));
  e = merge({parts_[0], parts_[1], dir_ / "cut"});
  EXPECT_TRUE(contains(e, (dir_ / "cut").string() + ": shard file is truncated")) << e;

  // Another model (other optics), other settings, another shard count.
  TempDir other("merge-other");
  const Geometry g2 = load_geometry(build_test::write_box_model(other.path, {0.6, 0.1, 2.2}));
  ASSERT_TRUE(build(g2, coarse(g2), grid_of(30, 30), other / "m1", {1, 3}).complete);
  e = merge({parts_[0], other / "m1", parts_[2]});
  EXPECT_TRUE(contains(e, (other / "m1").string() + ": is of a different model")) << e;
  SolverSettings finer = s_;
  finer.pixel = 0.05;
  ASSERT_TRUE(build(*g_, finer, grid_of(30, 30), other / "s1", {1, 3}).complete);
  e = merge({parts_[0], other / "s1", parts_[2]});
  EXPECT_TRUE(contains(e, "different solver settings")) << e;
  ASSERT_TRUE(build(*g_, s_, grid_of(30, 30), other / "n1", {1, 4}).complete);
  e = merge({parts_[0], other / "n1", parts_[2]});
  EXPECT_TRUE(contains(e, "is one of 4 shards, not of 3")) << e;
}

// A crafted shard whose nodes overlap another's, or leave one out, is refused (never a table with holes).
TEST_F(MergeRefusals, OverlapsAndGapsAreRefused) {
  Shard s1 = read_shard(parts_[1]);
  Shard s2 = read_shard(parts_[2]);
  Shard gap = s2;
  gap.nodes.pop_back();
  gap.values.resize(gap.values.size() - gap.header.channels.size());
  write_shard(dir_ / "gap", gap);
  std::string e = merge({parts_[0], parts_[1], dir_ / "gap"});
  EXPECT_TRUE(contains(e, "leave gaps")) << e;
  Shard overlap = s2;
  overlap.nodes.back() = s1.nodes.front();
  std::sort(overlap.nodes.begin(), overlap.nodes.end());
  write_shard(dir_ / "overlap", overlap);
  e = merge({parts_[0], parts_[1], dir_ / "overlap"});
  EXPECT_TRUE(contains(e, "the shards overlap")) << e;
}

// A stopped shard resumes from its own checkpoint to the same bytes; another shard's checkpoint is refused.
TEST(ShardBuild, StoppedShardResumesToTheSameBytesAndRefusesAnotherShardsCheckpoint) {
  TempDir dir("shard-resume");
  const Geometry g = load_geometry(build_test::write_box_model(dir.path));
  SolverSettings s = coarse(g);
  s.pixel = 0.03;
  const Grid grid = grid_of(6, 6);
  ASSERT_TRUE(build(g, s, grid, dir / "whole", {1, 3}).complete);
  std::atomic<bool> stop{false};
  BuildConfig cfg;
  cfg.grid = grid;
  cfg.output = dir / "part";
  cfg.shard = {1, 3};
  cfg.threads = 1;
  cfg.stop = &stop;
  cfg.progress_interval_s = 0.01;
  cfg.progress = [&](const BuildProgress& p) {
    if (p.done > 0) stop = true;  // as a Ctrl-C would, once some work is done
  };
  BuildOutcome o = build_table(g, s, cfg);
  ASSERT_FALSE(o.complete);
  EXPECT_GT(o.done, 0u);
  EXPECT_LT(o.done, o.total);
  EXPECT_FALSE(fs::exists(cfg.output));
  ASSERT_TRUE(fs::exists(checkpoint_path(cfg.output)));
  EXPECT_TRUE(contains(error_of([&] { build(g, s, grid, dir / "part", {2, 3}, 1, true); }),
                       "another part of the table"));
  const BuildOutcome r = build(g, s, grid, dir / "part", {1, 3}, 2, true);
  ASSERT_TRUE(r.complete);
  EXPECT_EQ(r.resumed, o.done);
  EXPECT_TRUE(read_bytes(dir / "part") == read_bytes(dir / "whole"));
}

}  // namespace
}  // namespace facetray
