// The attitude samples through the solver (docs/sample-spacecraft.md): the shuttlecock's drag torque vanishes at its
// trim and restores in pitch and yaw with the symmetry the design has; each CubeSail RCD strip switched on adds the
// torque of its documented sign, and its size matches the facet law at normal incidence.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "geometry/geometry.hpp"
#include "samples/attitude_samples.hpp"
#include "solver/solver.hpp"

using namespace facetray;
using Eigen::Vector3d;
namespace fs = std::filesystem;

namespace {

Geometry load_sample(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("facetray-test-attsolve-" + name + "-" + std::to_string(::getpid()));
  const fs::path model = write_named_sample(name, dir, SampleOptions{}, true);
  Geometry g = load_geometry(model);
  fs::remove_all(dir);  // the geometry is in memory
  return g;
}

}  // namespace

TEST(AttitudeSampleSolver, ShuttlecockIsTrimmedAtPlusXAndRestoresInPitchAndYaw) {
  const Geometry g = load_sample("shuttlecock");
  const Solver solver(g, settings_from_model(g.spec));
  const DirectionResult trim = solver.solve(Vector3d::UnitX());
  const double scale = trim.drag.force.norm() * 0.35;  // |F| times the model's half length: a torque scale, m^3
  EXPECT_LT(trim.drag.torque.norm(), 1e-9 * scale) << trim.drag.torque.transpose();
  const double th = 3.0 * std::numbers::pi / 180;
  // The flow turned toward +z (body pitched nose-down relative to it): the nose must come back toward +z, a
  // rotation about -y; toward +y, about +z.
  const DirectionResult pitch = solver.solve(Vector3d(std::cos(th), 0, std::sin(th)));
  const DirectionResult pitch_m = solver.solve(Vector3d(std::cos(th), 0, -std::sin(th)));
  const DirectionResult yaw = solver.solve(Vector3d(std::cos(th), std::sin(th), 0));
  EXPECT_LT(pitch.drag.torque.y(), -0.01 * scale);
  EXPECT_GT(yaw.drag.torque.z(), 0.01 * scale);
  // Mirror symmetry z -> -z flips the pitch torque; the four-fold symmetry makes yaw stiffness equal pitch's.
  const double tol = 4 * pitch.err_drag_torque + 1e-9 * scale;
  EXPECT_NEAR(pitch.drag.torque.y(), -pitch_m.drag.torque.y(), tol);
  EXPECT_NEAR(pitch.drag.torque.y(), -yaw.drag.torque.z(), tol);
  EXPECT_LT(std::abs(pitch.drag.torque.x()) + std::abs(pitch.drag.torque.z()), 0.01 * std::abs(pitch.drag.torque.y()));
}

TEST(AttitudeSampleSolver, CubeSailStripsSwitchedOnTurnAboutTheirDocumentedAxes) {
  const Geometry g = load_sample("cubesail");
  SolverSettings settings = settings_from_model(g.spec);
  settings.basis = true;
  const Solver solver(g, settings);
  const DirectionResult r = solver.solve(Vector3d::UnitX());  // the Sun on the sail normal
  const double arm = 2.375, area = 1.0;
  // All strips off: the symmetric sail has no SRP torque about its centre-of-mass axis, to the sampling noise of
  // the shadow on the hidden bus (3e-5 m^3 measured; 1e-4 of one strip's switching torque, 1.35 m^3).
  EXPECT_LT(r.srp.torque.norm(), 1e-6 * r.srp.force.norm() * 2.5) << r.srp.torque.transpose();
  const RcdDesign d = cubesail_rcd_design();
  const std::pair<const char*, Vector3d> strips[] = {
      {"rcd_py", Vector3d(0, 0, 1)}, {"rcd_my", Vector3d(0, 0, -1)},
      {"rcd_pz", Vector3d(0, -1, 0)}, {"rcd_mz", Vector3d(0, 1, 0)}};
  for (const auto& [material, axis] : strips) {
    const int m = g.spec.material_index(material);
    ASSERT_GE(m, 0) << material;
    const MaterialBasis& b = r.basis[m];
    // Linear in the coefficients: switching on changes the torque by d(rho_s) T_s + d(rho_d) T_d.
    const Vector3d dT =
        (d.on_specular - d.off_specular) * b.specular.torque + (d.on_diffuse - d.off_diffuse) * b.diffuse.torque;
    // Facet law at normal incidence (docs/physics.md): the push is P A (1 + rho_s + 2/3 rho_d) along -X, so the
    // extra torque per unit P is A (d rho_s + 2/3 d rho_d) arm.
    const double expected = area * ((d.on_specular - d.off_specular) + 2.0 / 3.0 * (d.on_diffuse - d.off_diffuse)) * arm;
    EXPECT_NEAR(dT.dot(axis), expected, 0.01 * expected) << material;
    EXPECT_LT((dT - dT.dot(axis) * axis).norm(), 1e-6 * expected) << material;
    // And that is the torque cubesail_rcd_design sized its gains for, once multiplied by P = 1361 / c.
    EXPECT_NEAR(dT.dot(axis) * 1361.0 / 299792458.0, d.torque, 0.01 * d.torque) << material;
  }
}
