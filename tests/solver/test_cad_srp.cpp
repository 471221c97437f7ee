// SRP on a STEP sphere converges to the closed form -pi R^2 (1 + 4 rho_d / 9) S as the chord deflection shrinks,
// and the reported error (rays + tessellation, docs/step-iges.md) bounds the true error. OpenCASCADE builds only.
#include <gtest/gtest.h>

#ifdef FACETRAY_TEST_OCCT
#include <cmath>
#include <cstdio>
#include <sstream>

#include "geometry/geometry.hpp"
#include "solver/solver.hpp"
#include "solver_fixtures.hpp"
#include "tests/cad_test_files.hpp"

using namespace facetray;
namespace fx = facetray::fixtures;
using Eigen::Vector3d;

TEST(CadSrp, StepSphereConvergesToTheClosedForm) {
  const double R = 0.5, rho_d = 0.4, pi = 3.14159265358979323846;
  const auto dir = fx::temp_dir("cad-srp");
  namespace cad = facetray::test::cad;
  cad::write(dir / "sphere.step", {{"Ball", cad::sphere(R), std::nullopt, {}, std::nullopt}}, "M");
  const Vector3d S = Vector3d(0.3, -0.5, 0.81).normalized();
  const Vector3d exact = -pi * R * R * (1 + 4 * rho_d / 9) * S;
  // Angular deflection loose (3 rad) so that the chord deflection alone sets the triangles.
  const double deflections[] = {0.02, 0.005, 0.00125};
  double errors[3];
  for (int i = 0; i < 3; ++i) {
    std::ostringstream t;
    t.precision(17);
    t << "units = \"m\"\n[materials.white]\ndiffuse = " << rho_d << "\n[[components]]\nname = \"ball\"\n"
      << "mesh = \"sphere.step\"\nmaterial = \"white\"\ntessellation = { linear = " << deflections[i]
      << ", angular = 3.0 }\n";
    fx::write_text(dir / "model.toml", t.str());
    const Geometry g = load_geometry(dir / "model.toml");
    SolverSettings s;
    s.method = SolverMethod::exact_sum;  // convex: the exact facet sum, nothing to shadow
    s.pixel = R / 64;
    s.tolerance = 0;
    const Solver solver(g, s);
    const DirectionResult r = solver.solve(S);
    errors[i] = (r.srp.force - exact).norm();
    std::printf("deflection %.5f m: %zu triangles, |F - F_exact| = %.3e m^2 (%.2e relative), reported error %.3e, "
                "tessellation_area %.3e m^2\n",
                deflections[i], g.size(), errors[i], errors[i] / exact.norm(), r.err_srp_force, r.tessellation_area);
    EXPECT_GT(r.tessellation_area, 0.0);
    EXPECT_DOUBLE_EQ(r.tessellation_area, g.tessellation_area);
    EXPECT_GE(r.err_srp_force, errors[i]) << "the reported error must bound the true one";
    // An inscribed polyhedron of chord deflection d loses about d / R of its projected area; 2 d / R bounds it.
    EXPECT_LT(errors[i], 2 * deflections[i] / R * exact.norm());
  }
  // Four times finer each time: the error falls about as the deflection does (fourfold).
  EXPECT_LT(errors[1], errors[0] / 2);
  EXPECT_LT(errors[2], errors[1] / 2);
  EXPECT_LT(errors[2], 5e-3 * exact.norm());
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
}

#endif  // FACETRAY_TEST_OCCT
