// Runtime Table queries against closed-form truth: interpolation error bounds and h^2 convergence, azimuth wrap,
// poles, torque transfer (hand calculation), basis recombination (direct law), no allocation per query.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <thread>

#include "tables/analytic_tables.hpp"
#include "tables/input_error.hpp"
#include "tables/table.hpp"

using namespace facetray;

// Counting global allocator (this test binary only): queries must not allocate.
static std::atomic<long> g_allocations{0};
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Vector3d from_az_el(double az_deg, double el_deg) {
  const double a = az_deg * kDeg, e = el_deg * kDeg;
  return {std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)};
}

std::vector<Eigen::Vector3d> random_directions(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::vector<Eigen::Vector3d> out;
  while (static_cast<int>(out.size()) < n) {
    Eigen::Vector3d d(g(rng), g(rng), g(rng));
    if (d.norm() > 1e-3) out.push_back(d.normalized());
  }
  return out;
}

// Bilinear error bound on a rectangle: (h_x^2 max|f_xx| + h_y^2 max|f_yy|) / 8, plus float storage rounding.
double bilinear_bound(const test::SmoothField& f, double step_deg) {
  const double h = step_deg * kDeg;
  const double storage = 4.0 * (f.c.norm() + 3.0 * f.Q.norm()) * std::numeric_limits<float>::epsilon();
  return (h * h + h * h) / 8.0 * f.second_derivative_bound() + storage;
}

double max_error(const Table& t, const std::string& name, const test::SmoothField& f,
                 const std::vector<Eigen::Vector3d>& dirs) {
  double e = 0;
  for (const auto& d : dirs) e = std::max(e, std::abs(t.channel(name, d) - f(d)));
  return e;
}

}  // namespace

TEST(TableRuntime, ExactAtGridNodes) {
  const TableData data = test::smooth_table(10.0, 10.0);
  for (Interpolation mode : {Interpolation::bilinear, Interpolation::bicubic}) {
    Table t(data);
    t.set_interpolation(mode);
    for (int j = 0; j < data.grid.n_el(); ++j)
      for (int i = 0; i < data.grid.n_az(); ++i) {
        const Eigen::Vector3d d = data.grid.direction(i, j);
        const size_t k = data.grid.index(i, j);
        EXPECT_NEAR(t.lit_area(d), data.find("lit_area")[k], 1e-9) << i << "," << j;
        const Wrench w = t.srp(d);
        EXPECT_NEAR(w.force.y(), data.find("srp.force.y")[k], 1e-9);
        EXPECT_NEAR(w.torque.z(), data.find("srp.torque.z")[k], 1e-9);
      }
  }
}

TEST(TableRuntime, BilinearErrorWithinAnalyticBoundAndScalesAsHSquared) {
  const auto fields = test::smooth_fields();
  const auto dirs = random_directions(3000, 7);
  const Table coarse(test::smooth_table(10.0, 10.0)), fine(test::smooth_table(5.0, 5.0));
  for (const auto& [name, f] : fields) {
    const double e10 = max_error(coarse, name, f, dirs), e5 = max_error(fine, name, f, dirs);
    EXPECT_LE(e10, bilinear_bound(f, 10.0)) << name;
    EXPECT_LE(e5, bilinear_bound(f, 5.0)) << name;
    // O(h^2): halving the step quarters the error (random sampling of the max: allow 3..5.3).
    EXPECT_GT(e10 / e5, 3.0) << name;
    EXPECT_LT(e10 / e5, 5.3) << name;
  }
}

TEST(TableRuntime, BicubicIsMoreAccurateIncludingNearThePoles) {
  const auto fields = test::smooth_fields();
  const auto dirs = random_directions(3000, 11);
  // Samples within 8 deg of each pole, where the stencil reflects rows through the pole (at azimuth + 180):
  // reading them at the same azimuth instead makes bicubic several times worse than bilinear there.
  std::vector<Eigen::Vector3d> caps;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> az(-180, 180), cap(82, 90);
  for (int k = 0; k < 500; ++k) {
    caps.push_back(from_az_el(az(rng), cap(rng)));
    caps.push_back(from_az_el(az(rng), -cap(rng)));
  }
  Table lin(test::smooth_table(10.0, 10.0));
  Table cub = lin;
  cub.set_interpolation(Interpolation::bicubic);
  for (const auto& [name, f] : fields) {
    // Catmull-Rom is O(h^3) against bilinear's O(h^2): on this smooth field ~30x smaller at a 10 deg step.
    EXPECT_LT(max_error(cub, name, f, dirs), 0.2 * max_error(lin, name, f, dirs)) << name;
    EXPECT_LT(max_error(cub, name, f, caps), 0.2 * max_error(lin, name, f, caps)) << name;
  }
}

TEST(TableRuntime, ContinuousAcrossAzimuth180) {
  const auto fields = test::smooth_fields();
  for (Interpolation mode : {Interpolation::bilinear, Interpolation::bicubic}) {
    Table t(test::smooth_table(10.0, 10.0));
    t.set_interpolation(mode);
    for (double el = -85; el <= 85; el += 7.3) {
      const double below = t.lit_area(from_az_el(180.0 - 1e-7, el));
      const double above = t.lit_area(from_az_el(-180.0 + 1e-7, el));
      EXPECT_NEAR(below, above, 1e-6) << el;
      // +0 and -0 in y are the same direction, reported as az +180 and -180 by atan2.
      const Eigen::Vector3d d = from_az_el(180.0, el);
      EXPECT_NEAR(t.srp({d.x(), 0.0, d.z()}).force.x(), t.srp({d.x(), -0.0, d.z()}).force.x(), 1e-12);
      const auto& f = fields.at("lit_area");
      EXPECT_NEAR(below, f(from_az_el(180.0, el)), bilinear_bound(f, 10.0));
    }
  }
}

TEST(TableRuntime, PoleSafeAllAzimuthsAgree) {
  const auto fields = test::smooth_fields();
  const auto& f = fields.at("srp.force.z");
  for (Interpolation mode : {Interpolation::bilinear, Interpolation::bicubic}) {
    Table t(test::smooth_table(10.0, 10.0));
    t.set_interpolation(mode);
    for (double pole : {89.999, -89.999, 90.0, -90.0}) {
      double lo = 1e300, hi = -1e300;
      for (double az = -180; az <= 180; az += 1.0) {
        const double v = t.srp(from_az_el(az, pole)).force.z();
        ASSERT_TRUE(std::isfinite(v));
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      // Each value is within the bound of f, and f varies by < 1e-4 over the 0.001 deg cap.
      EXPECT_LE(hi - lo, 2 * bilinear_bound(f, 10.0) + 1e-4) << pole;
      EXPECT_NEAR(t.srp({0, 0, pole > 0 ? 1.0 : -1.0}).force.z(), f({0, 0, pole > 0 ? 1.0 : -1.0}), 1e-6);
    }
  }
}

TEST(TableRuntime, DirectionNeedNotBeUnitAndDegenerateGivesNaN) {
  const Table t(test::smooth_table(10.0, 10.0));
  const Eigen::Vector3d d = Eigen::Vector3d(0.3, -0.5, 0.7).normalized();
  EXPECT_NEAR(t.lit_area(d * 1e-3), t.lit_area(d), 1e-12);
  EXPECT_NEAR(t.srp(d * 1e5).torque.x(), t.srp(d).torque.x(), 1e-12);
  EXPECT_NEAR(t.drag(d * 1e300).force.y(), t.drag(d).force.y(), 1e-12);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d bad : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(nan, 0, 1), Eigen::Vector3d(inf, 0, 0)}) {
    EXPECT_TRUE(std::isnan(t.lit_area(bad)));
    EXPECT_TRUE(std::isnan(t.srp(bad).force.x()));
    EXPECT_TRUE(std::isnan(t.drag(bad).torque.z()));
  }
}

TEST(TableRuntime, TorqueAboutCentreOfMassMatchesHandCalculation) {
  // Cube side 2 (A = 4) centred at (0.3, -0.2, 0.1); Sun along +x lights only the +x face ("solar",
  // rho_s = 0.05, rho_d = 0.1): F = -A (1 + rho_s + 2/3 rho_d) x, acting at the face centre r = (1.3, -0.2, 0.1).
  test::Cube cube;
  const Table t(test::cube_table(cube, 10.0, Eigen::Vector3d::Zero(), false));
  const double k = 4.0 * (1.0 + 0.05 + 2.0 / 3.0 * 0.1);
  const Wrench at_ref = t.srp({1, 0, 0});
  EXPECT_NEAR(at_ref.force.x(), -k, 1e-5);
  // r x F with F = (-k, 0, 0): (0, -r_z k, r_y k) = (0, -0.1 k, -0.2 k).
  EXPECT_NEAR(at_ref.torque.x(), 0.0, 1e-6);
  EXPECT_NEAR(at_ref.torque.y(), -0.1 * k, 1e-5);
  EXPECT_NEAR(at_ref.torque.z(), -0.2 * k, 1e-5);
  // About c = (0.5, 0.5, 0.5): r - c = (0.8, -0.7, -0.4), so T_c = (0, 0.4 k, -0.7 k).
  const Table moved = t.about({0.5, 0.5, 0.5});
  const Wrench at_c = moved.srp({1, 0, 0});
  EXPECT_NEAR(at_c.force.x(), -k, 1e-5);
  EXPECT_NEAR(at_c.torque.x(), 0.0, 1e-6);
  EXPECT_NEAR(at_c.torque.y(), 0.4 * k, 1e-5);
  EXPECT_NEAR(at_c.torque.z(), -0.7 * k, 1e-5);
  EXPECT_EQ(moved.reference_point(), Eigen::Vector3d(0.5, 0.5, 0.5));
}

TEST(TableRuntime, AboutEqualsTableBuiltAboutThatPoint) {
  test::Cube cube;
  const Eigen::Vector3d c(-0.4, 1.1, 0.25);
  const Table moved = Table(test::cube_table(cube, 10.0, Eigen::Vector3d(0.1, 0.2, -0.3), true)).about(c);
  const Table direct(test::cube_table(cube, 10.0, c, true));
  for (const auto& d : random_directions(500, 5)) {
    EXPECT_LT((moved.srp(d).torque - direct.srp(d).torque).norm(), 2e-5);
    EXPECT_LT((moved.drag(d).torque - direct.drag(d).torque).norm(), 2e-5);
    EXPECT_NEAR(moved.channel("basis.mli.specular.torque.y", d), direct.channel("basis.mli.specular.torque.y", d),
                2e-5);
  }
}

TEST(TableRuntime, AboutGrowsTorqueErrorByLeverTimesForceError) {
  TableData data = test::smooth_table(30.0, 30.0);
  for (const auto& e : channel::error) {
    float* p = data.add_channel(e);
    for (size_t k = 0; k < data.grid.size(); ++k) p[k] = e.find("force") != std::string::npos ? 0.01f : 0.002f;
  }
  const Table moved = Table(data).about({3, 4, 0});  // lever |(0,0,0) - (3,4,0)| = 5
  const Eigen::Vector4d err = moved.errors({0.2, 0.1, 0.9});
  EXPECT_NEAR(err[0], 0.01, 1e-8);
  EXPECT_NEAR(err[1], 0.002 + 5 * 0.01, 1e-7);
  EXPECT_NEAR(err[3], 0.002 + 5 * 0.01, 1e-7);
}

TEST(TableRuntime, BasisRecombinationEqualsTableFromTheLaw) {
  test::Cube cube;
  const Eigen::Vector3d ref(0.2, 0.0, -0.1);
  const Table basis(test::cube_table(cube, 10.0, ref, true));
  ASSERT_TRUE(basis.has_basis());
  EXPECT_EQ(basis.basis_materials(), (std::vector<std::string>{"mli", "solar"}));
  const std::map<std::string, MaterialCoefficients> coeffs{{"solar", {0.3, 0.25, 2.6}}, {"mli", {0.1, 0.7, 1.8}}};
  const Table re = basis.recombined(coeffs);
  test::Cube changed = cube;
  for (const auto& [m, c] : coeffs) changed.materials[m] = {c.specular, c.diffuse, c.drag_cd};
  const TableData truth = test::cube_table(changed, 10.0, ref, false);
  for (const auto& name : channel::required()) {
    const float* a = re.data().find(name);
    const float* b = truth.find(name);
    for (size_t k = 0; k < truth.grid.size(); ++k) ASSERT_NEAR(a[k], b[k], 2e-5) << name << " node " << k;
  }
  // Recombining with the original coefficients gives back the original table.
  const Table same = basis.recombined({{"solar", {0.05, 0.1, 2.2}}, {"mli", {0.6, 0.2, 2.0}}});
  for (const auto& d : random_directions(200, 9))
    EXPECT_LT((same.srp(d).force - basis.srp(d).force).norm(), 2e-5);
}

TEST(TableRuntime, RecombinationChecksMaterialsAndKeepsNonFlatPlateDrag) {
  test::Cube cube;
  TableData data = test::cube_table(cube, 30.0, Eigen::Vector3d::Zero(), true);
  const Table t(data);
  EXPECT_THROW(t.recombined({{"solar", {0.3, 0.2, 2.0}}}), InputError);  // mli missing
  EXPECT_THROW(t.recombined({{"solar", {0.3, 0.2, 2.0}}, {"mli", {0, 0, 2}}, {"gold", {0, 0, 2}}}), InputError);
  EXPECT_THROW(Table(test::smooth_table(30, 30)).recombined({}), InputError);
  data.metadata[meta::drag_model] = "sentman";
  const Table sentman(data);
  const Table re = sentman.recombined({{"solar", {0.3, 0.2, 9.0}}, {"mli", {0.1, 0.1, 9.0}}});
  const Eigen::Vector3d d = Eigen::Vector3d(0.3, 0.4, 0.5).normalized();
  EXPECT_EQ(re.drag(d).force, sentman.drag(d).force);
}

TEST(TableRuntime, BatchEqualsSingleQueries) {
  const Table t(test::smooth_table(10.0, 10.0));
  const auto dirs = random_directions(64, 2);
  std::vector<double> in, f(3 * dirs.size()), q(3 * dirs.size()), df(3 * dirs.size()), dq(3 * dirs.size());
  for (const auto& d : dirs) in.insert(in.end(), {d.x(), d.y(), d.z()});
  t.srp_batch(in.data(), dirs.size(), f.data(), q.data());
  t.drag_batch(in.data(), dirs.size(), df.data(), dq.data());
  for (size_t k = 0; k < dirs.size(); ++k)
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(f[3 * k + a], t.srp(dirs[k]).force[a]);
      EXPECT_EQ(q[3 * k + a], t.srp(dirs[k]).torque[a]);
      EXPECT_EQ(df[3 * k + a], t.drag(dirs[k]).force[a]);
      EXPECT_EQ(dq[3 * k + a], t.drag(dirs[k]).torque[a]);
    }
}

TEST(TableRuntime, QueriesDoNotAllocate) {
  Table t(test::smooth_table(10.0, 10.0));
  const auto dirs = random_directions(200, 4);
  const std::string name = "srp.torque.y";
  std::vector<double> in, f(3 * dirs.size()), q(3 * dirs.size()), f2(3 * dirs.size()), q2(3 * dirs.size()),
      lit(dirs.size());
  for (const auto& d : dirs) in.insert(in.end(), {d.x(), d.y(), d.z()});
  double sink = 0;
  for (Interpolation mode : {Interpolation::bilinear, Interpolation::bicubic}) {
    t.set_interpolation(mode);
    const long before = g_allocations.load();
    for (const auto& d : dirs) {
      sink += t.srp(d).force.x() + t.drag(d).torque.z() + t.lit_area(d) + t.channel(name, d);
      sink += t.errors(d).array().isNaN().count();  // no error channels: NaN by contract
      const SrpDrag both = t.srp_drag(d);
      sink += both.srp.force.y() + both.drag.torque.x() + both.lit_area;
    }
    t.srp_batch(in.data(), dirs.size(), f.data(), q.data());
    t.drag_batch(in.data(), dirs.size(), f.data(), q.data());
    t.srp_drag_batch(in.data(), dirs.size(), f.data(), q.data(), f2.data(), q2.data(), lit.data());
    EXPECT_EQ(g_allocations.load(), before);
  }
  // The smooth table is finite everywhere, so the queries' results are too (and the sum keeps them alive).
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(TableRuntime, ConcurrentQueriesMatchSerial) {
  Table t(test::smooth_table(5.0, 5.0));
  t.set_interpolation(Interpolation::bicubic);
  const auto dirs = random_directions(2000, 8);
  std::vector<double> serial(dirs.size());
  for (size_t k = 0; k < dirs.size(); ++k) serial[k] = t.srp(dirs[k]).torque.norm() + t.lit_area(dirs[k]);
  std::vector<std::vector<double>> parallel(4, std::vector<double>(dirs.size()));
  std::vector<std::thread> threads;
  for (int w = 0; w < 4; ++w)
    threads.emplace_back([&, w] {
      for (size_t k = 0; k < dirs.size(); ++k) parallel[w][k] = t.srp(dirs[k]).torque.norm() + t.lit_area(dirs[k]);
    });
  for (auto& th : threads) th.join();
  for (const auto& p : parallel) EXPECT_EQ(p, serial);
}

TEST(TableRuntime, ConstructorValidates) {
  TableData missing = test::smooth_table(30.0, 30.0);
  missing.channels.pop_back();
  missing.values.resize(missing.channels.size() * missing.grid.size());
  EXPECT_THROW(Table{missing}, InputError);
  TableData short_values = test::smooth_table(30.0, 30.0);
  short_values.values.pop_back();
  EXPECT_THROW(Table{short_values}, InputError);
  TableData bad_grid = test::smooth_table(30.0, 30.0);
  bad_grid.grid.az_step_deg = 7.0;
  EXPECT_THROW(Table{bad_grid}, InputError);
  TableData dup = test::smooth_table(30.0, 30.0);
  dup.channels.push_back("lit_area");
  dup.values.resize(dup.channels.size() * dup.grid.size());
  EXPECT_THROW(Table{dup}, InputError);
  EXPECT_THROW(Table(test::smooth_table(30.0, 30.0)).channel("nope", {1, 0, 0}), InputError);
}
