// The two ray methods and what they share (docs/solver.md, "Two ray methods"): the footprint that keeps rays off
// empty sky, the first-layer walk of the first-hit method, and the automatic choice between the methods. Checked
// on the real meshes (Aquarius, LRO) and the sample spacecraft as well as on shapes with closed forms.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "geometry/geometry.hpp"
#include "samples/sample.hpp"
#include "geometry/scene.hpp"
#include "solver/exposed_sides.hpp"
#include "solver/footprint.hpp"
#include "solver/ray_frame.hpp"
#include "solver/ray_pass.hpp"
#include "solver/solver.hpp"
#include "real_models.hpp"
#include "solver_fixtures.hpp"

using namespace facetray;
namespace fx = facetray::fixtures;
namespace fs = std::filesystem;
using Eigen::Vector3d;

namespace {

Geometry mesh(const std::string& name) { return fx::real_mesh(name); }

const Vector3d kDirs[] = {Vector3d(0, 0, 1), Vector3d(1, 0, 0), Vector3d(0.3, -0.5, 0.81).normalized(),
                          Vector3d(-0.62, 0.55, -0.56).normalized()};

}  // namespace

// Culling by the footprint only ever drops rays that would miss: the pass's sums are bit for bit those of the
// pass that casts every pixel of the disc, for both methods and with refinement, while it casts fewer rays.
TEST(RayMethods, FootprintDropsOnlyRaysThatMiss) {
  for (const std::string name : {"aquarius", "lro", "sample"}) {
    const Geometry g = mesh(name);
    const Scene scene(g);
    const Footprint footprint(g);
    const physics::DragEnvironment env = physics::resolve_drag(g.spec.drag, g.spec.file.string());
    for (RayMethod method : {RayMethod::first_hit, RayMethod::shadow_correction})
      for (const Vector3d& d : kDirs) {
        RayPassInput in;
        in.scene = &scene;
        in.env = &env;
        in.method = method;
        in.dir = d;
        in.pixel = scene.radius() / 96;
        in.max_depth = 2;
        in.seed = 7;
        const RayPassResult all = ray_pass(in);
        in.footprint = &footprint;
        const RayPassResult culled = ray_pass(in);
        ASSERT_EQ(all.sum.size(), culled.sum.size());
        for (size_t m = 0; m < all.sum.size(); ++m) EXPECT_EQ(all.sum[m], culled.sum[m]) << name << " value " << m;
        EXPECT_LT(culled.rays, all.rays) << name << " " << d.transpose();
      }
  }
}

// A box's footprint mask covers every packet its shadow touches (the projected corners' hull), and rules out
// packets well away from it.
TEST(RayMethods, FootprintMaskCoversTheProjectedBox) {
  const Geometry g = load_geometry(fx::model("fp-box", fx::box({-0.5, -0.2, -0.1}, {0.5, 0.2, 0.1})));
  const Scene scene(g);
  const Footprint footprint(g);
  for (const Vector3d& d : kDirs) {
    const rays::Frame f = rays::make_frame(scene, d, scene.radius() / 64, 0);
    std::vector<uint8_t> mask;
    footprint.mask(f, mask);
    const int m = rays::packets_per_side(f);
    ASSERT_EQ(mask.size(), size_t(m) * m);
    size_t inside = 0, marked = 0;
    for (int j = 0; j < f.n; ++j)
      for (int i = 0; i < f.n; ++i) {
        // Pixel centre against the projected box: inside if some point of the box projects there (a point on
        // the ray through the centre lies in the box), tested by sampling the ray's segment through the disc.
        const Vector3d o = f.origin0 + (-f.half + (i + 0.5) * f.pixel) * f.u + (-f.half + (j + 0.5) * f.pixel) * f.w;
        bool hits = false;
        for (int s = 0; s <= 400 && !hits; ++s) {
          const Vector3d p = o - f.dir * (f.tfar * s / 400.0);
          hits = std::abs(p.x()) <= 0.5 && std::abs(p.y()) <= 0.2 && std::abs(p.z()) <= 0.1;
        }
        const bool on = mask[size_t(j / 4) * m + size_t(i / 4)] != 0;
        if (hits) {
          ++inside;
          EXPECT_TRUE(on) << "pixel " << i << ", " << j << " sees the box but its packet is ruled out";
        }
        marked += on;
      }
    EXPECT_GT(inside, 0u);
    EXPECT_LT(double(marked), 0.8 * double(f.n) * f.n) << "a box filling a fraction of the disc leaves sky out";
  }
}

// The first-hit walk stops one layer behind the first surface, yet reports every face of that layer: on
// Aquarius, whose CAD export carries duplicated faces and 60-deep stacks, the set of triangles within
// Frame::layer_t of the nearest hit is exactly the one the all-hits walk finds, ray for ray.
TEST(RayMethods, FirstLayerIsTheAllHitsWalksFirstLayer) {
  const Geometry g = mesh("aquarius");
  const Scene scene(g);
  size_t rays_hit = 0, coincident = 0, fewer = 0, total_first = 0, total_all = 0;
  // Axis directions: Aquarius's duplicated faces are axis-aligned panels, which these rays meet face on.
  for (const Vector3d& d : {Vector3d(0, 0, 1), Vector3d(1, 0, 0), Vector3d(0, 1, 0), Vector3d(0, 0, -1),
                            Vector3d(-1, 0, 0), Vector3d(0, -1, 0), Vector3d(0.3, -0.5, 0.81).normalized()}) {
    const rays::Frame f = rays::make_frame(scene, d, scene.radius() / 128, 0);
    std::array<rays::RayHits, 16> first, all;
    std::array<Vector3d, 16> o1, o2;
    auto layer = [&](const rays::RayHits& r) {
      std::set<uint32_t> s;
      if (r.h.empty()) return s;
      float nearest = r.h[0].t;
      for (const auto& x : r.h) nearest = std::min(nearest, x.t);
      for (const auto& x : r.h)
        if (double(x.t) - double(nearest) < f.layer_t) s.insert(x.prim);
      return s;
    };
    for (size_t t = 0; t < size_t(f.tiles_x) * f.tiles_x; ++t)
      rays::for_each_packet(f, t, nullptr, [&](const rays::Cell* cells, const int*, int count) {
        rays::cast_first_layer(scene.get(), f, cells, count, true, first.data(), o1.data());
        rays::cast_all_hits(scene.get(), f, cells, count, true, all.data(), o2.data());
        for (int l = 0; l < count; ++l) {
          ASSERT_EQ(o1[l], o2[l]);
          const std::set<uint32_t> a = layer(first[l]), b = layer(all[l]);
          EXPECT_EQ(a, b);
          rays_hit += !b.empty();
          coincident += b.size() > 1;
          fewer += first[l].h.size() < all[l].h.size();
          total_first += first[l].h.size();
          total_all += all[l].h.size();
        }
      });
  }
  std::cout << rays_hit << " rays hit, " << coincident << " of them first on coincident faces\n";
  // Aquarius's duplicates lie mostly inside (2 of 69,109 first layers here hold two faces); the tie rule itself is
  // tested on coincident plates (test_stacks_and_coincident.cpp, CoincidentCopiesAreLitOnce, every method).
  EXPECT_GT(coincident, 0u) << "the rays must meet a coincident first layer for this test to mean anything";
  EXPECT_GT(fewer, rays_hit / 2) << "the walk must stop early on most rays";
  EXPECT_LT(3 * total_first, total_all) << "Aquarius's stacks are deep: the first layer is a small part of them";
}

// On convex bodies nothing is hidden, so the automatic choice takes the exact sum; both methods are held to the
// closed form. Box faces i facing S (c_i = n_i . S > 0): F = -sum A_i c_i [(1 - rho_s) S + (2 rho_s c_i +
// 2/3 rho_d) n_i] (Wertz 1978), flat-plate drag -C_D sum A_i c_i S.
TEST(RayMethods, ConvexBodyExactSumAndFirstHitAgree) {
  const fs::path model = fx::model("convex-box", fx::box({-0.5, -0.3, -0.2}, {0.5, 0.3, 0.2}), {0.2, 0.3, 2.2});
  const Geometry g = load_geometry(model);
  SolverSettings a, f;
  a.tolerance = f.tolerance = 1e-3;
  f.method = SolverMethod::first_hit;
  const Solver automatic(g, a), first(g, f);
  for (const Vector3d& d : kDirs) {
    const Vector3d S = (d + Vector3d(0.1, 0.2, 0.05)).normalized();
    const DirectionResult ra = automatic.solve(S), rf = first.solve(S);
    EXPECT_EQ(ra.method, SolverMethod::exact_sum) << S.transpose();
    EXPECT_EQ(rf.method, SolverMethod::first_hit);
    const double area[3] = {0.6 * 0.4, 1.0 * 0.4, 1.0 * 0.6};
    double proj = 0;
    Vector3d srp = Vector3d::Zero();
    for (int a = 0; a < 3; ++a) {
      const Vector3d n = Vector3d::Unit(a) * (S[a] > 0 ? 1.0 : -1.0);
      const double c = std::abs(S[a]);
      proj += area[a] * c;
      srp -= area[a] * c * ((1 - 0.2) * S + (2 * 0.2 * c + 2.0 / 3.0 * 0.3) * n);
    }
    const Vector3d drag = -2.2 * proj * S;
    EXPECT_NEAR(ra.lit_area, proj, 1e-12 * proj);
    EXPECT_LT((ra.srp.force - srp).norm(), 1e-12 * srp.norm()) << S.transpose();
    EXPECT_LT((ra.drag.force - drag).norm(), 1e-12 * drag.norm()) << S.transpose();
    EXPECT_NEAR(rf.lit_area, proj, 2e-3 * proj);
    EXPECT_LE((rf.srp.force - srp).norm(), rf.err_srp_force) << S.transpose();
    EXPECT_LE((rf.drag.force - drag).norm(), rf.err_drag_force) << S.transpose();
    EXPECT_LE((rf.srp.force - srp).norm(), 1e-3 * srp.norm()) << S.transpose();
  }
}

// Sentman drag loads the lee sides too, which no ray meets: the first-hit method adds them as a whole-area sum,
// so on a convex body it agrees with the exact sum (which holds the whole body) within its error.
TEST(RayMethods, FirstHitKeepsSentmanLeeSides) {
  const fs::path model = fx::model("convex-sentman", fx::uv_sphere(0.5, 24), {},
                                   "[drag]\nmodel = \"sentman\"\nspeed_ratio = 3.0\ntemperature = 1000.0\n");
  const Geometry g = load_geometry(model);
  SolverSettings e, f;
  e.tolerance = f.tolerance = 1e-3;
  e.method = SolverMethod::exact_sum;
  f.method = SolverMethod::first_hit;
  const Solver exact(g, e), first(g, f);
  for (const Vector3d& d : kDirs) {
    const DirectionResult re = exact.solve(d), rf = first.solve(d);
    EXPECT_LE((rf.drag.force - re.drag.force).norm(), std::max(rf.err_drag_force, 1e-3 * re.drag.force.norm()))
        << d.transpose();
    // At s = 3 the lee sides carry a sizeable share: leaving them out would be far off.
    std::vector<double> lee(Accumulator::size(false, g.spec.materials.size()), 0.0);
    sum_groups(group_exposed_sides(g), g.spec.materials, false,
               physics::resolve_drag(g.spec.drag, g.spec.file.string()), d, false, lee.data(), true);
    EXPECT_GT(Vector3d(lee[Accumulator::kDragF], lee[Accumulator::kDragF + 1], lee[Accumulator::kDragF + 2]).norm(),
              0.02 * re.drag.force.norm());
  }
}

// The automatic choice on the real meshes: Aquarius hides most of its exposed area behind its first surface
// (MLI layers, internal parts, duplicated shells: 3.5 to 4.9 times the lit area over 16 directions), so it goes
// first-hit; the sample spacecraft (1.04 to 1.37) keeps the exact sum.
TEST(RayMethods, AutomaticChoiceFollowsHiddenArea) {
  const Geometry g = mesh("aquarius");
  const Solver solver(g, SolverSettings{});
  std::vector<SideGroup> groups = group_exposed_sides(g);
  const FacingArea facing(groups);
  for (const Vector3d& d : kDirs) {
    const DirectionResult r = solver.solve(d);
    // The binned facing area against the exact sum of A max(n . d, 0) over the groups: within a few per cent.
    double exact = 0;
    for (const SideGroup& s : groups) exact += s.area * std::max(0.0, s.normal.dot(d));
    EXPECT_NEAR(facing(d), exact, 0.03 * exact) << d.transpose();
    EXPECT_EQ(r.method, SolverMethod::first_hit) << d.transpose();
    EXPECT_GT(exact, 2.0 * r.lit_area) << "Aquarius hides at least as much exposed area as it shows";
  }
}

TEST(RayMethods, AutomaticChoiceKeepsTheExactSumOnTheSample) {
  const Geometry g = mesh("sample");
  const Solver solver(g, settings_from_model(g.spec));
  for (const Vector3d& d : kDirs) EXPECT_EQ(solver.solve(d).method, SolverMethod::exact_sum) << d.transpose();
}
