// The query fast path (tables/grid_lookup.hpp, fast_atan2.hpp, cell_sums.hpp) against independent evaluations:
// fast_atan2 against std::atan2; tables whose channels are bilinear in (az, el) must be reproduced exactly, with
// the angles from std::atan2 / std::hypot; the pre-record planar algorithm (std::atan2, division, one plane per
// channel) on a smooth table. And its variants against each other: SIMD against plain cell, AVX against SSE2 sums,
// srp_drag and the batches against the separate queries.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <thread>

#include "tables/analytic_tables.hpp"
#include "tables/fast_atan2.hpp"
#include "tables/table.hpp"

using namespace facetray;

namespace {

constexpr double kDeg = 180.0 / M_PI;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Isotropic directions with lengths from 1e-3 to 1e3: queries must not depend on |dir|.
std::vector<Eigen::Vector3d> random_directions(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> decade(-3, 3);
  std::vector<Eigen::Vector3d> out(n);
  for (auto& d : out) {
    do d = Eigen::Vector3d(g(rng), g(rng), g(rng));
    while (d.norm() < 1e-3);
    d *= std::pow(10.0, decade(rng)) / d.norm();
  }
  return out;
}

// Directions where the angle conversion has special cases: axes, signed zeros (az = +-180 and the poles), the
// 45 deg and tan(pi/8) switch points of fast_atan2, and magnitudes that over- or underflow x^2 + y^2.
std::vector<Eigen::Vector3d> special_directions() {
  std::vector<Eigen::Vector3d> d;
  for (double x : {-1.0, -0.0, 0.0, 1.0})
    for (double y : {-1.0, -0.0, 0.0, 1.0})
      for (double z : {-1.0, -0.0, 0.0, 1.0})
        if (std::abs(x) + std::abs(y) + std::abs(z) > 0) d.emplace_back(x, y, z);
  const double t8 = std::tan(M_PI / 8);
  for (double s : {1.0, 1e-200, 1e-310, 1e200, 1e307})
    for (const Eigen::Vector3d& v : {Eigen::Vector3d(1, t8, 0.3), Eigen::Vector3d(-t8, 1, -0.2),
                                     Eigen::Vector3d(0.7, 0.7, 0.1), Eigen::Vector3d(-1, 1e-9, 0.5),
                                     Eigen::Vector3d(1e-12, -1e-12, 1), Eigen::Vector3d(-1, -0.0, 0.25)})
      d.push_back(s * v);
  return d;
}

// The azimuth and elevation (degrees) of the conventions: atan2(y, x) and atan2(z, hypot(x, y)), from libm.
void reference_angles(const Eigen::Vector3d& d, double& az, double& el) {
  az = std::atan2(d.y(), d.x()) * kDeg;
  el = std::atan2(d.z(), std::hypot(d.x(), d.y())) * kDeg;
}

// Channel k = a + b az + c el + e az el (degrees): bilinear in (az, el), so bilinear interpolation in (az, el) is
// exact on every cell. Coefficients are multiples of 1/4 and the grid angles whole degrees, so every node value
// is an exact float.
struct BilinearField {
  double a, b, c, e;
  double operator()(double az, double el) const { return a + b * az + c * el + e * az * el; }
  // max |df| per radian of angle error over the sphere (|az| <= 180, |el| <= 90).
  double slope() const { return (std::abs(b) + std::abs(e) * 90 + std::abs(c) + std::abs(e) * 180) * kDeg; }
};

BilinearField field(int k) {
  return {0.25 * k - 1.0, 0.5 - 0.25 * (k % 3), 0.75 - 0.25 * (k % 4), 0.25 * (k % 2 ? 1 : -1)};
}

TableData bilinear_table(double az_step, double el_step) {
  TableData t;
  t.grid = {az_step, el_step};
  const auto names = channel::required();
  for (size_t k = 0; k < names.size(); ++k) {
    float* p = t.add_channel(names[k]);
    for (int j = 0; j < t.grid.n_el(); ++j)
      for (int i = 0; i < t.grid.n_az(); ++i)
        p[t.grid.index(i, j)] = static_cast<float>(field(int(k))(t.grid.az_deg(i), t.grid.el_deg(j)));
  }
  return t;
}

// The 13 required channels of a query in channel::required() order.
std::vector<double> all_channels(const SrpDrag& r) {
  std::vector<double> v;
  for (const Wrench* w : {&r.srp, &r.drag})
    for (const Eigen::Vector3d* x : {&w->force, &w->torque}) v.insert(v.end(), {x->x(), x->y(), x->z()});
  v.push_back(r.lit_area);
  return v;
}

// Bilinear interpolation as it was before the node records: libm angles, division by the step, plane per channel.
double planar_bilinear(const TableData& t, const std::string& name, const Eigen::Vector3d& d) {
  double az, el;
  reference_angles(d, az, el);
  const Grid& g = t.grid;
  auto locate = [](double x, int n, int& i, double& f) {
    i = std::clamp(static_cast<int>(std::floor(x)), 0, n - 2);
    f = std::clamp(x - i, 0.0, 1.0);
  };
  int i, j;
  double fx, fy;
  locate((az + 180.0) / g.az_step_deg, g.n_az(), i, fx);
  locate((el + 90.0) / g.el_step_deg, g.n_el(), j, fy);
  const float* p = t.find(name);
  return (1 - fx) * (1 - fy) * p[g.index(i, j)] + fx * (1 - fy) * p[g.index(i + 1, j)] +
         (1 - fx) * fy * p[g.index(i, j + 1)] + fx * fy * p[g.index(i + 1, j + 1)];
}

}  // namespace

TEST(FastAtan2, WithinStatedBoundOfStdAtan2) {
  // The bound documented in tables/fast_atan2.hpp and docs/runtime.md.
  constexpr double kBound = 1e-15;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> decade(-300, 300);
  const double t8 = std::tan(M_PI / 8);
  double worst = 0;
  for (int k = 0; k < 2000000; ++k) {
    double y = g(rng), x = g(rng);
    switch (k % 5) {
      case 1: y *= std::pow(10.0, decade(rng)), x *= std::pow(10.0, decade(rng)); break;  // any ratio, any scale
      case 2: x = y * (1 + 1e-9 * g(rng)); break;                                          // near 45 deg
      case 3: x = y / (t8 * (1 + 1e-12 * g(rng))); break;                                  // the tan(pi/8) switch
      case 4: y *= 1e-12; break;                                                           // near the x axis
    }
    worst = std::max(worst, std::abs(fast_atan2(y, x) - std::atan2(y, x)));
  }
  EXPECT_LE(worst, kBound);
  // The two-lane version (what queries use) equals the scalar one bit for bit, including the cases above.
  std::mt19937_64 rng2(7);
  for (int k = 0; k < 200000; ++k) {
    double y[2], x[2], r[2];
    for (int l = 0; l < 2; ++l) {
      y[l] = g(rng2) * std::pow(10.0, decade(rng2) / 10), x[l] = g(rng2);
      if (k % 7 == 1) x[l] = (k % 2 ? -0.0 : 0.0), y[l] = (k % 3 ? 0.0 : -0.0);
      if (k % 7 == 2) x[l] = y[l] * (k % 2 ? -1 : 1);
    }
    fast_atan2_pair(y[0], x[0], y[1], x[1], r[0], r[1]);
    for (int l = 0; l < 2; ++l) {
      const double s = fast_atan2(y[l], x[l]);
      ASSERT_EQ(std::memcmp(&r[l], &s, sizeof s), 0) << y[l] << " " << x[l];
    }
  }
  // Signed zeros and axes exactly as std::atan2 (the +-180 seam and the poles depend on them).
  for (double y : {0.0, -0.0, 1.0, -1.0, 5e-324, -5e-324})
    for (double x : {0.0, -0.0, 1.0, -1.0, 5e-324, -5e-324}) {
      EXPECT_NEAR(fast_atan2(y, x), std::atan2(y, x), kBound) << y << " " << x;
      EXPECT_EQ(std::signbit(fast_atan2(y, x)), std::signbit(std::atan2(y, x))) << y << " " << x;
    }
}

#if FACETRAY_AVX_DISPATCH
// Four lanes of the AVX version for the given inputs (compiled for AVX whatever the build's baseline).
[[gnu::target("avx")]] void fast_atan2_four(const double* y, const double* x, double* r) {
  _mm256_storeu_pd(r, fast_atan2(_mm256_loadu_pd(y), _mm256_loadu_pd(x)));
}

TEST(FastAtan2, FourLaneVersionEqualsScalarToTheBit) {
  if (!__builtin_cpu_supports("avx")) GTEST_SKIP() << "CPU without AVX";
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> decade(-300, 300);
  const double t8 = std::tan(M_PI / 8);
  for (int k = 0; k < 200000; ++k) {
    double y[4], x[4], r[4];
    for (int l = 0; l < 4; ++l) {
      y[l] = g(rng) * std::pow(10.0, decade(rng) / 10), x[l] = g(rng);
      switch ((k + l) % 6) {
        case 1: x[l] = (k % 2 ? -0.0 : 0.0), y[l] = (l % 2 ? 0.0 : -0.0); break;  // signed zeros
        case 2: x[l] = y[l] * (l % 2 ? -1 : 1); break;                            // 45 deg
        case 3: x[l] = y[l] / (t8 * (1 + 1e-15 * g(rng))); break;                 // the tan(pi/8) switch
        case 4: y[l] = 5e-324 * (l % 2 ? -1 : 1); break;                          // subnormal
      }
    }
    fast_atan2_four(y, x, r);
    for (int l = 0; l < 4; ++l) {
      const double s = fast_atan2(y[l], x[l]);
      ASSERT_EQ(std::memcmp(&r[l], &s, sizeof s), 0) << y[l] << " " << x[l];
    }
  }
}
#endif

TEST(TableLookup, BatchBlocksEqualSingleQueriesAndTheField) {
  // Batches run four directions a lane each (AVX) and fall back to one at a time for a block holding a degenerate
  // direction and for the last n % 4: every length, and a degenerate direction at every position, must give the
  // single queries' numbers, NaN only in the degenerate rows, and the bilinear field (exact on this table).
  const Table t(bilinear_table(7.5, 6.0));
  const auto pool = random_directions(40, 77);
  for (size_t n = 0; n <= 37; ++n)
    for (size_t bad = 0; bad <= n; ++bad) {  // bad == n: none
      std::vector<Eigen::Vector3d> dirs(pool.begin(), pool.begin() + n);
      if (bad < n) dirs[bad] = bad % 2 ? Eigen::Vector3d(kNaN, 0, 1) : Eigen::Vector3d::Zero();
      std::vector<double> in;
      for (const auto& d : dirs) in.insert(in.end(), {d.x(), d.y(), d.z()});
      std::vector<double> o(13 * n + 1), s(12 * n + 1);
      t.srp_drag_batch(in.data(), n, &o[0], &o[3 * n], &o[6 * n], &o[9 * n], &o[12 * n]);
      t.srp_batch(in.data(), n, &s[0], &s[3 * n]);
      t.drag_batch(in.data(), n, &s[6 * n], &s[9 * n]);
      for (size_t k = 0; k < n; ++k) {
        const std::vector<double> single = all_channels(t.srp_drag(dirs[k]));
        double az, el;
        reference_angles(dirs[k], az, el);
        for (int c = 0; c < 13; ++c) {
          const double got = c < 12 ? o[3 * n * (c / 3) + 3 * k + c % 3] : o[12 * n + k];
          ASSERT_EQ(std::memcmp(&got, &single[c], sizeof got), 0) << "n " << n << " k " << k << " slot " << c;
          if (c < 12) ASSERT_EQ(std::memcmp(&s[3 * n * (c / 3) + 3 * k + c % 3], &got, sizeof got), 0);
          if (k == bad) ASSERT_TRUE(std::isnan(got));
          else ASSERT_NEAR(got, field(c)(az, el), 4e-15 * field(c).slope() + 1e-12) << "n " << n << " k " << k;
        }
      }
    }
}

TEST(TableLookup, BilinearFieldReproducedExactly) {
  // A square and a non-square grid whose steps are not powers of two.
  for (const auto& [az_step, el_step] : {std::pair{10.0, 10.0}, std::pair{7.5, 6.0}}) {
    const Table t(bilinear_table(az_step, el_step));
    auto dirs = random_directions(4000, 3);
    for (const auto& s : special_directions()) dirs.push_back(s);
    for (const auto& d : dirs) {
      double az, el;
      reference_angles(d, az, el);
      const SrpDrag r = t.srp_drag(d);
      const std::vector<double> got = all_channels(r);
      for (int k = 0; k < 13; ++k) {
        const BilinearField f = field(k);
        // Angle error (fast_atan2 bound, plus rounding of the grid coordinate) times the slope; double rounding.
        const double tol = 4e-15 * f.slope() + 1e-12;
        ASSERT_NEAR(got[k], f(az, el), tol) << "channel " << k << " dir " << d.transpose() << " az " << az;
      }
      // The separate queries and the planar path give the same numbers.
      ASSERT_EQ(t.srp(d).force, r.srp.force);
      ASSERT_EQ(t.drag(d).torque, r.drag.torque);
      ASSERT_EQ(t.lit_area(d), r.lit_area);
      ASSERT_EQ(t.channel("drag.force.y", d), r.drag.force.y());
    }
  }
}

TEST(TableLookup, CellEqualsPlainReference) {
  // GridLookup::bilinear (SIMD on x86-64) and bilinear_reference (plain C++) give the same cell bit for bit.
  for (const auto& [az_step, el_step] : {std::pair{1.0, 1.0}, std::pair{7.5, 6.0}, std::pair{360.0, 180.0}}) {
    const GridLookup g(Grid{az_step, el_step});
    auto dirs = random_directions(20000, 17);
    for (const auto& s : special_directions()) dirs.push_back(s);
    for (const auto& d : dirs) {
      BilinearCell a{}, b{};
      ASSERT_TRUE(g.bilinear(d, a));
      ASSERT_TRUE(g.bilinear_reference(d, b));
      ASSERT_EQ(a.node, b.node) << d.transpose();
      ASSERT_EQ(std::memcmp(a.w, b.w, sizeof a.w), 0) << d.transpose();
      // The cell is on the grid and its weights are a partition of unity.
      ASSERT_LT(a.node + g.n_az() + 1, (Grid{az_step, el_step}.size()));
      ASSERT_NEAR(a.w[0] + a.w[1] + a.w[2] + a.w[3], 1.0, 1e-15);
    }
  }
}

TEST(TableLookup, AvxAndSse2KernelsAgreeToTheBit) {
  // FACETRAY_NO_AVX makes tables built while it is set sum with the SSE2 (or plain C++) kernels, FACETRAY_NO_AVX512
  // with the AVX ones. On a CPU without AVX-512 (or AVX) two of the tables use the same kernels, and the test
  // compares a kernel with itself.
  ::setenv("FACETRAY_NO_AVX", "1", 1);
  EXPECT_FALSE(GridLookup(Grid{2.0, 3.0}).avx());
  EXPECT_FALSE(GridLookup(Grid{2.0, 3.0}).avx512());
  const Table sse2(test::smooth_table(2.0, 3.0));
  ::unsetenv("FACETRAY_NO_AVX");
  ::setenv("FACETRAY_NO_AVX512", "1", 1);
  EXPECT_FALSE(GridLookup(Grid{2.0, 3.0}).avx512());
  const Table avx(test::smooth_table(2.0, 3.0));
  ::unsetenv("FACETRAY_NO_AVX512");
  const Table fast(test::smooth_table(2.0, 3.0));
  auto dirs = random_directions(3000, 41);
  for (const auto& s : special_directions()) dirs.push_back(s);
  std::vector<double> in;
  for (const auto& d : dirs) in.insert(in.end(), {d.x(), d.y(), d.z()});
  const size_t n = dirs.size();
  for (const Table* slow : {&sse2, &avx}) {
    std::vector<double> a(12 * n), b(12 * n);
    slow->srp_drag_batch(in.data(), n, &a[0], &a[3 * n], &a[6 * n], &a[9 * n]);
    fast.srp_drag_batch(in.data(), n, &b[0], &b[3 * n], &b[6 * n], &b[9 * n]);
    ASSERT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
    slow->srp_batch(in.data(), n, &a[0], &a[3 * n]);
    fast.srp_batch(in.data(), n, &b[0], &b[3 * n]);
    slow->drag_batch(in.data(), n, &a[6 * n], &a[9 * n]);
    fast.drag_batch(in.data(), n, &b[6 * n], &b[9 * n]);
    ASSERT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
    for (const auto& d : dirs) {
      const std::vector<double> p = all_channels(slow->srp_drag(d)), f = all_channels(fast.srp_drag(d));
      ASSERT_EQ(std::memcmp(p.data(), f.data(), p.size() * sizeof(double)), 0) << d.transpose();
      ASSERT_EQ(slow->srp(d).force, fast.srp(d).force);
      ASSERT_EQ(slow->srp(d).torque, fast.srp(d).torque);
      ASSERT_EQ(slow->drag(d).force, fast.drag(d).force);
      ASSERT_EQ(slow->drag(d).torque, fast.drag(d).torque);
    }
  }
}

TEST(TableLookup, BicubicReproducesBilinearFieldAwayFromSeamAndPoles) {
  // Catmull-Rom reproduces polynomials of degree <= 2 per axis; the field is not periodic across +-180 deg and
  // the pole reflection changes azimuth, so keep the 4x4 stencil inside: az in [-165, 155], el in [-75, 65].
  Table t(bilinear_table(10.0, 10.0));
  t.set_interpolation(Interpolation::bicubic);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> az_u(-165, 155), el_u(-75, 65);
  for (int n = 0; n < 3000; ++n) {
    const double a = az_u(rng) / kDeg, e = el_u(rng) / kDeg;
    const Eigen::Vector3d d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    double az, el;
    reference_angles(d, az, el);
    const std::vector<double> got = all_channels(t.srp_drag(d));
    for (int k = 0; k < 13; ++k) ASSERT_NEAR(got[k], field(k)(az, el), 4e-15 * field(k).slope() + 1e-11) << k;
  }
}

TEST(TableLookup, EqualsPlanarLibmAlgorithmOnSmoothTable) {
  for (double step : {1.0, 5.0}) {
    const TableData data = test::smooth_table(step, step);
    const Table t(data);
    auto dirs = random_directions(3000, 13);
    for (const auto& s : special_directions()) dirs.push_back(s);
    const auto names = channel::required();
    for (const auto& d : dirs) {
      const std::vector<double> got = all_channels(t.srp_drag(d));
      // Values are O(1): the only difference is the angle (1e-15 rad) times a slope of O(1) per radian.
      for (int k = 0; k < 13; ++k) ASSERT_NEAR(got[k], planar_bilinear(data, names[k], d), 1e-13) << names[k];
    }
  }
}

TEST(TableLookup, SrpDragEqualsSeparateQueriesInBothModes) {
  Table t(test::smooth_table(10.0, 10.0));
  auto dirs = random_directions(500, 21);
  for (const auto& s : special_directions()) dirs.push_back(s);
  std::vector<double> in;
  for (const auto& d : dirs) in.insert(in.end(), {d.x(), d.y(), d.z()});
  const size_t n = dirs.size();
  for (Interpolation mode : {Interpolation::bilinear, Interpolation::bicubic}) {
    t.set_interpolation(mode);
    std::vector<double> sf(3 * n), st(3 * n), df(3 * n), dt(3 * n), lit(n);
    t.srp_drag_batch(in.data(), n, sf.data(), st.data(), df.data(), dt.data(), lit.data());
    std::vector<double> sf2(3 * n), st2(3 * n);
    t.srp_drag_batch(in.data(), n, sf2.data(), st2.data(), df.data(), dt.data());  // lit_area skipped
    for (size_t k = 0; k < n; ++k) {
      const SrpDrag r = t.srp_drag(dirs[k]);
      const Wrench s = t.srp(dirs[k]), w = t.drag(dirs[k]);
      ASSERT_EQ(r.srp.force, s.force);
      ASSERT_EQ(r.srp.torque, s.torque);
      ASSERT_EQ(r.drag.force, w.force);
      ASSERT_EQ(r.drag.torque, w.torque);
      ASSERT_EQ(r.lit_area, t.lit_area(dirs[k]));
      for (int a = 0; a < 3; ++a) {
        ASSERT_EQ(sf[3 * k + a], s.force[a]);
        ASSERT_EQ(st[3 * k + a], s.torque[a]);
        ASSERT_EQ(df[3 * k + a], w.force[a]);
        ASSERT_EQ(dt[3 * k + a], w.torque[a]);
        ASSERT_EQ(sf2[3 * k + a], s.force[a]);
      }
      ASSERT_EQ(lit[k], r.lit_area);
    }
  }
}

TEST(TableLookup, DegenerateDirectionsGiveNaNEverywhere) {
  Table t(test::smooth_table(10.0, 10.0));
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Eigen::Vector3d> bad = {{0, 0, 0}, {-0.0, 0, -0.0}, {kNaN, 0, 1}, {1, inf, 0}, {0, 0, -inf}};
  for (Interpolation mode : {Interpolation::bilinear, Interpolation::bicubic}) {
    t.set_interpolation(mode);
    for (const auto& d : bad)
      for (double v : all_channels(t.srp_drag(d))) EXPECT_TRUE(std::isnan(v)) << d.transpose();
    // In a batch only the bad rows are NaN.
    const double in[9] = {0.3, 0.2, 0.1, 0, 0, 0, -0.4, 0.5, 0.6};
    double sf[9], st[9], df[9], dt[9], lit[3];
    t.srp_drag_batch(in, 3, sf, st, df, dt, lit);
    EXPECT_TRUE(std::isnan(sf[3]) && std::isnan(dt[5]) && std::isnan(lit[1]));
    EXPECT_EQ(lit[0], t.lit_area({0.3, 0.2, 0.1}));
    EXPECT_EQ(df[7], t.drag({-0.4, 0.5, 0.6}).force.y());
  }
}

TEST(TableLookup, CopiesAndTransformsKeepTheirOwnRecords) {
  // about() and recombined() return new tables, copies are independent: each must read its own records.
  const Table a(test::smooth_table(10.0, 10.0));
  const Eigen::Vector3d d(0.2, -0.7, 0.4);
  Table b = a;
  const Table moved = a.about({1, 2, 3});
  b = moved;
  EXPECT_EQ(b.srp_drag(d).srp.torque, moved.srp(d).torque);
  EXPECT_NE(b.srp(d).torque, a.srp(d).torque);
  EXPECT_EQ(Table(a).srp_drag(d).drag.force, a.drag(d).force);
}

TEST(TableLookup, ConcurrentSrpDragMatchesSerial) {
  const Table t(test::smooth_table(2.0, 2.0));
  const auto dirs = random_directions(4000, 31);
  std::vector<double> serial(dirs.size());
  for (size_t k = 0; k < dirs.size(); ++k) {
    const SrpDrag r = t.srp_drag(dirs[k]);
    serial[k] = r.srp.torque.x() + r.drag.force.z() + r.lit_area;
  }
  std::vector<std::vector<double>> parallel(4, std::vector<double>(dirs.size()));
  std::vector<std::thread> threads;
  for (int w = 0; w < 4; ++w)
    threads.emplace_back([&, w] {
      for (size_t k = 0; k < dirs.size(); ++k) {
        const SrpDrag r = t.srp_drag(dirs[k]);
        parallel[w][k] = r.srp.torque.x() + r.drag.force.z() + r.lit_area;
      }
    });
  for (auto& th : threads) th.join();
  for (const auto& p : parallel) EXPECT_EQ(p, serial);
}
