// The [rays] contract (docs/model-format.md, docs/solver.md "Accuracy settings"): which settings a model and the
// command line's overrides give, and what a tolerance that cannot be met reports.
#include <gtest/gtest.h>

#include "geometry/geometry.hpp"
#include "solver/solver.hpp"
#include "solver_fixtures.hpp"

using namespace facetray;
namespace fx = facetray::fixtures;

TEST(Settings, ModelAndOverridesFollowTheDocumentedRules) {
  ModelSpec spec;
  // Nothing set anywhere: the default tolerance, searched from R/64 (pixel 0).
  SolverSettings s = settings_from_model(spec);
  EXPECT_EQ(s.tolerance, 3e-3);
  EXPECT_EQ(s.pixel, 0.0);
  EXPECT_EQ(s.max_depth, 2);
  // A pixel alone, in the model or on the command line, is a fixed pixel.
  spec.rays.pixel = 0.02;
  s = settings_from_model(spec);
  EXPECT_EQ(s.tolerance, 0.0);
  EXPECT_EQ(s.pixel, 0.02);
  spec.rays.pixel.reset();
  s = settings_from_model(spec, {.pixel = 0.01});
  EXPECT_EQ(s.tolerance, 0.0);
  EXPECT_EQ(s.pixel, 0.01);
  // With a tolerance in the model, a pixel override is where its search starts.
  spec.rays.tolerance = 1e-3;
  s = settings_from_model(spec, {.pixel = 0.01});
  EXPECT_EQ(s.tolerance, 1e-3);
  EXPECT_EQ(s.pixel, 0.01);
  // Overrides win over the model.
  spec.rays.max_depth = 4;
  s = settings_from_model(spec, {.tolerance = 5e-4, .max_depth = 1});
  EXPECT_EQ(s.tolerance, 5e-4);
  EXPECT_EQ(s.max_depth, 1);
}

// A tolerance the memory budget cannot reach: the result says so, and its error is the estimate reached, above
// the target. Without a tolerance the flag is always true.
TEST(Settings, UnreachableToleranceIsReported) {
  fx::Mesh m = fx::plate(1.0, 0.0);  // a plate shadowing a smaller one below it: an edge to refine
  const fx::Mesh below = fx::plate(0.6, -0.3, 0.2, 0.1);
  for (const auto& f : below.f) m.f.push_back({f[0] + int(m.v.size()), f[1] + int(m.v.size()), f[2] + int(m.v.size())});
  m.v.insert(m.v.end(), below.v.begin(), below.v.end());
  const Geometry g = load_geometry(fx::model("unmet", m, {0, 0, 2.2}, "", true));
  SolverSettings s;
  s.tolerance = 1e-6;
  s.max_pass_bytes = 4e6;  // the finest pixel whose arrays fit 4 MB
  const DirectionResult r = Solver(g, s).solve(Eigen::Vector3d(0.3, 0.2, 0.9));
  EXPECT_FALSE(r.tolerance_met);
  EXPECT_GT(r.err_srp_force, s.tolerance * r.srp.force.norm());
  SolverSettings fixed;
  EXPECT_TRUE(Solver(g, fixed).solve(Eigen::Vector3d(0.3, 0.2, 0.9)).tolerance_met);
}
