// Adaptive refinement must be unbiased: on a real mesh with many shadow edges (Aquarius, PyRASE), the adaptive
// result at the default pixel agrees with a converged uniform-pixel result. Uniform jittered pixels are unbiased
// by construction (one stratified sample per pixel), so a fine uniform pass is the truth source here.
#include <gtest/gtest.h>

#include "geometry/geometry.hpp"
#include "geometry/scene.hpp"
#include "solver/solver.hpp"

using namespace facetray;
using Eigen::Vector3d;

namespace {
const std::filesystem::path kAquarius = std::filesystem::path(FACETRAY_TEST_DATA) / "aquarius" / "Aquarius_A.glb";
}

TEST(Refinement, AdaptiveAgreesWithConvergedUniformOnAquarius) {
  const Geometry g = load_geometry(kAquarius);
  SolverSettings adaptive;  // the defaults: pixel R/128, two refinement levels
  SolverSettings uniform;
  uniform.max_depth = 0;
  const Solver a(g, adaptive);
  uniform.pixel = a.scene().radius() / 1024.0;
  const Solver u(g, uniform);
  SolverSettings flat;  // the default pixel without refinement: the phase-1 ray count alone
  flat.max_depth = 0;
  const Solver f(g, flat);
  // Directions with deep self-shadowing (dish, boom and bus shadow one another), not chosen after the fact.
  for (const Vector3d dir : {Vector3d(0.866, 0.0, 0.5), Vector3d(-0.3, 0.8, -0.52)}) {
    const DirectionResult ra = a.solve(dir), ru = u.solve(dir);
    // Deep self-shadowing has long shadow edges: refinement must add rays there, or this test proves nothing.
    EXPECT_GT(ra.rays, 3 * f.solve(dir).rays / 2) << "dir " << dir.transpose();
    const double diff = (ra.srp.force - ru.srp.force).norm(), scale = ru.srp.force.norm();
    // The old rule (a pixel's own sample deciding whether it is refined) was 0.4-0.6 % off here; both passes'
    // own 3-sigma estimates bound the honest difference.
    EXPECT_LT(diff / scale, 2.5e-3) << "dir " << dir.transpose();
    EXPECT_LT(diff, ra.err_srp_force + ru.err_srp_force) << "dir " << dir.transpose();
    const double ddiff = (ra.drag.force - ru.drag.force).norm();
    EXPECT_LT(ddiff / ru.drag.force.norm(), 2.5e-3) << "dir " << dir.transpose();
  }
}
