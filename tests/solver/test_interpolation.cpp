// Table interpolation against direct solves for the sample spacecraft (issue: "interpolation at random
// directions against direct solve, at 1 and 2 deg; goal <= 0.5 % of max|F| at 1 deg").
//
// A full 1 deg build takes minutes, so the table here holds exactly the nodes the random directions
// interpolate from, each solved as the builder solves it (GridNodes' unique direction, the model's own
// settings, direction_values' floats), and zeros elsewhere. What is measured is the runtime Table's bilinear
// interpolation of solver values, which is what a user of a full table gets at those directions.
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>

#include "geometry/geometry.hpp"
#include "samples/sample.hpp"
#include "solver/solver.hpp"
#include "solver/table_builder.hpp"
#include "tables/table.hpp"
#include "build_test_models.hpp"

using namespace facetray;
using Eigen::Vector3d;

namespace {

struct Errors {
  double srp_max = 0, srp_rms = 0, drag_max = 0, drag_rms = 0, srp_t_max = 0, drag_t_max = 0;
};

// Uniform random directions on the sphere (fixed seed: the same directions every run).
std::vector<Vector3d> random_directions(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::vector<Vector3d> d(n);
  for (auto& v : d) v = Vector3d(g(rng), g(rng), g(rng)).normalized();
  return d;
}

Errors interpolation_errors(const Geometry& geo, const Solver& solver, double step, const std::vector<Vector3d>& dirs) {
  const Grid grid{step, step};
  const GridNodes nodes(grid);
  const int n_az = grid.n_az(), n_el = grid.n_el();
  // Every node a bilinear cell around each direction uses; a pole row is one direction, so take all of it.
  std::set<std::pair<int, int>> needed;
  for (const Vector3d& d : dirs) {
    const double az = std::atan2(d.y(), d.x()) * 180.0 / M_PI, el = std::asin(std::clamp(d.z(), -1.0, 1.0)) * 180.0 / M_PI;
    const int i0 = std::clamp(int(std::floor((az + 180.0) / step)), 0, n_az - 2);
    const int j0 = std::clamp(int(std::floor((el + 90.0) / step)), 0, n_el - 2);
    for (int j = j0; j <= j0 + 1; ++j) {
      if (j == 0 || j == n_el - 1) {
        for (int i = 0; i < n_az; ++i) needed.insert({i, j});
        continue;
      }
      for (int i = i0; i <= i0 + 1; ++i) needed.insert({i, j});
    }
  }
  std::vector<size_t> unique;
  for (auto [i, j] : needed) unique.push_back(nodes.unique_of(i, j));
  std::sort(unique.begin(), unique.end());
  unique.erase(std::unique(unique.begin(), unique.end()), unique.end());

  const std::vector<std::string> channels = table_channels(geo.spec, false);
  const size_t nc = channels.size();
  std::vector<std::vector<float>> solved(unique.size(), std::vector<float>(nc));
  tbb::parallel_for(size_t(0), unique.size(), [&](size_t k) {
    direction_values(solver.solve(nodes.direction(unique[k])), false, solved[k].data());
  });
  TableData data;
  data.grid = grid;
  data.channels = channels;
  data.values.assign(nc * grid.size(), 0.0f);
  data.reference_point = geo.spec.reference_point;
  for (auto [i, j] : needed) {
    const size_t k = size_t(std::lower_bound(unique.begin(), unique.end(), nodes.unique_of(i, j)) - unique.begin());
    for (size_t c = 0; c < nc; ++c) data.values[c * grid.size() + grid.index(i, j)] = solved[k][c];
  }
  const Table table(std::move(data));

  std::vector<DirectionResult> direct(dirs.size());
  tbb::parallel_for(size_t(0), dirs.size(), [&](size_t k) { direct[k] = solver.solve(dirs[k]); });
  // max|F| and max|T| over the sphere, taken from every solved direction (random ones here, nodes below).
  double fs = 0, fd = 0, ts = 0, td = 0;
  for (const auto& r : direct) {
    fs = std::max(fs, r.srp.force.norm());
    fd = std::max(fd, r.drag.force.norm());
    ts = std::max(ts, r.srp.torque.norm());
    td = std::max(td, r.drag.torque.norm());
  }
  // Channel positions by name (table_channels' order is the builder's business; these are required channels).
  auto at = [&](const std::string& name) {
    return size_t(std::find(channels.begin(), channels.end(), name) - channels.begin());
  };
  const size_t sf = at(channel::srp_force[0]), df = at(channel::drag_force[0]);
  const size_t st = at(channel::srp_torque[0]), dt = at(channel::drag_torque[0]);
  for (const auto& v : solved) {
    fs = std::max(fs, Vector3d(v[sf], v[sf + 1], v[sf + 2]).norm());
    fd = std::max(fd, Vector3d(v[df], v[df + 1], v[df + 2]).norm());
    ts = std::max(ts, Vector3d(v[st], v[st + 1], v[st + 2]).norm());
    td = std::max(td, Vector3d(v[dt], v[dt + 1], v[dt + 2]).norm());
  }
  Errors e;
  for (size_t k = 0; k < dirs.size(); ++k) {
    const Wrench s = table.srp(dirs[k]), d = table.drag(dirs[k]);
    const double es = (s.force - direct[k].srp.force).norm() / fs, ed = (d.force - direct[k].drag.force).norm() / fd;
    e.srp_max = std::max(e.srp_max, es);
    e.drag_max = std::max(e.drag_max, ed);
    e.srp_rms += es * es;
    e.drag_rms += ed * ed;
    e.srp_t_max = std::max(e.srp_t_max, (s.torque - direct[k].srp.torque).norm() / ts);
    e.drag_t_max = std::max(e.drag_t_max, (d.torque - direct[k].drag.torque).norm() / td);
  }
  e.srp_rms = std::sqrt(e.srp_rms / double(dirs.size()));
  e.drag_rms = std::sqrt(e.drag_rms / double(dirs.size()));
  std::printf("step %.0f deg, %zu directions, %zu solved nodes: SRP force max %.3f %% RMS %.3f %%, drag force max "
              "%.3f %% RMS %.3f %% (of max|F|); torque max SRP %.3f %% drag %.3f %% (of max|T|)\n",
              step, dirs.size(), unique.size(), 100 * e.srp_max, 100 * e.srp_rms, 100 * e.drag_max,
              100 * e.drag_rms, 100 * e.srp_t_max, 100 * e.drag_t_max);
  return e;
}

}  // namespace

TEST(Interpolation, SampleSpacecraftTablesAgreeWithDirectSolves) {
  build_test::TempDir dir("interp");
  const Geometry geo = load_geometry(write_sample(dir.path, SampleOptions{}, false));  // as `facetray sample`
  const Solver solver(geo, settings_from_model(geo.spec));
  const std::vector<Vector3d> dirs = random_directions(300, 20261214);
  const Errors e1 = interpolation_errors(geo, solver, 1.0, dirs);
  const Errors e2 = interpolation_errors(geo, solver, 2.0, dirs);
  // The goal at 1 deg; bilinear error is O(h^2), so 2 deg may be up to 4x that.
  EXPECT_LE(e1.srp_max, 5e-3);
  EXPECT_LE(e1.drag_max, 5e-3);
  EXPECT_LE(e2.srp_max, 2e-2);
  EXPECT_LE(e2.drag_max, 2e-2);
  // The table must actually be interpolating the solver: its RMS error is far below the force scale.
  EXPECT_LE(e1.srp_rms, 1e-3);
  EXPECT_LE(e1.drag_rms, 1e-3);
}
