// The attitude-table builder: grid and duplicated nodes, values against Solver::solve and the analytic facet law,
// byte-identical files for any thread count and across interruption + resume, checkpoint validation, and
// basis recombination against re-tracing.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <memory>
#include <set>

#include "geometry/geometry.hpp"
#include "builder/checkpoint.hpp"
#include "builder/progress.hpp"
#include "solver/solver.hpp"
#include "builder/build.hpp"
#include "tables/exr_io.hpp"
#include "tables/input_error.hpp"
#include "tables/table.hpp"
#include "tests/solver/build_test_models.hpp"

namespace facetray {
namespace {

namespace fs = std::filesystem;
using build_test::read_bytes;
using build_test::grid_of;
using build_test::TempDir;

// Coarse pixels keep every build here well under a second.
SolverSettings test_settings(const Geometry& g, bool basis = false) {
  SolverSettings s = settings_from_model(g.spec);
  s.pixel = 0.02;
  s.basis = basis;
  return s;
}

BuildOutcome build(const Geometry& g, const SolverSettings& s, const Grid& grid, const fs::path& out,
                   int threads = 2, bool resume = false) {
  BuildConfig cfg;
  cfg.grid = grid;
  cfg.output = out;
  cfg.threads = threads;
  cfg.resume = resume;
  return build_table(g, s, cfg);
}

uint32_t bits(float f) {
  uint32_t b;
  std::memcpy(&b, &f, 4);
  return b;
}

TEST(GridNodes, UniqueDirectionsAreExactlyTheDistinctGridDirections) {
  for (const Grid& grid : {grid_of(15, 15), grid_of(30, 10), grid_of(1, 1), grid_of(90, 180)}) {
    const GridNodes nodes(grid);
    // Truth: the set of distinct direction bit patterns Grid::direction gives over all nodes.
    std::set<std::array<uint64_t, 3>> distinct;
    for (int j = 0; j < grid.n_el(); ++j)
      for (int i = 0; i < grid.n_az(); ++i) {
        const Eigen::Vector3d d = grid.direction(i, j);
        std::array<uint64_t, 3> key;
        std::memcpy(key.data(), d.data(), 24);
        distinct.insert(key);
        // The node's unique direction is bit-for-bit its own direction.
        const Eigen::Vector3d u = nodes.direction(nodes.unique_of(i, j));
        EXPECT_EQ(std::memcmp(u.data(), d.data(), 24), 0) << i << "," << j;
      }
    EXPECT_EQ(nodes.unique_count(), distinct.size()) << grid.az_step_deg << " x " << grid.el_step_deg;
    size_t total = 0;
    for (size_t u = 0; u < nodes.unique_count(); ++u) total += nodes.multiplicity(u);
    EXPECT_EQ(total, grid.size());
  }
  // The 1 deg grid of the issue: 361 x 181 nodes.
  EXPECT_EQ(grid_of(1, 1).size(), 65341u);
}

class BoxTable : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("box");
    geometry_ = new Geometry(load_geometry(build_test::write_box_model(dir_->path)));
    settings_ = new SolverSettings(test_settings(*geometry_));
    build(*geometry_, *settings_, grid_of(15, 15), dir_->path / "box.exr");
    table_ = new TableData(read_exr(dir_->path / "box.exr"));
  }
  static void TearDownTestSuite() {
    delete table_;
    delete settings_;
    delete geometry_;
    delete dir_;
  }
  static TempDir* dir_;
  static Geometry* geometry_;
  static SolverSettings* settings_;
  static TableData* table_;
};
TempDir* BoxTable::dir_ = nullptr;
Geometry* BoxTable::geometry_ = nullptr;
SolverSettings* BoxTable::settings_ = nullptr;
TableData* BoxTable::table_ = nullptr;

TEST_F(BoxTable, GridChannelsAndMetadata) {
  const TableData& t = *table_;
  EXPECT_EQ(t.grid.n_az(), 25);
  EXPECT_EQ(t.grid.n_el(), 13);
  for (const auto& c : table_channels(geometry_->spec, false)) EXPECT_TRUE(t.has(c)) << c;
  EXPECT_TRUE(t.basis_materials().empty());
  EXPECT_EQ(t.reference_point, Eigen::Vector3d(0.1, -0.2, 0.3));
  EXPECT_EQ(t.metadata.at(meta::model_name), "box");
  EXPECT_EQ(t.metadata.at(meta::model_hash).size(), 16u);
  EXPECT_EQ(t.metadata.at(meta::drag_model), "flat_plate");
  const auto materials = nlohmann::json::parse(t.metadata.at(meta::materials));
  EXPECT_DOUBLE_EQ(materials.at("foil").at("specular").get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(materials.at("foil").at("diffuse").get<double>(), 0.2);
  const auto settings = nlohmann::json::parse(t.metadata.at(meta::solver_settings));
  EXPECT_DOUBLE_EQ(settings.at("pixel").get<double>(), 0.02);
  EXPECT_FALSE(settings.contains("parallel"));
}

TEST_F(BoxTable, PoleRowsAndAntimeridianColumnsAreIdentical) {
  const TableData& t = *table_;
  const int n_az = t.grid.n_az(), n_el = t.grid.n_el();
  for (const auto& c : t.channels) {
    const float* p = t.find(c);
    for (int i = 1; i < n_az; ++i) {
      EXPECT_EQ(bits(p[t.grid.index(i, 0)]), bits(p[t.grid.index(0, 0)])) << c << " south pole, az " << i;
      EXPECT_EQ(bits(p[t.grid.index(i, n_el - 1)]), bits(p[t.grid.index(0, n_el - 1)])) << c << " north, az " << i;
    }
    for (int j = 0; j < n_el; ++j)
      EXPECT_EQ(bits(p[t.grid.index(0, j)]), bits(p[t.grid.index(n_az - 1, j)])) << c << " el " << j;
  }
}

TEST_F(BoxTable, NodesHoldExactlyWhatSolverSolveGives) {
  SolverSettings s = *settings_;
  s.parallel = false;
  const Solver solver(*geometry_, s);
  const TableData& t = *table_;
  const auto channels = table_channels(geometry_->spec, false);
  std::vector<float> v(channels.size());
  for (int j = 0; j < t.grid.n_el(); ++j)
    for (int i = 0; i < t.grid.n_az(); ++i) {
      direction_values(solver.solve(t.grid.direction(i, j)), false, v.data());
      for (size_t c = 0; c < channels.size(); ++c)
        ASSERT_EQ(bits(t.find(channels[c])[t.grid.index(i, j)]), bits(v[c])) << channels[c] << " " << i << "," << j;
    }
}

// Independent of the solver: the classic facet law (Montenbruck & Gill 3.76) and the flat-plate drag law summed
// over the six faces of the convex box, each face's force acting at its centroid.
TEST_F(BoxTable, ConvexBoxMatchesTheAnalyticFacetSum) {
  const double rs = 0.3, rd = 0.2, cd = 2.2;
  const Eigen::Vector3d half(0.5, 1.0, 1.5), ref(0.1, -0.2, 0.3);
  const TableData& t = *table_;
  auto stored = [&](const std::vector<std::string>& names, size_t at) {
    return Eigen::Vector3d(t.find(names[0])[at], t.find(names[1])[at], t.find(names[2])[at]);
  };
  for (int j = 0; j < t.grid.n_el(); ++j)
    for (int i = 0; i < t.grid.n_az(); ++i) {
      const Eigen::Vector3d S = t.grid.direction(i, j);
      Eigen::Vector3d F = Eigen::Vector3d::Zero(), T = Eigen::Vector3d::Zero(), D = Eigen::Vector3d::Zero();
      double lit = 0.0;
      for (int axis = 0; axis < 3; ++axis)
        for (int sign : {-1, 1}) {
          Eigen::Vector3d n = Eigen::Vector3d::Zero();
          n[axis] = sign;
          const double area = 4.0 * half[(axis + 1) % 3] * half[(axis + 2) % 3];
          const double c = n.dot(S);
          if (c <= 0.0) continue;
          const Eigen::Vector3d f = -area * c * ((1.0 - rs) * S + (2.0 * rs * c + 2.0 / 3.0 * rd) * n);
          const Eigen::Vector3d centroid = sign * half[axis] * Eigen::Vector3d::Unit(axis);
          F += f;
          T += (centroid - ref).cross(f);
          D += -cd * area * c * S;
          lit += area * c;
        }
      const size_t at = t.grid.index(i, j);
      const double tol = 1e-6;
      EXPECT_LE((stored(channel::srp_force, at) - F).norm(), tol * F.norm()) << i << "," << j;
      EXPECT_LE((stored(channel::srp_torque, at) - T).norm(), tol * F.norm() * 2.0) << i << "," << j;
      EXPECT_LE((stored(channel::drag_force, at) - D).norm(), tol * D.norm()) << i << "," << j;
      EXPECT_NEAR(t.find(channel::lit_area)[at], lit, tol * lit) << i << "," << j;
    }
}

TEST_F(BoxTable, OneAndTwoThreadsGiveTheSameBytes) {
  const fs::path one = dir_->path / "one.exr", two = dir_->path / "box.exr";
  build(*geometry_, *settings_, grid_of(15, 15), one, 1);
  EXPECT_EQ(read_bytes(one), read_bytes(two));
}

TEST(TableBuilder, StoppedBuildResumesToTheSameBytes) {
  TempDir dir("resume");
  const Geometry g = load_geometry(build_test::write_plates_model(dir.path));
  const SolverSettings s = test_settings(g, true);
  const Grid grid = grid_of(10, 10);
  build(g, s, grid, dir / "whole.exr");

  std::atomic<bool> stop{false};
  BuildConfig cfg;
  cfg.grid = grid;
  cfg.output = dir / "part.exr";
  cfg.threads = 1;
  cfg.stop = &stop;
  cfg.progress_interval_s = 0.01;
  cfg.progress = [&](const BuildProgress& p) {
    if (p.done > 0) stop = true;  // as a Ctrl-C would, once some work is done
  };
  const BuildOutcome first = build_table(g, s, cfg);
  ASSERT_FALSE(first.complete);
  EXPECT_FALSE(fs::exists(cfg.output));
  ASSERT_TRUE(fs::exists(checkpoint_path(cfg.output)));
  EXPECT_GT(first.done, 0u);
  EXPECT_LT(first.done, grid.size());

  // Without resume the checkpoint is never silently overwritten.
  try {
    build(g, s, grid, cfg.output, 2, false);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--resume"), std::string::npos) << e.what();
  }

  const BuildOutcome second = build(g, s, grid, cfg.output, 2, true);
  ASSERT_TRUE(second.complete);
  EXPECT_EQ(second.resumed, first.done);
  EXPECT_EQ(second.solved, GridNodes(grid).unique_count() - first.solved);
  EXPECT_FALSE(fs::exists(checkpoint_path(cfg.output)));
  EXPECT_EQ(read_bytes(cfg.output), read_bytes(dir / "whole.exr"));
}

// A checkpoint left by a stopped build of the box (helper for the refusal tests).
fs::path stopped_box_build(const TempDir& dir, const Geometry& g, const SolverSettings& s, const Grid& grid) {
  std::atomic<bool> stop{true};  // stop at once: the checkpoint may hold no direction, but is a checkpoint
  BuildConfig cfg;
  cfg.grid = grid;
  cfg.output = dir / "box.exr";
  cfg.threads = 1;
  cfg.stop = &stop;
  EXPECT_FALSE(build_table(g, s, cfg).complete);
  return cfg.output;
}

std::string resume_error(const Geometry& g, const SolverSettings& s, const Grid& grid, const fs::path& out) {
  try {
    build(g, s, grid, out, 1, true);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TableBuilder, ResumeRefusesAChangedModelGridOrSettings) {
  TempDir dir("refuse");
  const Geometry g = load_geometry(build_test::write_box_model(dir.path));
  const SolverSettings s = test_settings(g);
  const Grid grid = grid_of(30, 30);
  const fs::path out = stopped_box_build(dir, g, s, grid);
  const fs::path ckpt = checkpoint_path(out);
  ASSERT_TRUE(fs::exists(ckpt));

  // The model file changes (a new coefficient): same name, same mesh, different bytes.
  const Geometry changed = load_geometry(build_test::write_box_model(dir.path, {0.5, 0.2, 2.2}));
  std::string e = resume_error(changed, s, grid, out);
  EXPECT_NE(e.find("different model"), std::string::npos) << e;
  EXPECT_NE(e.find(ckpt.string()), std::string::npos) << e;
  build_test::write_box_model(dir.path);  // back to the original file

  SolverSettings finer = s;
  finer.pixel = 0.01;
  e = resume_error(g, finer, grid, out);
  EXPECT_NE(e.find("solver settings differ"), std::string::npos) << e;
  e = resume_error(g, s, grid_of(30, 15), out);
  EXPECT_NE(e.find("different grid"), std::string::npos) << e;

  // Written by another facetray version (the same checkpoint, re-signed with another version string).
  {
    Checkpoint cp = read_checkpoint(ckpt);
    cp.header.facetray_version = "0.0.1-other";
    std::unique_ptr<std::atomic<uint8_t>[]> done(new std::atomic<uint8_t>[cp.done.size()]);
    for (size_t u = 0; u < cp.done.size(); ++u) done[u] = cp.done[u];
    write_checkpoint(ckpt, cp.header, done.get(), cp.values.data());
    e = resume_error(g, s, grid, out);
    EXPECT_NE(e.find("written by facetray 0.0.1-other"), std::string::npos) << e;
  }

  // A corrupted checkpoint is refused, not half-trusted.
  std::string bytes = read_bytes(ckpt);
  bytes[bytes.size() / 2] ^= 0x01;
  build_test::write_text(ckpt, bytes);
  e = resume_error(g, s, grid, out);
  EXPECT_NE(e.find("corrupted"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(out));
}

TEST(TableBuilder, ResumeWithoutACheckpointBuildsFromScratch) {
  TempDir dir("fresh");
  const Geometry g = load_geometry(build_test::write_box_model(dir.path));
  const BuildOutcome r = build(g, test_settings(g), grid_of(45, 45), dir / "t.exr", 2, true);
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.resumed, 0u);
  EXPECT_EQ(r.solved, GridNodes(grid_of(45, 45)).unique_count());
}

TEST(TableBuilder, BadGridAndOutputFolderAreInputErrors) {
  TempDir dir("bad");
  const Geometry g = load_geometry(build_test::write_box_model(dir.path));
  EXPECT_THROW(build(g, test_settings(g), grid_of(7, 10), dir / "t.exr"), InputError);
  EXPECT_THROW(build(g, test_settings(g), grid_of(10, 7), dir / "t.exr"), InputError);
  EXPECT_THROW(build(g, test_settings(g), grid_of(10, 10), dir / "no-such-folder" / "t.exr"), InputError);
}

TEST(Checkpoint, RoundTripsEveryBitAndOnlyDoneDirections) {
  TempDir dir("ckpt");
  CheckpointHeader h{{"0.1.0", "0123456789abcdef", "{\"pixel\":0.5}", 30.0, 15.0, 3, {"a", "b"}}};
  std::unique_ptr<std::atomic<uint8_t>[]> done(new std::atomic<uint8_t>[3]);
  done[0] = 1;
  done[1] = 0;
  done[2] = 1;
  const std::vector<float> values = {1.0f, -0.0f, 7.0f, 8.0f, std::nextafter(1.0f, 2.0f), 1e-38f};
  EXPECT_EQ(write_checkpoint(dir / "c", h, done.get(), values.data()), 2u);
  const Checkpoint cp = read_checkpoint(dir / "c");
  EXPECT_EQ(cp.header.model_hash, h.model_hash);
  EXPECT_EQ(cp.header.solver_settings, h.solver_settings);
  EXPECT_EQ(cp.header.channels, h.channels);
  EXPECT_EQ(cp.done, (std::vector<uint8_t>{1, 0, 1}));
  const std::vector<float> expected = {1.0f, -0.0f, 0.0f, 0.0f, std::nextafter(1.0f, 2.0f), 1e-38f};
  ASSERT_EQ(cp.values.size(), expected.size());
  for (size_t k = 0; k < expected.size(); ++k) EXPECT_EQ(bits(cp.values[k]), bits(expected[k])) << k;
  // Truncation is detected.
  const std::string bytes = read_bytes(dir / "c");
  build_test::write_text(dir / "c", bytes.substr(0, bytes.size() - 3));
  EXPECT_THROW(read_checkpoint(dir / "c"), InputError);
}

// The proof that the basis is right: a --basis table recombined for new coefficients equals a table
// re-traced with those coefficients, to float rounding. The plates shadow each other, so the ray-pass correction
// is part of what is recombined. e < 0: no re-emission; else every material re-emits in equilibrium with these
// emissivities, whose recoil -(2/3)(1 - rho_s - rho_d) a (f_own - f_other) n is linear in rho_s, rho_d too.
void check_recombination(const std::string& name, double e_cells, double e_kapton, double e_mli) {
  TempDir dir(name);
  const build_test::Optics cells{0.1, 0.2, 2.0, e_cells}, kapton{0.4, 0.3, 2.4, e_kapton}, mli{0.05, 0.6, 2.2, e_mli};
  const Geometry g = load_geometry(build_test::write_plates_model(dir.path, cells, kapton, mli));
  // A fixed pixel: a tolerance search would pick its pixel from each table's own forces, so the two tables
  // would not be traced with the same rays.
  auto fixed = [](const Geometry& geo, bool basis) {
    SolverSettings s = test_settings(geo, basis);
    s.tolerance = 0.0;
    return s;
  };
  build(g, fixed(g, true), grid_of(15, 15), dir / "basis.exr");
  const Table original = Table::load(dir / "basis.exr");
  EXPECT_EQ(original.basis_materials(), (std::vector<std::string>{"cells", "kapton", "mli"}));

  const build_test::Optics cells2{0.5, 0.1, 1.5, e_cells}, kapton2{0.0, 0.9, 3.0, e_kapton},
      mli2{0.7, 0.25, 2.6, e_mli};
  TempDir dir2(name + "-retraced");
  const Geometry g2 = load_geometry(build_test::write_plates_model(dir2.path, cells2, kapton2, mli2));
  build(g2, fixed(g2, false), grid_of(15, 15), dir2 / "retraced.exr");
  const TableData retraced = read_exr(dir2 / "retraced.exr");

  const Table recombined = original.recombined({{"cells", {cells2.specular, cells2.diffuse, cells2.drag_cd}},
                                                {"kapton", {kapton2.specular, kapton2.diffuse, kapton2.drag_cd}},
                                                {"mli", {mli2.specular, mli2.diffuse, mli2.drag_cd}}});
  const TableData& r = recombined.data();
  for (const auto* group : {&channel::srp_force, &channel::srp_torque, &channel::drag_force, &channel::drag_torque}) {
    double scale = 0.0, worst = 0.0, moved = 0.0;
    for (const auto& c : *group)
      for (size_t k = 0; k < r.grid.size(); ++k) {
        scale = std::max(scale, std::abs(double(retraced.find(c)[k])));
        worst = std::max(worst, std::abs(double(r.find(c)[k]) - double(retraced.find(c)[k])));
        moved = std::max(moved, std::abs(double(original.data().find(c)[k]) - double(retraced.find(c)[k])));
      }
    EXPECT_GT(scale, 0.0) << (*group)[0];
    EXPECT_LE(worst, 1e-6 * scale) << (*group)[0];
    EXPECT_GT(moved, 1e-2 * scale) << (*group)[0] << ": the new coefficients must change the table";
  }
}

TEST(TableBuilder, RecombinedBasisEqualsRetracedTable) { check_recombination("basis", -1, -1, -1); }

TEST(TableBuilder, RecombinedBasisWithThermalReemissionEqualsRetracedTable) {
  check_recombination("basis-thermal", 0.8, 0.5, 0.3);
}

TEST(Progress, LinesCountOnlyThisRunsDirectionsInTheRate) {
  BuildProgress p;
  p.total = 65341;
  p.resumed = 2000;
  p.done = 12000;
  p.elapsed_s = 10.0;  // 10000 fresh directions in 10 s: 1000 dir/s, 53341 left: 53 s
  EXPECT_EQ(progress_line(p), "build: 12000/65341 directions (18.4%), 1000 dir/s, ETA 53 s");
  p.done = p.resumed;
  EXPECT_EQ(progress_line(p), "build: 2000/65341 directions (3.1%), - dir/s, ETA -");
  EXPECT_EQ(format_duration(3725), "1 h 02 min");
  EXPECT_EQ(format_duration(125), "2 min 05 s");
}

}  // namespace
}  // namespace facetray
