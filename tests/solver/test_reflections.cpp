// Multiple reflections ([rays] bounces, diffuse_samples) against closed forms: mirror grooves, a periscope, a
// corner cube, a lone plate, a diffuse view factor, and the settings the chains refuse.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <sstream>
#include <tuple>
#include <vector>

#include "geometry/geometry.hpp"
#include "solver/solver.hpp"
#include "chain_fixtures.hpp"
#include "solver_fixtures.hpp"
#include "tables/input_error.hpp"

using namespace facetray;
namespace fx = facetray::fixtures;
using fx::Mesh;
using Eigen::Vector3d;
using fx::chains;
using fx::energy_sum;

namespace {

const double kSqrt2 = std::numbers::sqrt2, kSqrt3 = std::numbers::sqrt3;

struct Part {
  std::string name;
  Mesh mesh;
  std::string material, back_material;  // back_material "" = none (an open mesh is two-sided anyway)
};

// A model of several components, each its own OBJ, with the [materials] tables given as TOML text.
std::filesystem::path write_model(const std::string& name, const std::string& materials,
                                  const std::vector<Part>& parts, const std::string& extra = "") {
  const auto dir = fx::temp_dir("reflect-" + name);
  std::ostringstream t;
  t << "name = \"" << name << "\"\nunits = \"m\"\n" << extra << "\n" << materials << "\n";
  for (const Part& p : parts) {
    fx::write_text(dir / (p.name + ".obj"), p.mesh.obj());
    t << "[[components]]\nname = \"" << p.name << "\"\nmesh = \"" << p.name << ".obj\"\nmaterial = \"" << p.material
      << "\"\n" << (p.back_material.empty() ? "" : "back_material = \"" + p.back_material + "\"\n") << "\n";
  }
  fx::write_text(dir / "model.toml", t.str());
  return dir / "model.toml";
}

const char* const kMirror = "[materials.mirror]\nspecular = 1.0\ndiffuse = 0.0\n";
const char* const kBlack = "[materials.black]\nspecular = 0.0\ndiffuse = 0.0\n";

// Howell, "A Catalog of Radiation Heat Transfer Configuration Factors", C-14: two rectangles of common length l
// sharing an edge at 90 deg, from the one of width w (W = w/l) to the one of height h (H = h/l).
double view_factor_c14(double W, double H) {
  const double W2 = W * W, H2 = H * H, s = std::sqrt(W2 + H2);
  const double log_arg = (1 + W2) * (1 + H2) / (1 + W2 + H2) *
                         std::pow(W2 * (1 + W2 + H2) / ((1 + W2) * (W2 + H2)), W2) *
                         std::pow(H2 * (1 + H2 + W2) / ((1 + H2) * (H2 + W2)), H2);
  return (W * std::atan(1 / W) + H * std::atan(1 / H) - s * std::atan(1 / s) + 0.25 * std::log(log_arg)) /
         (std::numbers::pi * W);
}

}  // namespace

// Momentum balance: a 90 deg groove of two mirrors lit along its bisector sends every ray back along S after
// two reflections, F = -2 A_cross S; the classic law (bounces 0) lets the first reflection escape, -A_cross S.
TEST(ReflectGroove, NinetyDegreeMirrorGrooveRetroreflects) {
  const double L = 1.0, W = 2.0, h = L / kSqrt2, A_cross = kSqrt2 * L * W;
  Mesh m;
  m.add_quad({0, 0, 0}, {0, W, 0}, {h, W, h}, {h, 0, h});
  m.add_quad({0, 0, 0}, {-h, 0, h}, {-h, W, h}, {0, W, 0});
  const Geometry g = load_geometry(write_model("groove", kMirror, {{"groove", m, "mirror", ""}}));
  const Vector3d S(0, 0, 1);
  for (int bounces : {0, 1, 2, 3}) {
    const DirectionResult r = Solver(g, chains(bounces, 0)).solve(S);
    const Vector3d F = (bounces == 0 ? -1.0 : -2.0) * A_cross * S;
    EXPECT_LT((r.srp.force - F).norm(), 5e-3 * F.norm()) << "bounces " << bounces << ": " << r.srp.force.transpose();
    EXPECT_NEAR(r.lit_area, A_cross, 5e-3 * A_cross);
    EXPECT_NEAR(energy_sum(r.energy), 1.0, 1e-12);
    EXPECT_NEAR(r.energy.retained, 0.0, 1e-12) << "perfect mirrors absorb nothing";
    if (bounces == 1) {
      // The second mirror's reflection is the last light followed: all of it stays in flight, but for the
      // rays that land within float rounding of the apex or a rim and miss the other mirror (2.2e-6 measured).
      EXPECT_NEAR(r.energy.in_flight, 1.0, 1e-5);
      EXPECT_NEAR(r.err_srp_force_in_flight, 2.0 * A_cross, 5e-3 * 2.0 * A_cross);  // 2 x all the light x A_cross
    }
    if (bounces >= 2) {
      // The third ray leaves the groove: nothing is left in flight.
      EXPECT_NEAR(r.energy.reflected_escaped, 1.0, 1e-9);
      EXPECT_NEAR(r.energy.in_flight, 0.0, 1e-9);
      EXPECT_NEAR(r.err_srp_force_in_flight, 0.0, 1e-9 * A_cross);
    }
  }
}

// Momentum balance on a periscope: mirror 1 turns -z light into +x, mirror 2 turns it back into -z, so the two
// reflections push equal and opposite (+-A n1) and only mirror 2's black back, lit at 45 deg, adds -A cos45 S.
// The +-A n1 pair acts at the two centroids (uniform beams): a couple (c2 - c1) x A n1 that bounces 0 misses.
TEST(ReflectPeriscope, TwoMirrorsCancelAndLeaveACouple) {
  const double a = 1.0, D = 3.0, A = a * a, hh = a / 2;
  const Vector3d n1 = Vector3d(1, 0, 1) / kSqrt2, u = Vector3d(1, 0, -1) / kSqrt2, y(0, 1, 0);
  const Vector3d c1 = Vector3d::Zero(), c2(D, 0, 0), ref(0.5, -0.3, 1.0), S(0, 0, 1);
  Mesh m1, m2;
  m1.add_quad(c1 - hh * u - hh * y, c1 + hh * u - hh * y, c1 + hh * u + hh * y, c1 - hh * u + hh * y);  // n = +n1
  m2.add_quad(c2 - hh * u - hh * y, c2 - hh * u + hh * y, c2 + hh * u + hh * y, c2 + hh * u - hh * y);  // n = -n1
  const auto path = write_model("periscope", std::string(kMirror) + kBlack,
                                {{"mirror1", m1, "mirror", ""}, {"mirror2", m2, "mirror", "black"}},
                                "reference_point = [0.5, -0.3, 1.0]\n");
  const Geometry g = load_geometry(path);
  // Mirror 2's front (its mirror) must face mirror 1, its black back the Sun.
  ASSERT_EQ(g.components.size(), 2u);
  ASSERT_GT(g.normal(g.components[1].first_triangle).dot(-n1), 0.999);
  const Vector3d F_black = -(A / kSqrt2) * S;
  const Vector3d F = F_black;
  const Vector3d T = (c1 - ref).cross(-A * n1) + (c2 - ref).cross(A * n1) + (c2 - ref).cross(F_black);
  const Vector3d F0 = -A * n1 + F_black;
  const Vector3d T0 = (c1 - ref).cross(-A * n1) + (c2 - ref).cross(F_black);
  const double arm = (c2 - ref).norm();
  for (int bounces : {1, 2}) {
    const DirectionResult r = Solver(g, chains(bounces, 0)).solve(S);
    EXPECT_LT((r.srp.force - F).norm(), 5e-3 * F.norm()) << bounces << ": " << r.srp.force.transpose();
    EXPECT_LT((r.srp.torque - T).norm(), 5e-3 * A * arm) << bounces << ": " << r.srp.torque.transpose();
    EXPECT_NEAR(energy_sum(r.energy), 1.0, 1e-12);
    // Half the lit area is the black back (A cos45 of 2 A cos45): retained 1/2.
    EXPECT_NEAR(r.energy.retained, 0.5, 5e-3);
    if (bounces == 2) {
      EXPECT_NEAR(r.energy.in_flight, 0.0, 1e-9);
    }
  }
  const DirectionResult r0 = Solver(g, chains(0, 0)).solve(S);
  EXPECT_LT((r0.srp.force - F0).norm(), 5e-3 * F0.norm()) << r0.srp.force.transpose();
  EXPECT_LT((r0.srp.torque - T0).norm(), 5e-3 * A * arm) << r0.srp.torque.transpose();
  const DirectionResult r1 = Solver(g, chains(1, 0)).solve(S);
  const Vector3d couple = (c2 - ref).cross(A * n1);
  EXPECT_LT(((r1.srp.torque - r0.srp.torque) - couple).norm(), 5e-3 * A * arm)
      << (r1.srp.torque - r0.srp.torque).transpose() << " vs " << couple.transpose();
}

// A square-faced (full) cube corner lit along its axis: every ray meets all three faces (each reflection flips
// one component of d, so three give d -> -d) and the whole hexagonal aperture A_cross = 3 a^2 cos(54.7 deg) =
// sqrt(3) a^2 retro-reflects: F = -2 A_cross S (momentum balance; checked by an independent ray trace too).
TEST(ReflectCorner, FullCubeCornerRetroreflectsAlongItsAxis) {
  const double a = 1.0, A_cross = kSqrt3 * a * a;
  Mesh m;
  m.add_quad({0, 0, 0}, {0, a, 0}, {0, a, a}, {0, 0, a});  // x = 0
  m.add_quad({0, 0, 0}, {0, 0, a}, {a, 0, a}, {a, 0, 0});  // y = 0
  m.add_quad({0, 0, 0}, {a, 0, 0}, {a, a, 0}, {0, a, 0});  // z = 0
  const Geometry g = load_geometry(write_model("corner", kMirror, {{"corner", m, "mirror", ""}}));
  const Vector3d S = Vector3d(1, 1, 1).normalized(), F = -2.0 * A_cross * S;
  for (int bounces : {2, 3, 4}) {
    const DirectionResult r = Solver(g, chains(bounces, 0)).solve(S);
    EXPECT_LT((r.srp.force - F).norm(), 5e-3 * F.norm()) << bounces << ": " << r.srp.force.transpose();
    EXPECT_NEAR(r.lit_area, A_cross, 5e-3 * A_cross);
    EXPECT_NEAR(energy_sum(r.energy), 1.0, 1e-12);
    EXPECT_NEAR(r.energy.retained, 0.0, 1e-12);
    // Three faces per ray: with 2 secondary rays the third face's reflection is the last followed. A ray that
    // lands on a seam between two faces may leave after two: 1.65e-6 of the power on an AMD EPYC VM (Embree
    // 3.13's kernels for its ISA), none on another; the sum above stays exact either way.
    if (bounces == 2) {
      EXPECT_NEAR(r.energy.in_flight, 1.0, 1e-5);
    }
    if (bounces >= 3) {
      EXPECT_NEAR(r.energy.reflected_escaped, 1.0, 1e-12);
    }
  }
  // One secondary ray stops at the second face, whose own reflection the facet law lets escape: not retro.
  const DirectionResult r1 = Solver(g, chains(1, 0)).solve(S);
  EXPECT_GT((r1.srp.force - F).norm(), 0.05 * F.norm()) << r1.srp.force.transpose();
  EXPECT_GT(r1.energy.in_flight, 0.99);
}

// Wertz (1978) / Montenbruck & Gill (3.76): a lone plate has nothing for its light to land on, so following it
// changes nothing: F = -A c [(1 - rho_s) S + (2 rho_s c + 2/3 rho_d) n] with or without bounces.
TEST(ReflectLonePlate, FollowedLightThatEscapesChangesNothing) {
  const double side = 2.0, A = side * side, rs = 0.3, rd = 0.4;
  const auto path = write_model("lone-plate", "[materials.m]\nspecular = 0.3\ndiffuse = 0.4\n",
                                {{"plate", fx::plate(side, 0.0), "m", ""}}, "reference_point = [0.2, -0.1, 0.3]\n");
  const Geometry g = load_geometry(path);
  const Vector3d ref(0.2, -0.1, 0.3);
  const Solver classic(g, chains(0, 0, SolverMethod::first_hit));
  const Solver followed(g, chains(3, 8, SolverMethod::first_hit));
  for (const auto& [th_deg, ph, side_sign] : std::vector<std::tuple<double, double, int>>{
           {0, 0, 1}, {25, 0.3, 1}, {50, 1.9, 1}, {72, -2.4, 1}, {40, 0.7, -1}, {65, 3.0, -1}}) {
    const double th = th_deg * std::numbers::pi / 180;
    const Vector3d S(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), side_sign * std::cos(th));
    const Vector3d n(0, 0, side_sign);
    const double c = n.dot(S);
    const Vector3d F = -A * c * ((1 - rs) * S + (2 * rs * c + 2.0 / 3.0 * rd) * n);
    const Vector3d T = (Vector3d::Zero() - ref).cross(F);  // uniform traction acts at the centroid (origin)
    const DirectionResult r0 = classic.solve(S), r3 = followed.solve(S);
    EXPECT_LT((r3.srp.force - r0.srp.force).norm(), 1e-12 * r0.srp.force.norm()) << th_deg;
    EXPECT_LT((r3.srp.torque - r0.srp.torque).norm(), 1e-12 * r0.srp.torque.norm()) << th_deg;
    EXPECT_LT((r0.srp.force - F).norm(), 5e-3 * F.norm()) << th_deg << ": " << r0.srp.force.transpose();
    EXPECT_LT((r0.srp.torque - T).norm(), 5e-3 * T.norm()) << th_deg << ": " << r0.srp.torque.transpose();
    // Everything reflected is seen to leave; the absorbed third stays.
    EXPECT_NEAR(r3.energy.reflected_escaped, rs + rd, 1e-9);
    EXPECT_NEAR(r3.energy.retained, 1 - rs - rd, 1e-9);
    EXPECT_NEAR(r3.energy.in_flight, 0.0, 1e-9);
    EXPECT_NEAR(r0.energy.in_flight, rs + rd, 1e-9);
    EXPECT_NEAR(energy_sum(r3.energy), 1.0, 1e-12);
  }
}

// Howell's catalogue, C-14: a Lambertian plate lit face-on sends the fraction F12 of its light onto a black
// plate along a common edge at 90 deg (edge-on to the Sun: unlit, casting no shadow), which absorbs it all.
TEST(ReflectViewFactor, DiffusePlateOntoPerpendicularBlackPlate) {
  // The formula as written must reproduce the catalogue's tabulated W = H = 1 value.
  ASSERT_NEAR(view_factor_c14(1.0, 1.0), 0.20004, 1e-5);
  const double l = 2.0, w = 1.0, h = 1.5;
  const double F12 = view_factor_c14(w / l, h / l);  // 0.274885
  Mesh p1, p2;
  p1.add_quad({0, 0, 0}, {w, 0, 0}, {w, l, 0}, {0, l, 0});  // normal +z
  p2.add_quad({0, 0, 0}, {0, l, 0}, {0, l, h}, {0, 0, h});  // normal +x
  const auto path = write_model("view-factor", std::string("[materials.white]\nspecular = 0.0\ndiffuse = 1.0\n") + kBlack,
                                {{"white", p1, "white", ""}, {"black", p2, "black", ""}});
  const Geometry g = load_geometry(path);
  const DirectionResult r = Solver(g, chains(1, 64)).solve(Vector3d(0, 0, 1));
  const EnergyBudget& e = r.energy;
  EXPECT_NEAR(r.lit_area, w * l, 5e-3 * w * l);
  EXPECT_GT(e.retained_standard_error, 0.0);
  EXPECT_LT(e.retained_standard_error, 0.01 * F12);
  // Beyond the Monte Carlo: the pixel grid (R/128 ~ 0.01 m, refined 4x on the plate's edges) weights the smooth
  // point view factor by its cells; 1e-3 absolute (0.4 % of F12) bounds that midpoint error with room to spare.
  EXPECT_LE(std::abs(e.retained - F12), 4 * e.retained_standard_error + 1e-3)
      << "retained " << e.retained << " +- " << e.retained_standard_error << ", F12 " << F12;
  EXPECT_NEAR(e.reflected_escaped, 1.0 - e.retained, 1e-12);
  EXPECT_NEAR(e.in_flight, 0.0, 1e-12);
  EXPECT_NEAR(energy_sum(e), 1.0, 1e-12);
  std::cout << "[ view factor ] retained " << e.retained << " +- " << e.retained_standard_error << ", F12 " << F12
            << "\n";
}

// The settings secondary rays cannot honour: a linear optical basis (rho^2 terms) and the exact sum (no hits).
TEST(ReflectRefusals, BasisAndExactSumWithBounces) {
  const Geometry g = load_geometry(write_model("refusals", kMirror, {{"plate", fx::plate(1.0, 0.0), "mirror", ""}}));
  SolverSettings basis = chains(1, 0);
  basis.basis = true;
  try {
    Solver s(g, basis);
    FAIL() << "basis with bounces accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("basis"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Solver(g, chains(1, 0, SolverMethod::exact_sum)), InputError);
  EXPECT_NO_THROW(Solver(g, chains(1, 0, SolverMethod::first_hit)));
  EXPECT_NO_THROW(Solver(g, chains(0, 0, SolverMethod::exact_sum)));
}
