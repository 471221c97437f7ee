// Aerodynamic rate derivatives (docs/physics.md, "Aerodynamic rate derivatives"): d(F/q)/dOmega and d(T/q)/dOmega
// against a flat plate integrated by Gauss quadrature (flat_plate and newton), against central differences of
// the body-rate drag (evaluated per ray hit and per surface point, not from moments) on the sample spacecraft,
// Aquarius and LRO, for flat_plate and sentman; a zero body rate is the plain solve bit for bit; and a table
// built from the derivatives returns them at its nodes and drops them when moved to another point.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "geometry/geometry.hpp"
#include "geometry/scene.hpp"
#include "solver/solver.hpp"
#include "solver/table_builder.hpp"
#include "tables/table.hpp"
#include "real_models.hpp"
#include "solver_fixtures.hpp"

using namespace facetray;
namespace fx = facetray::fixtures;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

// The largest entry of a - b over the largest entry of b.
double relative(const Matrix3d& a, const Matrix3d& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

// The drag of the plate z = z0 (centre (cx, cy), side L, normal +z) about the origin at the local flow
// u = dir + Omega x r, by 2 x 2 Gauss-Legendre points: exact for the (cubic) integrand of both laws.
Wrench plate_drag(const std::string& law, double cd, double L, const Vector3d& centre, const Vector3d& dir,
                  const Vector3d& omega) {
  const Vector3d n(0, 0, 1);
  const double g = 0.5 * L / std::sqrt(3.0);
  Wrench w;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const Vector3d r = centre + Vector3d(a ? g : -g, b ? g : -g, 0.0);
      const Vector3d u = dir + omega.cross(r);
      const double c = n.dot(u);
      if (!(c > 0.0)) continue;
      // Flat plate: -C_D (n.u) u per unit area and q; Newton: -2 (n.u)^2 n (|u|^2 times the unit-flow laws).
      const Vector3d h = law == "newton" ? Vector3d(-2.0 * c * c * n) : Vector3d(-cd * c * u);
      w.force += 0.25 * L * L * h;
      w.torque += 0.25 * L * L * r.cross(h);
    }
  return w;
}

// Both laws are quadratic in u: the central difference of the quadrature is its exact derivative.
DragRate plate_rate(const std::string& law, double cd, double L, const Vector3d& centre, const Vector3d& dir) {
  DragRate d;
  const double h = 1e-3;
  for (int k = 0; k < 3; ++k) {
    const Wrench p = plate_drag(law, cd, L, centre, dir, h * Vector3d::Unit(k));
    const Wrench m = plate_drag(law, cd, L, centre, dir, -h * Vector3d::Unit(k));
    d.force.col(k) = (p.force - m.force) / (2 * h);
    d.torque.col(k) = (p.torque - m.torque) / (2 * h);
  }
  return d;
}

SolverSettings fixed_pixel(double pixel, SolverMethod method) {
  SolverSettings s;
  s.pixel = pixel;
  s.tolerance = 0.0;
  s.max_depth = 1;
  s.method = method;
  return s;
}

// Central differences of the body-rate drag, step h in Omega (1/m) along each axis.
DragRate body_rate_differences(const Geometry& g, SolverSettings s, const Vector3d& dir, double h) {
  DragRate d;
  for (int k = 0; k < 3; ++k) {
    s.body_rate = h * Vector3d::Unit(k);
    const Wrench p = Solver(g, s).solve(dir).drag;
    s.body_rate = -h * Vector3d::Unit(k);
    const Wrench m = Solver(g, s).solve(dir).drag;
    d.force.col(k) = (p.force - m.force) / (2 * h);
    d.torque.col(k) = (p.torque - m.torque) / (2 * h);
  }
  return d;
}

}  // namespace

// A plate off the reference point, nothing shadowed: the exact-sum method's derivatives are the group moments'
// and must match the quadrature to rounding; the first-hit integral over the rays to the pixel's error.
TEST(DragRate, FlatPlateOffTheReferencePointMatchesQuadrature) {
  const Vector3d centre(0.7, -0.4, 0.3);
  const Vector3d dir = Vector3d(0.3, -0.2, 1.0).normalized();
  for (const std::string law : {"flat_plate", "newton"}) {
    const auto path = fx::model("rate-plate-" + law, fx::plate(1.0, centre.z(), centre.x(), centre.y()), {0, 0, 2.2},
                                "[drag]\nmodel = \"" + law + "\"\n");
    const Geometry g = load_geometry(path);
    const DragRate want = plate_rate(law, 2.2, 1.0, centre, dir);
    // Closed form of the force part for the flat plate: -J [M1 x] with J = -C_D (dir n^T + c I), M1 = A centre.
    if (law == "flat_plate") {
      const Vector3d n(0, 0, 1);
      Matrix3d R;
      R << 0, -centre.z(), centre.y(), centre.z(), 0, -centre.x(), -centre.y(), centre.x(), 0;
      const Matrix3d closed = 2.2 * (dir * n.transpose() + n.dot(dir) * Matrix3d::Identity()) * R;
      EXPECT_LT(relative(want.force, closed), 1e-12);
    }
    for (SolverMethod method : {SolverMethod::exact_sum, SolverMethod::first_hit}) {
      SolverSettings s = fixed_pixel(0.01, method);
      s.rate_derivatives = true;
      const DirectionResult r = Solver(g, s).solve(dir);
      const double tol = method == SolverMethod::exact_sum ? 1e-10 : 2e-3;  // measured 1e-13, 5e-4
      EXPECT_LT(relative(r.drag_rate.force, want.force), tol) << law << " " << to_string(method) << "\n"
                                                              << r.drag_rate.force << "\nwant\n" << want.force;
      EXPECT_LT(relative(r.drag_rate.torque, want.torque), tol) << law << " " << to_string(method) << "\n"
                                                                << r.drag_rate.torque << "\nwant\n" << want.torque;
    }
  }
}

namespace {

// The tabulated derivatives (group moments minus shadowed hits, or the first-hit integral of J) against central
// differences of the drag solved with the local flow at every hit and surface point, on the same rays. Both laws:
// flat_plate (analytic J) and sentman (J by differences, and lee sides loaded).
void expect_rates_match_body_rate_differences(const std::string& model, const Vector3d& dir, SolverMethod method) {
  const Geometry loaded = fx::real_mesh(model);
  for (const std::string law : {"flat_plate", "sentman"}) {
    Geometry g = loaded;
    if (law == "sentman") {
      g.spec.drag.model = "sentman";
      g.spec.drag.speed_ratio = 7.0;
      g.spec.drag.temperature = 900.0;
    }
    const double R = Scene(g).radius();
    const SolverSettings s = fixed_pixel(R / 40, method);
    SolverSettings d = s;
    d.rate_derivatives = true;
    const DirectionResult r = Solver(g, d).solve(dir);
    const DragRate fd = body_rate_differences(g, s, dir, 1e-4 / R);
    // Measured 1e-9 or better; J of sentman by differences is good to ~1e-6 (facet_laws.cpp).
    EXPECT_LT(relative(r.drag_rate.force, fd.force), 1e-6) << model << " " << law << " " << to_string(r.method)
                                                           << "\n" << r.drag_rate.force << "\nfd\n" << fd.force;
    EXPECT_LT(relative(r.drag_rate.torque, fd.torque), 1e-6) << model << " " << law << " " << to_string(r.method)
                                                             << "\n" << r.drag_rate.torque << "\nfd\n" << fd.torque;
  }
}

}  // namespace

TEST(DragRate, MatchesDifferencesOfBodyRateSolvesOnTheSampleSpacecraft) {
  expect_rates_match_body_rate_differences("sample", Vector3d(0.4, -0.7, 0.3).normalized(), SolverMethod::automatic);
  expect_rates_match_body_rate_differences("sample", Vector3d(-1.0, 0.2, -0.1).normalized(), SolverMethod::first_hit);
}

TEST(DragRate, MatchesDifferencesOfBodyRateSolvesOnAquarius) {
  expect_rates_match_body_rate_differences("aquarius", Vector3d(0.3, -0.5, 0.81).normalized(), SolverMethod::automatic);
}

TEST(DragRate, MatchesDifferencesOfBodyRateSolvesOnLro) {
  expect_rates_match_body_rate_differences("lro", Vector3d(-0.62, 0.55, -0.56).normalized(), SolverMethod::exact_sum);
}

// omega = 0 adds exactly nothing: the drag (and everything else) is the plain solve's, bit for bit.
TEST(DragRate, ZeroBodyRateIsThePlainSolveBitForBit) {
  for (const std::string law : {"flat_plate", "sentman"}) {
    Geometry g = fx::real_mesh("sample");
    if (law == "sentman") {
      g.spec.drag.model = "sentman";
      g.spec.drag.speed_ratio = 7.0;
      g.spec.drag.temperature = 900.0;
    }
    SolverSettings s = settings_from_model(g.spec);
    s.pixel = Scene(g).radius() / 40;
    s.tolerance = 0.0;
    for (SolverMethod method : {SolverMethod::exact_sum, SolverMethod::first_hit}) {
      s.method = method;
      SolverSettings z = s;
      z.body_rate = Vector3d::Zero();
      const Vector3d dir = Vector3d(0.4, -0.7, 0.3).normalized();
      const DirectionResult a = Solver(g, s).solve(dir), b = Solver(g, z).solve(dir);
      EXPECT_EQ(std::memcmp(a.drag.force.data(), b.drag.force.data(), sizeof(double) * 3), 0) << law;
      EXPECT_EQ(std::memcmp(a.drag.torque.data(), b.drag.torque.data(), sizeof(double) * 3), 0) << law;
      EXPECT_EQ(std::memcmp(a.srp.force.data(), b.srp.force.data(), sizeof(double) * 3), 0) << law;
      EXPECT_EQ(a.err_drag_force, b.err_drag_force);
      EXPECT_EQ(a.rays, b.rays);
    }
  }
}

// A sphere of radius R about its centre, flow along z, flat plate: r = R n on the lit hemisphere gives, from
// -sum A J [r x] with J = -C_D (dir n^T + c I), D_F = C_D R [(int c n dA) x] = (2 pi/3) C_D R^3 [z x], and
// from -sum A [r x] J [r x] = C_D R^2 int c (n n^T - I) dA: D_T = -diag(3/4, 3/4, 1/2) pi C_D R^4 (damping).
TEST(DragRate, SphereAboutItsCentreMatchesTheClosedForm) {
  const auto path = fx::model("rate-sphere", fx::uv_sphere(1.0, 32));
  const Geometry g = load_geometry(path);
  SolverSettings s = fixed_pixel(0.02, SolverMethod::exact_sum);
  s.rate_derivatives = true;
  const DirectionResult r = Solver(g, s).solve(Vector3d(0, 0, 1));
  const double cd = 2.2, pi = M_PI;
  Matrix3d force = Matrix3d::Zero(), torque = Matrix3d::Zero();
  force(0, 1) = -2.0 * pi / 3.0 * cd;
  force(1, 0) = 2.0 * pi / 3.0 * cd;
  torque.diagonal() = -pi * cd * Vector3d(0.75, 0.75, 0.5);
  // The inscribed UV sphere's area and moments are short by O((pi / 32)^2).
  EXPECT_LT(relative(r.drag_rate.force, force), 1e-2) << r.drag_rate.force;
  EXPECT_LT(relative(r.drag_rate.torque, torque), 1e-2) << r.drag_rate.torque;
}

// A table built from the derivatives returns each node's own values; about() keeps them only about the point
// they were taken about.
TEST(DragRate, TableReturnsTheSolvedDerivativesAtItsNodes) {
  const auto path = fx::model("rate-table", fx::box({0.2, -0.5, -0.3}, {1.4, 0.6, 0.5}));
  const Geometry g = load_geometry(path);
  SolverSettings s = fixed_pixel(0.05, SolverMethod::automatic);
  s.rate_derivatives = true;
  const Solver solver(g, s);
  Grid grid;
  grid.az_step_deg = 60;
  grid.el_step_deg = 45;
  const GridNodes nodes(grid);
  const std::vector<std::string> channels = table_channels(g.spec, false, true);
  ASSERT_EQ(channels.size(), table_channels(g.spec, false).size() + 18);
  std::vector<float> values(nodes.unique_count() * channels.size());
  for (size_t u = 0; u < nodes.unique_count(); ++u)
    direction_values(solver.solve(nodes.direction(u)), false, values.data() + u * channels.size(), true);
  const Table table(table_from_unique(nodes, channels, values, {}, g.spec.reference_point));
  ASSERT_TRUE(table.has_drag_rate());
  for (const Vector3d dir : {grid.direction(1, 1), grid.direction(4, 3), grid.direction(2, 2)}) {
    const DirectionResult r = solver.solve(dir);
    const DragRate t = table.drag_rate(dir);
    EXPECT_LT(relative(t.force, r.drag_rate.force), 1e-6) << dir.transpose();
    EXPECT_LT(relative(t.torque, r.drag_rate.torque), 1e-6) << dir.transpose();
  }
  EXPECT_TRUE(table.about(g.spec.reference_point).has_drag_rate());
  const Table moved = table.about(g.spec.reference_point + Vector3d(0.1, 0, 0));
  EXPECT_FALSE(moved.has_drag_rate());
  EXPECT_FALSE(moved.has_channel("drag_rate.torque.x.y"));
  EXPECT_THROW(moved.drag_rate(Vector3d(1, 0, 0)), std::exception);
}
