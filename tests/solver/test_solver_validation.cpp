// Solver validation against truth from elsewhere: Basilisk's cube table, the facet law on plates, sphere closed
// forms, analytic shadow overlaps, and conservation-style invariants.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <fstream>
#include <sstream>

#include "geometry/geometry.hpp"
#include "solver/facet_laws.hpp"
#include "solver/solver.hpp"
#include "solver_fixtures.hpp"

using namespace facetray;
namespace fx = facetray::fixtures;
using fx::Mesh;
using Eigen::Vector3d;

namespace {

struct Loaded {
  Geometry g;
  std::unique_ptr<Solver> s;
  Loaded(const std::filesystem::path& model, SolverSettings settings) : g(load_geometry(model)) {
    s = std::make_unique<Solver>(g, settings);
  }
  explicit Loaded(const std::filesystem::path& model) : g(load_geometry(model)) {
    s = std::make_unique<Solver>(g, settings_from_model(g.spec));
  }
};

// The facet law written out independently of solver/facet_laws.cpp: F = -A c [(1-rs) S + (2 rs c + 2/3 rd) n].
Vector3d facet_law(const Vector3d& S, const Vector3d& n, double area, double rs, double rd) {
  const double c = n.dot(S);
  if (c <= 0) return Vector3d::Zero();
  return -area * c * ((1 - rs) * S + (2 * rs * c + 2.0 / 3.0 * rd) * n);
}

}  // namespace

// Basilisk's cube_lookup.xml (tests/data/basilisk): a 2 m cube, rho_s = 0.2, rho_d = 0.3, P = 1372.5398/c.
TEST(SolverValidation, BasiliskCubeLookupAllRows) {
  const auto path = fx::model("basilisk-cube", fx::box({-1, -1, -1}, {1, 1, 1}), {0.2, 0.3, 2.2});
  Loaded l(path);
  const double P = 1372.5398 / 299792458.0;
  std::ifstream in(std::string(FACETRAY_TEST_DATA) + "/basilisk/cube_lookup.csv");
  ASSERT_TRUE(in) << "missing tests/data/basilisk/cube_lookup.csv";
  std::string line;
  std::getline(in, line);  // header
  int rows = 0;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    double v[9];
    char comma;
    for (int i = 0; i < 9; ++i) {
      ss >> v[i];
      if (i < 8) ss >> comma;
    }
    const DirectionResult r = l.s->solve(Vector3d(v[0], v[1], v[2]));
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(P * r.srp.force[k], v[3 + k], 1e-11) << "row " << rows << " axis " << k;
      EXPECT_NEAR(P * r.srp.torque[k], v[6 + k], 1e-11) << "row " << rows << " axis " << k;
    }
    ++rows;
  }
  EXPECT_EQ(rows, 200);
}

// A thin plate with different front and back materials, lit from either side at 0..89 deg: the facet law exactly.
TEST(SolverValidation, FlatPlateOneAndTwoSidedFacetLaw) {
  const auto dir = fx::temp_dir("plate-sides");
  fx::write_text(dir / "plate.obj", fx::plate(2.0, 0.0).obj());
  fx::write_text(dir / "model.toml", R"(name = "plate"
[materials.cells]
specular = 0.05
diffuse = 0.15
drag_cd = 2.0
[materials.back]
specular = 0.4
diffuse = 0.3
drag_cd = 2.5
[[components]]
name = "panel"
mesh = "plate.obj"
material = "cells"
back_material = "back"
)");
  Loaded l(dir / "model.toml");
  for (int deg = 0; deg <= 89; deg += 1) {
    for (int side : {+1, -1}) {
      const double th = deg * M_PI / 180.0;
      const Vector3d S(std::sin(th) * std::cos(0.3), std::sin(th) * std::sin(0.3), side * std::cos(th));
      const Vector3d n(0, 0, side);
      const double rs = side > 0 ? 0.05 : 0.4, rd = side > 0 ? 0.15 : 0.3, cd = side > 0 ? 2.0 : 2.5;
      const DirectionResult r = l.s->solve(S);
      const Vector3d F = facet_law(S, n, 4.0, rs, rd);
      EXPECT_LT((r.srp.force - F).norm(), 1e-12 * 4.0) << deg << " deg, side " << side;
      EXPECT_LT((r.drag.force + cd * 4.0 * std::cos(th) * S).norm(), 1e-12 * 10) << deg << " deg";
      EXPECT_NEAR(r.lit_area, 4.0 * std::cos(th), 1e-12);
      EXPECT_LT(r.srp.torque.norm(), 1e-12);  // centred plate about the origin
    }
  }
}

// Spheres: SRP -> pi R^2 (1 + 4 rho_d / 9) S, flat-plate drag -> C_D pi R^2; and for any convex mesh the drag is
// -C_D 1/2 sum A_i |N_i . v| v exactly.
TEST(SolverValidation, SphereConvergesAndConvexMeshIsExact) {
  const double R = 0.8, rd = 0.4, rs = 0.3, cd = 2.2;
  double last_err = 1e9;
  for (int rings : {12, 24, 48}) {
    const Mesh m = fx::uv_sphere(R, rings);
    Loaded l(fx::model("sphere" + std::to_string(rings), m, {rs, rd, cd}));
    const Vector3d v = Vector3d(0.3, -0.5, 0.8).normalized();
    const DirectionResult r = l.s->solve(v);
    double half_sum = 0;
    for (size_t i = 0; i < l.g.size(); ++i) half_sum += 0.5 * l.g.area(i) * std::abs(l.g.normal(i).dot(v));
    EXPECT_LT((r.drag.force + cd * half_sum * v).norm(), 1e-9 * cd * half_sum) << rings;
    const Vector3d F_sphere = -M_PI * R * R * (1 + 4 * rd / 9) * v;
    const double err = (r.srp.force - F_sphere).norm() / F_sphere.norm();
    EXPECT_LT(err, last_err / 3.0) << "SRP on the sphere must converge ~h^2 as the mesh refines";
    last_err = err;
    EXPECT_NEAR(-r.drag.force.dot(v) / (cd * M_PI * R * R), 1.0, 2.0 / (rings * rings) * 10);
  }
  EXPECT_LT(last_err, 2e-3);
}

// Sentman and Schaaf-Chambre on a sphere: the closed form (Schaaf & Chambre 1958) within tessellation error.
TEST(SolverValidation, GasSurfaceSphereClosedForm) {
  const double R = 1.0;
  const std::string env = "[drag]\nvelocity = 7800.0\ntemperature = 1000.0\nmolar_mass = 16.0\n";
  for (std::string model : {"sentman", "schaaf_chambre"}) {
    Loaded l(fx::model("gsi-" + model, fx::uv_sphere(R, 64), {0, 0, 2.2}, "[drag]\nmodel = \"" + model +
                            "\"\n" + env.substr(7)));
    const Vector3d v = Vector3d(0.2, 0.9, -0.3).normalized();
    const DirectionResult r = l.s->solve(v);
    const double cd = -r.drag.force.dot(v) / (M_PI * R * R);
    EXPECT_NEAR(cd, 2.11860991, 2.11860991 * 2e-3) << model;
    EXPECT_LT((r.drag.force - r.drag.force.dot(v) * v).norm(), 1e-3 * cd) << "a sphere has no lift";
  }
}

namespace {

// Two parallel plates: A (side a) at height h above B (side b), both centred on the z axis, two-sided.
struct PlatePair {
  double a = 1.0, b = 2.0, h = 1.0, rs = 0.3, rd = 0.2;
  Mesh mesh() const {
    Mesh m = fx::plate(a, h);
    const Mesh lower = fx::plate(b, 0.0);
    const int o = int(m.v.size());
    m.v.insert(m.v.end(), lower.v.begin(), lower.v.end());
    for (auto f : lower.f) m.f.push_back({f[0] + o, f[1] + o, f[2] + o});
    return m;
  }
  // Analytic lit SRP force and torque for S with S.z > 0 (upper plate's shadow stays on the lower plate's plane).
  std::pair<Vector3d, Vector3d> truth(const Vector3d& S) const {
    const Eigen::Vector2d off = -h * S.head<2>() / S.z();
    auto overlap = [&](double o) { return std::max(0.0, std::min(a / 2 + o, b / 2) - std::max(-a / 2 + o, -b / 2)); };
    const double ox = overlap(off.x()), oy = overlap(off.y());
    // The shadowed rectangle on B: the overlap of the offset square with B, and its centroid.
    auto centre = [&](double o) { return 0.5 * (std::min(a / 2 + o, b / 2) + std::max(-a / 2 + o, -b / 2)); };
    const double shadow = ox * oy;
    const Vector3d moment = a * a * Vector3d(0, 0, h) - shadow * Vector3d(centre(off.x()), centre(off.y()), 0);
    const double area = a * a + b * b - shadow;
    const Vector3d n(0, 0, 1);
    const double c = S.z();
    const Vector3d f = -c * ((1 - rs) * S + (2 * rs * c + 2.0 / 3.0 * rd) * n);  // per unit facet area
    return {area * f, moment.cross(f)};
  }
};

}  // namespace

TEST(SolverValidation, ParallelPlatesShadowWithinDefaultAccuracyAndHonestEstimate) {
  const PlatePair pp;
  Loaded l(fx::model("plates", pp.mesh(), {pp.rs, pp.rd, 2.2}));
  for (const Vector3d d : {Vector3d(0.3, 0.1, 1), Vector3d(-0.2, 0.45, 1), Vector3d(0.7, -0.6, 1), Vector3d(0, 0, 1)}) {
    const Vector3d S = d.normalized();
    const auto [F, T] = pp.truth(S);
    const DirectionResult r = l.s->solve(S);
    const double ef = (r.srp.force - F).norm(), et = (r.srp.torque - T).norm();
    EXPECT_LT(ef, 1e-3 * F.norm()) << S.transpose();
    EXPECT_LE(ef, r.err_srp_force) << "the error estimate must cover the true force error at " << S.transpose();
    EXPECT_LE(et, r.err_srp_torque + 1e-12) << "the error estimate must cover the true torque error at " << S.transpose();
  }
}

// A closed L-shaped prism whose tall arm shadows the short arm's top: exact shadow length h tan(a).
TEST(SolverValidation, LShapedConcaveBody) {
  Mesh m;  // cross-section in x-z, extruded y in [0, 1]; outward winding
  const std::vector<Eigen::Vector2d> poly = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  for (int y = 0; y < 2; ++y)
    for (auto& p : poly) m.v.push_back({p.x(), double(y), p.y()});
  const int N = int(poly.size());
  for (int i = 0; i < N; ++i) {  // side walls: quad (i, i+1) at y=0 and y=1
    const int j = (i + 1) % N;
    m.f.push_back({i, j, j + N});
    m.f.push_back({i, j + N, i + N});
  }
  // End caps: the L split into two rectangles: (0,1,2,3 + 0,3,4,5) fan-free triangulation.
  for (auto tri : std::vector<std::array<int, 3>>{{0, 3, 1}, {1, 3, 2}, {0, 5, 3}, {3, 5, 4}}) {
    m.f.push_back({tri[0], tri[1], tri[2]});
    m.f.push_back({tri[0] + N, tri[2] + N, tri[1] + N});
  }
  const double rs = 0.25, rd = 0.35;
  Loaded l(fx::model("lshape", m, {rs, rd, 2.2}));
  EXPECT_EQ(l.g.open_edges, 0u);
  for (double deg : {10.0, 25.0, 40.0}) {
    const double a = deg * M_PI / 180;
    const Vector3d S(-std::sin(a), 0, std::cos(a));
    // Lit: both tops less the shadow (projected 2cos a - sin a, normal +z) and the -x wall (2 sin a, normal -x).
    const double top = 2 * std::cos(a) - std::sin(a), wall = 2 * std::sin(a);
    auto law = [&](double proj, const Vector3d& n) {
      const double c = n.dot(S);
      return Vector3d(-proj * ((1 - rs) * S + (2 * rs * c + 2.0 / 3.0 * rd) * n));
    };
    const Vector3d F = law(top, {0, 0, 1}) + law(wall, {-1, 0, 0});
    const DirectionResult r = l.s->solve(S);
    EXPECT_LT((r.srp.force - F).norm(), 1e-3 * F.norm()) << deg;
    EXPECT_LE((r.srp.force - F).norm(), r.err_srp_force) << deg;
    EXPECT_NEAR(r.lit_area, 2 * std::cos(a) + std::sin(a), 2e-3) << deg;
  }
}

// A hemispherical bowl lit obliquely shadows part of its own inside: lit cross-section pi R^2 (1 + cos t) / 2.
TEST(SolverValidation, DishShadowsItself) {
  const double R = 0.5;
  Loaded l(fx::model("bowl", fx::bowl(R, 48), {0, 0, 2.2}));
  for (double deg : {0.0, 20.0, 50.0, 80.0}) {
    const double t = deg * M_PI / 180;
    const Vector3d S(std::sin(t), 0, std::cos(t));
    const DirectionResult r = l.s->solve(S);
    const double lit = M_PI * R * R * (1 + std::cos(t)) / 2;
    EXPECT_NEAR(r.lit_area, lit, 3e-3 * lit) << deg;
    // Pure absorber: F = -A_lit S exactly, whatever is shadowed.
    EXPECT_LT((r.srp.force + r.lit_area * S).norm(), 1e-9 * lit) << deg;
  }
}

// Orekit-style invariants: absorber F || -dir, mirror F || -N, and no force where no ray hits.
TEST(SolverValidation, Invariants) {
  const PlatePair pp;
  Loaded absorber(fx::model("inv-abs", pp.mesh(), {0, 0, 2.2}));
  Loaded mirror(fx::model("inv-mirror", fx::plate(1.0, 0.0), {1.0, 0.0, 2.2}));
  for (const Vector3d d : {Vector3d(0.3, 0.1, 1), Vector3d(-1, 0.2, 0.4), Vector3d(0.1, 0.2, -1)}) {
    const Vector3d S = d.normalized();
    const Vector3d F = absorber.s->solve(S).srp.force;
    EXPECT_LT(F.cross(S).norm(), 1e-12 * F.norm());
    EXPECT_LT(F.dot(S), 0.0);
    const Vector3d Fm = mirror.s->solve(S).srp.force;
    const Vector3d n = S.z() > 0 ? Vector3d(0, 0, 1) : Vector3d(0, 0, -1);
    EXPECT_LT(Fm.cross(n).norm(), 1e-12 * Fm.norm());
    EXPECT_LT(Fm.dot(n), 0.0);
  }
  const DirectionResult edge_on = mirror.s->solve(Vector3d(1, 0, 0));
  EXPECT_EQ(edge_on.srp.force.norm(), 0.0);
  EXPECT_EQ(edge_on.drag.force.norm(), 0.0);
  EXPECT_EQ(edge_on.lit_area, 0.0);
}

TEST(SolverValidation, IdenticalResultsForOneAndTwoThreads) {
  const PlatePair pp;
  Loaded l(fx::model("threads", pp.mesh(), {pp.rs, pp.rd, 2.2}));
  const Vector3d S = Vector3d(0.3, 0.1, 1).normalized();
  DirectionResult one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = l.s->solve(S);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = l.s->solve(S);
  }
  EXPECT_EQ(one.rays, two.rays);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(one.srp.force[k], two.srp.force[k]);
    EXPECT_EQ(one.srp.torque[k], two.srp.torque[k]);
    EXPECT_EQ(one.drag.force[k], two.drag.force[k]);
    EXPECT_EQ(one.drag.torque[k], two.drag.torque[k]);
  }
  EXPECT_EQ(one.err_srp_force, two.err_srp_force);
}

// The shadow error must fall as the pixel shrinks; without refinement a straight shadow edge gives order ~1.5.
TEST(SolverValidation, ShadowErrorConvergesWithPixelSize) {
  const PlatePair pp;
  const auto path = fx::model("convergence", pp.mesh(), {pp.rs, pp.rd, 2.2});
  std::vector<double> rms;
  for (double pixel : {0.04, 0.02, 0.01, 0.005}) {
    SolverSettings s;
    s.pixel = pixel;
    s.max_depth = 0;
    Loaded l(path, s);
    double sum = 0;
    int n = 0;
    for (int i = 0; i < 12; ++i) {
      const Vector3d S = Vector3d(0.5 * std::cos(i * 0.9), 0.5 * std::sin(i * 1.7), 1).normalized();
      sum += (l.s->solve(S).srp.force - pp.truth(S).first).squaredNorm();
      ++n;
    }
    rms.push_back(std::sqrt(sum / n));
  }
  const double order = std::log2(rms.front() / rms.back()) / 3.0;
  std::cout << "shadow force error order in pixel size: " << order << "\n";
  EXPECT_GT(order, 1.0);
}
