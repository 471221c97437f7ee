// What CAD exports carry and boxes hide: deep stacks of surfaces along one ray, coincident (duplicated) faces,
// shared edges hit exactly, and closed parts inside closed parts. Every expected value is geometry: an opaque
// surface stops the light once, so lit_area is the cross-section of the union of what the rays meet, and a black
// absorber's SRP force is exactly -lit_area * S.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <set>
#include <sstream>

#include "geometry/coincident_faces.hpp"
#include "geometry/geometry.hpp"
#include "geometry/scene.hpp"
#include "solver/ray_frame.hpp"
#include "solver/solver.hpp"
#include "solver_fixtures.hpp"

using namespace facetray;
namespace fx = facetray::fixtures;
using Eigen::Vector3d;
using fx::Mesh;

namespace {

// Every rule below holds for both ray methods, and for the automatic choice between them.
const SolverMethod kMethods[] = {SolverMethod::exact_sum, SolverMethod::first_hit, SolverMethod::automatic};

struct Part {
  std::string name;
  Mesh mesh;
  std::string material = "black";
};

// A model of several components (one OBJ each), materials black and mirror (rho_s = 1), open parts two-sided.
std::filesystem::path parts_model(const std::string& name, const std::vector<Part>& parts) {
  const auto dir = fx::temp_dir(name);
  std::ostringstream t;
  t << "name = \"" << name << "\"\nunits = \"m\"\n\n[materials.black]\nspecular = 0\ndiffuse = 0\n\n"
    << "[materials.mirror]\nspecular = 1\ndiffuse = 0\n\n";
  for (const Part& p : parts) {
    fx::write_text(dir / (p.name + ".obj"), p.mesh.obj());
    t << "[[components]]\nname = \"" << p.name << "\"\nmesh = \"" << p.name << ".obj\"\nmaterial = \"" << p.material
      << "\"\n\n";
  }
  fx::write_text(dir / "model.toml", t.str());
  return dir / "model.toml";
}

struct Loaded {
  Geometry g;
  std::unique_ptr<Solver> s;
  Loaded(const std::filesystem::path& model, SolverSettings settings = {}) : g(load_geometry(model)) {
    s = std::make_unique<Solver>(g, settings);
  }
};

Mesh merge(const std::vector<Mesh>& ms) {
  Mesh out;
  for (const Mesh& m : ms) {
    const int base = int(out.v.size());
    out.v.insert(out.v.end(), m.v.begin(), m.v.end());
    for (auto f : m.f) out.f.push_back({f[0] + base, f[1] + base, f[2] + base});
  }
  return out;
}

// A unit square plate at height z split along its other diagonal: the same surface, another triangulation.
Mesh plate_other_diagonal(double z) {
  Mesh m;
  m.v = {{-0.5, -0.5, z}, {0.5, -0.5, z}, {0.5, 0.5, z}, {-0.5, 0.5, z}};
  m.f = {{0, 1, 3}, {1, 2, 3}};
  return m;
}

}  // namespace

// 40 unit plates 1 cm apart, one behind the other, as one open component (two-sided). Seen along an axis only
// the first is lit; tilted by a about y, the union of their projections is 1 x (cos a + 39 d sin a). The 39
// shadowed plates share one outline, so their ray-estimated areas err together: the error at a given pixel is
// about 39 times one plate's, and a tolerance asks for the pixel that meets 1e-3. Both ray methods; the
// automatic choice must see that 40 times the lit area faces the Sun and take the first-hit method.
TEST(StacksAndCoincident, FortyParallelPlatesOnlyTheFirstIsLit) {
  std::vector<Mesh> plates;
  const double d = 0.01;
  for (int i = 0; i < 40; ++i) plates.push_back(fx::plate(1.0, i * d));
  for (SolverMethod method : {SolverMethod::exact_sum, SolverMethod::automatic}) {
    Loaded l(fx::model("forty", merge(plates), {0, 0, 2.2}, "[rays]\ntolerance = 1e-3\n", true),
             [method] {
               SolverSettings s;
               s.tolerance = 1e-3;
               s.method = method;
               return s;
             }());
    for (double deg : {0.0, 20.0, 50.0}) {
      const double a = deg * M_PI / 180;
      const Vector3d S(std::sin(a), 0, std::cos(a));
      const double lit = std::cos(a) + 39 * d * std::sin(a);
      const DirectionResult r = l.s->solve(S);
      if (method == SolverMethod::exact_sum) {
        EXPECT_GE(r.deepest_stack, 40u) << deg;  // every plate's hit reached the solver
      } else {
        EXPECT_EQ(r.method, SolverMethod::first_hit) << deg;
      }
      EXPECT_TRUE(r.tolerance_met) << deg;
      EXPECT_NEAR(r.lit_area, lit, 1e-3 * lit) << deg;
      EXPECT_LE((r.srp.force + lit * S).norm(), r.err_srp_force) << deg;
      EXPECT_LT((r.srp.force + r.lit_area * S).norm(), 1e-9) << deg;
      // Flat-plate drag on the windward projection: -C_D * lit * v.
      EXPECT_NEAR((r.drag.force + 2.2 * lit * S).norm(), 0.0, 2.2 * 1e-3 * lit) << deg;
      EXPECT_LE((r.drag.force + 2.2 * lit * S).norm(), r.err_drag_force) << deg;
    }
  }
}

// Two and three coincident copies of a plate, as separate components and inside one component, also with the
// other triangulation: the light stops once, so lit_area is one plate's projection. Which copy takes the light
// is the model's order (the lowest triangle index): the first copy, a mirror, gives the mirror force.
TEST(StacksAndCoincident, CoincidentCopiesAreLitOnce) {
  for (int copies : {2, 3}) {
    std::vector<Part> parts;
    for (int i = 0; i < copies; ++i)
      parts.push_back({"copy" + std::to_string(i), i % 2 ? plate_other_diagonal(0.0) : fx::plate(1.0, 0.0),
                       i == 0 ? "mirror" : "black"});
    std::vector<Mesh> same;
    for (const Part& p : parts) same.push_back(p.mesh);
    for (SolverMethod method : kMethods) {
      SolverSettings settings;
      settings.method = method;
      Loaded sep(parts_model("coincident" + std::to_string(copies), parts), settings);
      Loaded one(fx::model("coincident-one" + std::to_string(copies), merge(same), {0, 0, 2.2}, "", true), settings);
      for (const Vector3d d : {Vector3d(0, 0, 1), Vector3d(0.3, -0.2, 0.9), Vector3d(-0.5, 0.6, 0.4),
                               Vector3d(0.2, 0.1, -0.8)}) {
        const Vector3d S = d.normalized();
        const double c = std::abs(S.z());
        const Vector3d n(0, 0, S.z() > 0 ? 1 : -1);
        const DirectionResult rs = sep.s->solve(S), ro = one.s->solve(S);
        // Ray-estimated shadow of the copies behind the first: within 0.2 % and within the reported error.
        EXPECT_NEAR(rs.lit_area, c, 2e-3 * c) << copies << " components at " << S.transpose();
        EXPECT_NEAR(ro.lit_area, c, 2e-3 * c) << copies << " copies in one component at " << S.transpose();
        // The mirror copy takes the light: F = -2 A c^2 n (Wertz; rho_s = 1).
        const Vector3d mirror = -2 * c * c * n, black = -c * S;
        EXPECT_LT((rs.srp.force - mirror).norm(), 2e-3 * mirror.norm()) << copies << " at " << S.transpose();
        EXPECT_LE((rs.srp.force - mirror).norm(), rs.err_srp_force) << copies << " at " << S.transpose();
        EXPECT_LT((ro.srp.force - black).norm(), 2e-3 * black.norm()) << copies << " black at " << S.transpose();
        EXPECT_LE((ro.srp.force - black).norm(), ro.err_srp_force) << copies << " black at " << S.transpose();
      }
    }
  }
}

// Rays through a shared edge report both triangles at one distance. Without jitter, pixel centres on the
// diagonal of a plate lying behind another hit both triangles of its split: the surface must count once. The
// pixel, 1/40 m, puts an even number of centres across the model and none on the plates' outline, so 1,600
// centres fall on each plate and the ray estimate of the lower one is exactly its area.
TEST(StacksAndCoincident, SharedEdgeHitExactlyCountsOnce) {
  for (SolverMethod method : kMethods) {
    Loaded l(fx::model("edge", merge({fx::plate(1.0, 0.0), fx::plate(1.0, -0.3)}), {0, 0, 2.2}, "", true),
             [method] {
               SolverSettings s;
               s.pixel = 1.0 / 40;
               s.jitter = false;
               s.adaptive = false;
               s.method = method;
               return s;
             }());
    const DirectionResult r = l.s->solve(Vector3d(0, 0, 1));
    EXPECT_NEAR(r.lit_area, 1.0, 1e-12) << to_string(method);
    EXPECT_LT((r.srp.force + Vector3d(0, 0, 1)).norm(), 1e-12) << to_string(method);
  }
}

// A closed box inside a closed box: the inner one is dark, so every value is the outer box's alone.
TEST(StacksAndCoincident, ClosedBoxInsideClosedBoxIsDark) {
  for (SolverMethod method : kMethods) {
    SolverSettings settings;
    settings.method = method;
    Loaded l(parts_model("boxinbox", {{"outer", fx::box({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5})},
                                      {"inner", fx::box({-0.2, -0.3, -0.1}, {0.3, 0.2, 0.25})}}),
             settings);
    for (const Vector3d d : {Vector3d(1, 0, 0), Vector3d(0.3, -0.5, 0.8), Vector3d(-0.7, -0.2, -0.4)}) {
      const Vector3d S = d.normalized();
      const double lit = S.cwiseAbs().sum();  // unit cube cross-section
      const DirectionResult r = l.s->solve(S);
      EXPECT_NEAR(r.lit_area, lit, 2e-3 * lit) << S.transpose() << " " << to_string(method);
      EXPECT_LE((r.srp.force + lit * S).norm(), r.err_srp_force) << S.transpose() << " " << to_string(method);
      EXPECT_LT((r.srp.force + r.lit_area * S).norm(), 1e-9) << S.transpose() << " " << to_string(method);
    }
  }
}

// The coincident-face finder (geometry, plane hashing and clipping) against rays on the real Aquarius mesh: two
// distinct triangles that one ray meets at the same distance, both away from their edges and with parallel
// normals, overlap there, so every such pair must be among the pairs the finder reports. Two methods that share
// nothing but the mesh.
TEST(StacksAndCoincident, AquariusCoincidentPairsSeenByRaysAreFound) {
  const Geometry g = load_geometry(std::filesystem::path(FACETRAY_TEST_DATA) / "aquarius" / "Aquarius_A.glb");
  const CoincidenceReport report = find_coincident_faces(g);
  const std::set<std::pair<uint32_t, uint32_t>> found(report.pair_list.begin(), report.pair_list.end());
  EXPECT_EQ(found.size(), report.pairs);
  const Scene scene(g);
  std::set<std::pair<uint32_t, uint32_t>> seen;
  for (const Vector3d d : {Vector3d(0, 0, 1), Vector3d(1, 0, 0), Vector3d(0.3, -0.5, 0.81).normalized()}) {
    const rays::Frame f = rays::make_frame(scene, d, scene.radius() / 256, 0);
    std::array<rays::RayHits, 16> hits;
    std::array<Vector3d, 16> origin;
    for (size_t t = 0; t < size_t(f.tiles_x) * f.tiles_x; ++t)
      rays::for_each_packet(f, t, nullptr, [&](const rays::Cell* cells, const int*, int count) {
        rays::cast_all_hits(scene.get(), f, cells, count, false, hits.data(), origin.data());
        for (int l = 0; l < count; ++l)
          for (const auto& a : hits[l].h)
            for (const auto& b : hits[l].h)
              if (a.prim < b.prim && !a.edge && !b.edge && std::abs(double(a.t) - double(b.t)) < 1e-7 * f.radius &&
                  std::abs(g.normal(a.prim).dot(g.normal(b.prim))) > 1.0 - 1e-13)
                seen.insert({a.prim, b.prim});
      });
  }
  EXPECT_GT(seen.size(), 100u) << "the rays must meet Aquarius's duplicated faces for this test to mean anything";
  size_t missing = 0;
  for (const auto& p : seen) missing += !found.count(p);
  EXPECT_EQ(missing, 0u) << "of " << seen.size() << " coincident pairs the rays met";
}
