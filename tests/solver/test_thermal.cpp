// Thermal re-emission (thermal = "equilibrium") against the Lambertian recoil law, and the energy bookkeeping of
// followed light on the three real models.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>
#include <sstream>
#include <vector>

#include "geometry/geometry.hpp"
#include "real_models.hpp"
#include "solver/solver.hpp"
#include "chain_fixtures.hpp"
#include "solver_fixtures.hpp"
#include "tables/input_error.hpp"

using namespace facetray;
namespace fx = facetray::fixtures;
using Eigen::Vector3d;
using fx::chains;
using fx::energy_sum;

namespace {

// The three ways one model is solved here: exact sum (automatic on a plate), first-hit, and followed light.
std::vector<std::pair<std::string, SolverSettings>> three_settings() {
  return {{"bounces 0 auto", chains(0, 0)},
          {"bounces 0 first-hit", chains(0, 0, SolverMethod::first_hit)},
          {"bounces 1 diffuse 8", chains(1, 8)}};
}

// Wertz (1978) facet law plus the recoil of the absorbed power re-emitted as a Lambertian emitter, -(2/3) P n
// per side (Milani, Nobili & Farinella 1987, sec. 3.2): `net` = own - other side's share of the emission.
Vector3d facet_with_emission(const Vector3d& S, const Vector3d& n, double A, double rs, double rd, double net) {
  const double c = n.dot(S);
  if (c <= 0) return Vector3d::Zero();
  return -A * c * ((1 - rs) * S + (2 * rs * c + 2.0 / 3.0 * rd) * n) - 2.0 / 3.0 * (1 - rs - rd) * A * c * net * n;
}

// A square plate of side 2 (open, two-sided) at z = 0, front material "hot" (specular 0.1, diffuse 0.2,
// emissivity 0.8) and back material "rear" (other optics, emissivity e_back, or none when e_back < 0).
std::filesystem::path thin_plate(const std::string& name, const std::string& thermal, double e_back) {
  const auto dir = fx::temp_dir("thermal-" + name);
  fx::write_text(dir / "plate.obj", fx::plate(2.0, 0.0).obj());
  std::ostringstream t;
  t << "name = \"" << name << "\"\nreference_point = [0.2, -0.1, 0.3]\n\n[materials.hot]\nspecular = 0.1\n"
    << "diffuse = 0.2\nemissivity = 0.8\nthermal = \"" << thermal << "\"\n\n[materials.rear]\nspecular = 0.4\n"
    << "diffuse = 0.3\n" << (e_back >= 0 ? "emissivity = " + std::to_string(e_back) + "\n" : "")
    << "\n[[components]]\nname = \"panel\"\nmesh = \"plate.obj\"\nmaterial = \"hot\"\nback_material = \"rear\"\n";
  fx::write_text(dir / "model.toml", t.str());
  return dir / "model.toml";
}

}  // namespace

// A thin plate at one temperature emits from each side in proportion to its emissivity: equal emissivities
// cancel (the classic law), a non-emitting back leaves the whole recoil -(2/3) alpha A cos(theta) n on the front.
TEST(ThermalPlate, EmissionSplitsBetweenTheTwoSides) {
  const double A = 4.0, rs = 0.1, rd = 0.2, alpha = 1 - rs - rd;
  const Vector3d n(0, 0, 1);
  const Geometry none = load_geometry(thin_plate("none", "none", 0.8));
  const Geometry equal = load_geometry(thin_plate("equal", "equilibrium", 0.8));
  const Geometry black_back = load_geometry(thin_plate("black-back", "equilibrium", 0.0));
  const double th = 40 * std::numbers::pi / 180;
  for (const Vector3d& S : {Vector3d(0, 0, 1), Vector3d(std::sin(th) * std::cos(0.6), std::sin(th) * std::sin(0.6),
                                                            std::cos(th))}) {
    const double c = n.dot(S);
    for (const auto& [label, settings] : three_settings()) {
      const DirectionResult r_none = Solver(none, settings).solve(S);
      const DirectionResult r_equal = Solver(equal, settings).solve(S);
      const DirectionResult r_black = Solver(black_back, settings).solve(S);
      const Vector3d F_classic = facet_with_emission(S, n, A, rs, rd, 0.0);
      const Vector3d F_black = facet_with_emission(S, n, A, rs, rd, 1.0);
      EXPECT_LT((r_equal.srp.force - F_classic).norm(), 5e-3 * F_classic.norm()) << label << " c " << c;
      EXPECT_LT((r_equal.srp.force - r_none.srp.force).norm(), 1e-9 * F_classic.norm()) << label << " c " << c;
      EXPECT_LT((r_equal.srp.torque - r_none.srp.torque).norm(), 1e-9 * r_none.srp.torque.norm()) << label;
      EXPECT_LT((r_black.srp.force - F_black).norm(), 5e-3 * F_black.norm())
          << label << " c " << c << ": " << r_black.srp.force.transpose() << " vs " << F_black.transpose();
      // The plate's centroid is the origin: the recoil's torque is (0 - ref) x F like the rest.
      const Vector3d T_black = -Vector3d(0.2, -0.1, 0.3).cross(F_black);
      EXPECT_LT((r_black.srp.torque - T_black).norm(), 5e-3 * T_black.norm()) << label;
      for (const DirectionResult* r : {&r_none, &r_equal, &r_black}) EXPECT_NEAR(energy_sum(r->energy), 1.0, 1e-12);
      EXPECT_NEAR(r_none.energy.retained, alpha, 1e-9) << label;
      EXPECT_NEAR(r_black.energy.retained, 0.0, 1e-12) << label;
      EXPECT_NEAR(r_equal.energy.retained, 0.0, 1e-12) << label;
      if (settings.bounces == 0) {
        EXPECT_NEAR(r_black.energy.in_flight, 1.0, 1e-12) << label;
        EXPECT_NEAR(r_black.energy.emitted_escaped, 0.0, 1e-12) << label;
      } else {
        // Nothing to land on: every followed photon is seen to leave, the absorbed ones as emission.
        for (const DirectionResult* r : {&r_equal, &r_black}) {
          EXPECT_NEAR(r->energy.emitted_escaped, alpha, 1e-9) << label;
          EXPECT_NEAR(r->energy.reflected_escaped, rs + rd, 1e-9) << label;
          EXPECT_NEAR(r->energy.in_flight, 0.0, 1e-9) << label;
        }
      }
    }
  }
}

// A closed body emits from the lit facet's outward side only: each lit face of a box adds -(2/3) alpha A c n.
TEST(ThermalClosedBox, EachLitFaceRecoilsAlongItsNormal) {
  const double rs = 0.2, rd = 0.3;
  const auto dir = fx::temp_dir("thermal-box");
  fx::write_text(dir / "box.obj", fx::box({-0.5, -1.0, -1.5}, {0.5, 1.0, 1.5}).obj());
  fx::write_text(dir / "model.toml", R"(name = "box"
reference_point = [0.1, -0.2, 0.3]
[materials.foil]
specular = 0.2
diffuse = 0.3
thermal = "equilibrium"
emissivity = 0.9
[[components]]
name = "bus"
mesh = "box.obj"
material = "foil"
)");
  const Geometry g = load_geometry(dir / "model.toml");
  struct Face {
    Vector3d n, centre;
    double area;
  };
  const std::vector<Face> faces = {{{1, 0, 0}, {0.5, 0, 0}, 6.0},  {{-1, 0, 0}, {-0.5, 0, 0}, 6.0},
                                   {{0, 1, 0}, {0, 1.0, 0}, 3.0},  {{0, -1, 0}, {0, -1.0, 0}, 3.0},
                                   {{0, 0, 1}, {0, 0, 1.5}, 2.0},  {{0, 0, -1}, {0, 0, -1.5}, 2.0}};
  const Vector3d ref(0.1, -0.2, 0.3);
  for (const Vector3d& S : {Vector3d(0, 0, 1), Vector3d(0.5, -0.4, 0.7).normalized()}) {
    Vector3d F = Vector3d::Zero(), T = Vector3d::Zero();
    for (const Face& f : faces) {
      const Vector3d Ff = facet_with_emission(S, f.n, f.area, rs, rd, 1.0);
      F += Ff;
      T += (f.centre - ref).cross(Ff);
    }
    for (const auto& [label, settings] : three_settings()) {
      const DirectionResult r = Solver(g, settings).solve(S);
      EXPECT_LT((r.srp.force - F).norm(), 5e-3 * F.norm()) << label << ": " << r.srp.force.transpose() << " vs "
                                                           << F.transpose();
      EXPECT_LT((r.srp.torque - T).norm(), 5e-3 * T.norm()) << label;
      EXPECT_NEAR(r.energy.retained, 0.0, 1e-12) << label;
      EXPECT_NEAR(energy_sum(r.energy), 1.0, 1e-12) << label;
      if (settings.bounces == 0) {
        EXPECT_NEAR(r.energy.in_flight, 1.0, 1e-12) << label;
      }
      // Convex: what leaves a face never lands on another.
      if (settings.bounces > 0) {
        EXPECT_NEAR(r.energy.emitted_escaped, 1 - rs - rd, 1e-9) << label;
      }
    }
  }
}

// A thin plate re-emits from both sides, so its back material needs an emissivity: refused by name.
TEST(ThermalPlate, MissingBackEmissivityIsRefused) {
  const Geometry g = load_geometry(thin_plate("no-back-emissivity", "equilibrium", -1.0));
  try {
    Solver s(g, SolverSettings{});
    FAIL() << "a re-emitting thin plate with no back emissivity was accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'rear'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("emissivity"), std::string::npos) << msg;
    EXPECT_NE(msg.find("panel"), std::string::npos) << msg;
  }
}

// Energy conservation on the real meshes: the incident power is retained, escapes or stays in flight, nothing
// else; and perfect mirrors (specular = 1) retain nothing wherever the light goes.
TEST(ThermalEnergy, RealModelsConserveEnergy) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Vector3d> dirs;  // a Fibonacci sphere: a fixed, even spread
  for (int i = 0; i < 16; ++i) {
    const double z = 1 - (2 * i + 1) / 16.0, rho = std::sqrt(1 - z * z), ph = i * 2.399963229728653;
    dirs.emplace_back(rho * std::cos(ph), rho * std::sin(ph), z);
  }
  for (const char* name : fx::kRealModels) {
    std::filesystem::path path = fx::real_model(name);
    if (std::string(name) == "aquarius") {
      // The bare .glb is one black material: wrap it in a model with a reflective, re-emitting one.
      const auto dir = fx::temp_dir("thermal-aquarius");
      fx::write_text(dir / "model.toml", "name = \"aquarius\"\n[materials.foil]\nspecular = 0.3\ndiffuse = 0.3\n"
                                         "thermal = \"equilibrium\"\nemissivity = 0.8\n[[components]]\n"
                                         "name = \"sc\"\nmesh = \"" + path.string() + "\"\nmaterial = \"foil\"\n");
      path = dir / "model.toml";
    }
    Geometry g = load_geometry(path);
    for (const bool mirrors : {false, true}) {
      for (Material& m : g.spec.materials) {
        if (mirrors) {
          m.specular = 1.0, m.diffuse = 0.0, m.thermal = Material::Thermal::none;
        } else if (std::string(name) != "aquarius") {
          m.specular = 0.3, m.diffuse = 0.3, m.thermal = Material::Thermal::equilibrium, m.emissivity = 0.8;
        }
      }
      SolverSettings s = chains(2, 4);
      s.pixel = 0.5 * g.bbox().diagonal().norm() / 64;  // ~R/64 fixed: a fast pass; energy needs no accuracy
      s.max_depth = 1;
      const Solver solver(g, s);
      for (const Vector3d& d : dirs) {
        const DirectionResult r = solver.solve(d);
        const EnergyBudget& e = r.energy;
        const std::string at = std::string(name) + (mirrors ? " mirrors" : " foil") + " dir " +
                               std::to_string(d.x()) + "," + std::to_string(d.y()) + "," + std::to_string(d.z());
        ASSERT_GT(r.lit_area, 0.0) << at;
        EXPECT_NEAR(energy_sum(e), 1.0, 1e-12) << at;
        for (double f : {e.retained, e.reflected_escaped, e.emitted_escaped, e.in_flight}) {
          EXPECT_GE(f, -1e-12) << at;
          EXPECT_LE(f, 1 + 1e-12) << at;
        }
        if (mirrors) {
          // Nonzero means light reached the inside of a closed solid (light_chains.cpp, Landing::blocked): through
          // a crack in the mesh, or a secondary ray that slipped into a wall at its foot.
          EXPECT_NEAR(e.retained, 0.0, 1e-12) << at << ": in flight " << e.in_flight;
          EXPECT_NEAR(e.emitted_escaped, 0.0, 1e-12) << at;
        }
      }
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "[ energy ] 3 models x 2 materials x 16 directions in " << seconds << " s\n";
}
