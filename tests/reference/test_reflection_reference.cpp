// The solver's specular reflections (bounces = 1 and 2, diffuse_samples = 0) against the independent reference's
// own mirror rays (bench/reference: FirstHitArray::trace with specular_bounces, jittered at R/1024), on Aquarius,
// LRO and the sample spacecraft with reflective materials, over 8 Fibonacci directions. The solver runs through
// `facetray solve --json` (this folder links the reference and the geometry, never facetray_solver), first-hit.
//
// At the solver's default accuracy (tolerance 3e-3 on |F|, a 4-sigma estimate) the bounds are those of
// tests/solver/test_reference_agreement.cpp, which runs the same solver and reference settings: SRP force over
// |F| and torque over |F| R, mean <= 2e-3 and worst <= 5e-3 over the directions. The bounce contribution
// F(b) - F(0) is held to them too: it comes from two tolerance searches whose refinements differ (they follow the
// mirror paths), so it carries two solves' primary error. The specular power seen to escape (energy
// reflected_escaped x lit area against bounce_escaped), over the lit area, likewise.
// Then one uniform jittered pass at R/1024 (max_depth 0) for every b: the same primary rays each time, so that its
// F(b) - F(0) is the mirror rays' contribution alone. Its error against the reference is the two R/1024 arrays'
// pixel error on that contribution; the reference's own (two seeds, printed) is about 1e-4 of |F|, so a tenth of
// the bounds above, mean <= 2e-4 and worst <= 5e-4, leaves room for the solver's equal share and nothing more.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "bench/reference/first_hit_array.hpp"
#include "geometry/geometry.hpp"
#include "samples/sample.hpp"
#include "tests/run_cli.hpp"
#include "tests/solver/solver_fixtures.hpp"

using namespace facetray;
using namespace facetray::reference;
using Eigen::Vector3d;
namespace fs = std::filesystem;
namespace fx = facetray::fixtures;

namespace {

const fs::path kData = FACETRAY_TEST_DATA;

std::vector<Vector3d> fibonacci(int n) {
  std::vector<Vector3d> d;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (i + 0.5) * 2.0 / n, r = std::sqrt(1.0 - z * z);
    d.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return d;
}

// Reflective materials, so that a good share of the light is reflected specularly onto other parts. Aquarius ships
// as a bare glTF (a black absorber): one mirror-like MLI. LRO: the bus MLI, array cells with a Kapton back, the
// dish Kapton. The sample keeps its own materials (OSR radiator 0.80 specular, aluminium 0.65, MLI 0.10, ...);
// its [rays] table is dropped, so that --pixel fixes the pixel and the default tolerance applies as to the others.
fs::path reflective_model(const std::string& mesh) {
  const fs::path dir = fx::temp_dir("reflref-" + mesh);
  if (mesh == "sample") {
    const fs::path model = write_sample(dir, SampleOptions{}, true);
    std::ifstream in(model);
    std::ostringstream kept;
    bool skip = false;
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("[", 0) == 0) skip = line == "[rays]";
      if (!skip) kept << line << "\n";
    }
    fx::write_text(model, kept.str());
    return model;
  }
  std::ostringstream t;
  t << "name = \"" << mesh << "\"\nunits = \"m\"\n\n";
  if (mesh == "aquarius") {
    t << "[materials.mli]\nspecular = 0.5\ndiffuse = 0.1\n\n[[components]]\nname = \"aquarius\"\nmesh = \""
      << (kData / "aquarius" / "Aquarius_A.glb").string() << "\"\nmaterial = \"mli\"\n";
  } else {
    t << "[materials.mli]\nspecular = 0.5\ndiffuse = 0.1\n\n[materials.cells]\nspecular = 0.3\ndiffuse = 0.05\n\n"
      << "[materials.kapton]\nspecular = 0.6\ndiffuse = 0.2\n\n";
    for (const auto& [name, mat] : {std::pair{"bus", "mli"}, {"SA", "cells"}, {"HGA", "kapton"}})
      t << "[[components]]\nname = \"" << name << "\"\nmesh = \""
        << (kData / "lro" / (std::string(name) + ".obj")).string() << "\"\nmaterial = \"" << mat << "\"\n"
        << (std::string(name) == "SA" ? "back_material = \"kapton\"\n" : "") << "\n";
  }
  fx::write_text(dir / "model.toml", t.str());
  return dir / "model.toml";
}

struct SolverRow {
  Vector3d dir, force, torque;
  double lit = 0, escaped = 0;  // m^2; escaped: specular power seen to leave (energy fraction x lit area)
  std::string method;
};

// `facetray solve MODEL --json` with the given bounces and no diffuse samples: at the default accuracy, or with
// `fixed` options (a uniform pixel).
std::vector<SolverRow> solve(const fs::path& model, const fs::path& dirs, int bounces, const std::string& fixed = "") {
  const test::CliRun run = test::run_facetray("solve " + test::quoted(model) + " --dirs " + test::quoted(dirs) +
                                              " --json --method first-hit --diffuse-samples 0 --bounces " +
                                              std::to_string(bounces) + fixed);
  EXPECT_EQ(run.status, 0) << run.err;
  std::vector<SolverRow> rows;
  if (run.status != 0) return rows;
  auto vec = [](const nlohmann::json& j) {
    return Vector3d(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
  };
  const nlohmann::json out = nlohmann::json::parse(run.out);  // kept: a range-for over a temporary's member dangles
  for (const auto& r : out.at("results")) {
    SolverRow s;
    s.dir = vec(r.at("dir"));
    s.force = vec(r.at("srp").at("force"));
    s.torque = vec(r.at("srp").at("torque"));
    s.lit = r.at("lit_area").get<double>();
    s.escaped = r.at("energy").at("reflected_escaped").get<double>() * s.lit;
    s.method = r.at("method").get<std::string>();
    rows.push_back(s);
  }
  return rows;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / double(v.size());
}
double worst(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

void check(const std::string& what, const std::vector<double>& e, double mean_bound = 2e-3, double worst_bound = 5e-3) {
  EXPECT_LE(mean(e), mean_bound) << what << ": mean relative error";
  EXPECT_LE(worst(e), worst_bound) << what << ": worst relative error";
  std::cout << "  " << what << ": mean " << mean(e) << ", worst " << worst(e) << "\n";
}

// 8 directions; under the sanitizers (scripts/sanitize.sh), ~10x slower, every fourth of the same 8.
#ifdef FACETRAY_SANITIZED
constexpr int kStep = 4;
#else
constexpr int kStep = 1;
#endif
constexpr int kBounces = 2;

void agree(const std::string& mesh) {
  const fs::path model = reflective_model(mesh);
  const fs::path dirs = model.parent_path() / "dirs.txt";
  {
    std::ostringstream t;
    t.precision(17);
    const std::vector<Vector3d> all = fibonacci(8);
    for (size_t k = 0; k < all.size(); k += kStep) t << all[k].x() << "," << all[k].y() << "," << all[k].z() << "\n";
    fx::write_text(dirs, t.str());
  }
  const Geometry g = load_geometry(model);
  const FirstHitArray array(g);
  const double pixel = array.radius() / 1024.0;
  double R = 0;  // about the reference point: the torque scale |F| R
  for (const auto& v : g.vertices) R = std::max(R, (v - g.spec.reference_point).norm());

  // solver[b]: the default accuracy. uniform[b]: one uniform jittered pass at R/1024, the same primary rays for
  // every b, so that F(b) - F(0) is the mirror rays' contribution alone, with none of the primaries' error.
  std::ostringstream fixed;
  fixed.precision(17);
  fixed << " --max-depth 0 --pixel " << array.radius() / 1024.0;
  std::vector<std::vector<SolverRow>> solver(kBounces + 1), uniform(kBounces + 1);
  for (int b = 0; b <= kBounces; ++b) solver[b] = solve(model, dirs, b), uniform[b] = solve(model, dirs, b, fixed.str());
  for (int b = 0; b <= kBounces; ++b) {
    ASSERT_EQ(solver[b].size(), solver[0].size()) << "bounces " << b;
    ASSERT_EQ(uniform[b].size(), solver[0].size()) << "bounces " << b;
  }
  ASSERT_FALSE(solver[0].empty());

  // e_force[b]: |F_solver - F_ref| / |F_ref| at b bounces; e_gain[b]: the same for F(b) - F(0), over |F_ref(b)|.
  std::vector<std::vector<double>> e_force(kBounces + 1), e_torque(kBounces + 1), e_gain(kBounces + 1),
      e_gain_torque(kBounces + 1), e_escaped(kBounces + 1), e_gain_uniform(kBounces + 1);
  std::vector<double> gain_diff(kBounces + 1, 0.0), gain_sum(kBounces + 1, 0.0);  // sum |error|, sum |contribution|
  double own = 0, own_gain = 0, gain_size = 0, unexposed = 0;
  uint64_t rays = 0, bounce_rays = 0;
  for (size_t i = 0; i < solver[0].size(); ++i) {
    const Vector3d d = solver[0][i].dir;  // the CLI's normalisation of the direction file, used by both
    const FirstHitResult a = array.trace(d, pixel, {}, true, 1, kBounces);
    const FirstHitResult b2 = array.trace(d, pixel, {}, true, 2, kBounces);
    ASSERT_EQ(a.srp_bounce.size(), size_t(kBounces));
    rays += a.rays, bounce_rays += a.bounce_rays;
    unexposed = std::max(unexposed, a.bounce_unexposed / a.lit);
    // The reference's wrench after b bounces: the landings deeper than b removed.
    auto ref_at = [](const FirstHitResult& r, int b) {
      Wrench6 w = r.srp;
      for (size_t k = size_t(b); k < r.srp_bounce.size(); ++k)
        w.force -= r.srp_bounce[k].force, w.torque -= r.srp_bounce[k].torque;
      return w;
    };
    for (int b = 0; b <= kBounces; ++b) {
      const SolverRow& s = solver[b][i];
      EXPECT_EQ(s.method, "first-hit");
      EXPECT_LT((s.dir - d).norm(), 1e-15);
      const Wrench6 r = ref_at(a, b), r2 = ref_at(b2, b), r0 = ref_at(a, 0), r20 = ref_at(b2, 0);
      const double F = r.force.norm();
      e_force[b].push_back((s.force - r.force).norm() / F);
      e_torque[b].push_back((s.torque - r.torque).norm() / (F * R));
      own = std::max({own, (r.force - r2.force).norm() / F / std::sqrt(2.0),
                      (r.torque - r2.torque).norm() / (F * R) / std::sqrt(2.0)});
      if (b == 0) continue;
      const Vector3d gain_s = s.force - solver[0][i].force, gain_r = r.force - r0.force;
      const Vector3d gain_ts = s.torque - solver[0][i].torque, gain_tr = r.torque - r0.torque;
      gain_size = std::max(gain_size, gain_r.norm() / F);
      e_gain[b].push_back((gain_s - gain_r).norm() / F);
      e_gain_torque[b].push_back((gain_ts - gain_tr).norm() / (F * R));
      own_gain = std::max(own_gain, ((r.force - r0.force) - (r2.force - r20.force)).norm() / F / std::sqrt(2.0));
      const Vector3d gain_u = uniform[b][i].force - uniform[0][i].force;
      e_gain_uniform[b].push_back((gain_u - gain_r).norm() / F);
      gain_diff[b] += (gain_u - gain_r).norm(), gain_sum[b] += gain_r.norm();
      if (b == kBounces)  // the reference's escapes are those of the deepest chain it traced
        e_escaped[b].push_back(std::abs(s.escaped - a.bounce_escaped) / a.lit);
    }
  }
  std::cout << mesh << ": " << solver[0].size() << " directions, reference R/1024 jittered (" << rays
            << " primary and " << bounce_rays << " mirror rays at " << kBounces
            << " bounces), own error <= " << own << " (bounce contribution " << own_gain
            << "); largest bounce contribution |F(b) - F(0)| / |F| " << gain_size
            << "; mirror light stopped by an unexposed side <= " << unexposed << " of the lit power\n";
  // As for primaries: a mirror ray stopped by the back of a one-sided face (a gap, or float ties on coincident
  // faces) is rare; the solver takes its momentum where the reference drops it, a difference this bounds.
  EXPECT_LT(unexposed, 1e-3) << mesh;
  EXPECT_LT(own, 2e-4) << "the reference must be 10x finer than the 2e-3 mean bound it judges";
  for (int b = 0; b <= kBounces; ++b) {
    const std::string at = mesh + " bounces " + std::to_string(b);
    check(at + " SRP force", e_force[b]);
    check(at + " SRP torque", e_torque[b]);
    if (b == 0) continue;
    check(at + " bounce contribution, force", e_gain[b]);
    check(at + " bounce contribution, torque", e_gain_torque[b]);
    // Its own pixel error alone (the reference's and the uniform pass's): a tenth of the bounds above.
    check(at + " bounce contribution, force, uniform R/1024", e_gain_uniform[b], 2e-4, 5e-4);
    std::cout << "    (summed over directions, " << gain_diff[b] / gain_sum[b] << " of the contribution itself)\n";
    if (b == kBounces) check(at + " specular light escaped / lit", e_escaped[b]);
  }
  fs::remove_all(model.parent_path());
}


// The extension against closed forms. A 1 m square mirror (specular 1) tilted 45 degrees, normal (1, 0, 1)/sqrt 2,
// lit along -z, sends every ray along +x into a 2 m wall in x = 2 (vertical: no primary meets it). Every lit
// pixel's chain is the same, so each force is a multiple of the lit area W, exact whatever the pixel.
Geometry mirror_and_wall(const std::string& wall_material, bool wall_faces_mirror) {
  const fs::path dir = fx::temp_dir("reflref-mirror");
  const Vector3d u = Vector3d(1, 0, -1).normalized(), y = Vector3d::UnitY();
  fx::Mesh mirror, wall;
  mirror.add_quad(-0.5 * u - 0.5 * y, 0.5 * u - 0.5 * y, 0.5 * u + 0.5 * y, -0.5 * u + 0.5 * y);
  if (wall_faces_mirror) wall.add_quad({2, -1, -1}, {2, -1, 1}, {2, 1, 1}, {2, 1, -1});  // normal -x
  else wall.add_quad({2, 1, -1}, {2, 1, 1}, {2, -1, 1}, {2, -1, -1});                     // normal +x
  fx::write_text(dir / "mirror.obj", mirror.obj());
  fx::write_text(dir / "wall.obj", wall.obj());
  fx::write_text(dir / "model.toml",
                 "name = \"mirror\"\nunits = \"m\"\n\n[materials.mirror]\nspecular = 1\n\n[materials.black]\n\n"
                 "[[components]]\nname = \"mirror\"\nmesh = \"mirror.obj\"\nmaterial = \"mirror\"\n\n"
                 "[[components]]\nname = \"wall\"\nmesh = \"wall.obj\"\nmaterial = \"" + wall_material + "\"\n");
  Geometry g = load_geometry(dir / "model.toml");
  fs::remove_all(dir);
  return g;
}

constexpr double kExact = 1e-10;  // m^2: sums of ~1e5 equal pixel terms, rounded

}  // namespace

TEST(ReflectionReference, Aquarius) { agree("aquarius"); }
TEST(ReflectionReference, Lro) { agree("lro"); }
TEST(ReflectionReference, SampleSpacecraft) { agree("sample"); }

TEST(ReflectionReference, MirrorIntoBlackWall) {
  const FirstHitArray array(mirror_and_wall("black", true));
  const Vector3d d = Vector3d::UnitZ(), n = Vector3d(1, 0, 1).normalized();
  const double p = 1.0 / 256;
  const FirstHitResult r0 = array.trace(d, p), r1 = array.trace(d, p, {}, true, 0, 1);
  const double W = r0.lit;
  EXPECT_NEAR(W, std::sqrt(0.5), 0.01);  // the mirror's projected area, to the pixel error
  // bounces 0: the classic law, -W (2 rho_s cos) n with cos = 1/sqrt 2.
  EXPECT_LT((r0.srp.force + std::sqrt(2.0) * W * n).norm(), kExact);
  EXPECT_TRUE(r0.srp_bounce.empty());
  EXPECT_EQ(r0.bounce_rays, 0u);
  // bounces 1: the wall absorbs the beam, +W x: the pair takes the light's whole momentum, -W z.
  ASSERT_EQ(r1.srp_bounce.size(), 1u);
  EXPECT_LT((r1.srp_bounce[0].force - W * Vector3d::UnitX()).norm(), kExact);
  EXPECT_LT((r1.srp.force + W * Vector3d::UnitZ()).norm(), kExact);
  EXPECT_EQ(double(r1.bounce_rays) * p * p, W);  // one mirror ray per lit pixel
  EXPECT_EQ(r1.bounce_escaped, 0.0);
  EXPECT_EQ(r1.bounce_in_flight, 0.0);  // black: nothing leaves the wall
  // The primaries' own sums are untouched by the mirror rays.
  EXPECT_EQ(r1.lit, r0.lit);
  EXPECT_EQ(r1.srp.force, r0.srp.force + r1.srp_bounce[0].force);
}

TEST(ReflectionReference, MirrorIntoMirrorWall) {
  // The wall sends the beam straight back onto the same mirror points, which send it up, out along +z.
  const FirstHitArray array(mirror_and_wall("mirror", true));
  const Vector3d d = Vector3d::UnitZ(), n = Vector3d(1, 0, 1).normalized();
  const double p = 1.0 / 256;
  const FirstHitResult r1 = array.trace(d, p, {}, true, 0, 1), r2 = array.trace(d, p, {}, true, 0, 2);
  const FirstHitResult r3 = array.trace(d, p, {}, true, 0, 3);
  const double W = r1.lit;
  EXPECT_LT((r1.srp_bounce[0].force - 2.0 * W * Vector3d::UnitX()).norm(), kExact);
  EXPECT_NEAR(r1.bounce_in_flight, W, kExact);
  EXPECT_LT((r2.srp_bounce[1].force + std::sqrt(2.0) * W * n).norm(), kExact);
  // Light in along -z, out along +z: twice its momentum, whatever the path.
  EXPECT_LT((r2.srp.force + 2.0 * W * Vector3d::UnitZ()).norm(), kExact);
  EXPECT_LT((r3.srp.force - r2.srp.force).norm(), kExact);  // the third ray escapes: no landing
  EXPECT_NEAR(r3.bounce_escaped, W, kExact);
  EXPECT_EQ(r3.bounce_in_flight, 0.0);
  EXPECT_EQ(r3.bounce_rays, 3 * r1.bounce_rays);
}

TEST(ReflectionReference, MirrorOntoTheBackOfTheWall) {
  // An open surface is two-sided: the wall's back, black too, takes the beam as its front did.
  Geometry g = mirror_and_wall("black", false);
  const Vector3d d = Vector3d::UnitZ();
  const FirstHitResult r0 = FirstHitArray(g).trace(d, 1.0 / 256);
  const FirstHitResult r2 = FirstHitArray(g).trace(d, 1.0 / 256, {}, true, 0, 2);
  EXPECT_LT((r2.srp.force + r0.lit * Vector3d::UnitZ()).norm(), kExact);
  EXPECT_EQ(r2.bounce_unexposed, 0.0);
  // Marked one-sided (as a face of a closed shell, met from inside through a gap): stopped, no force, its power
  // counted apart, as the reference does for a primary ray.
  for (size_t t = size_t(g.component_first[1]); t < g.size(); ++t) g.two_sided[t] = 0;
  const FirstHitResult r1 = FirstHitArray(g).trace(d, 1.0 / 256, {}, true, 0, 2);
  EXPECT_EQ(r1.srp.force, r0.srp.force);
  EXPECT_NEAR(r1.bounce_unexposed, r0.lit, kExact);
  EXPECT_EQ(r1.bounce_escaped + r1.bounce_in_flight, 0.0);
}

TEST(ReflectionReference, ZeroBouncesIsTheClassicArray) {
  const FirstHitArray array(mirror_and_wall("mirror", true));
  const Vector3d d = Vector3d(0.3, -0.2, 1.0);
  for (const uint64_t seed : {uint64_t(0), uint64_t(7)}) {
    const FirstHitResult a = array.trace(d, 1.0 / 128, {}, true, seed);
    const FirstHitResult b = array.trace(d, 1.0 / 128, {}, false, seed, 0);
    EXPECT_EQ(a.srp.force, b.srp.force);
    EXPECT_EQ(a.srp.torque, b.srp.torque);
    EXPECT_TRUE(b.srp_bounce.empty());
  }
  EXPECT_THROW(array.trace(d, 1.0 / 128, {}, true, 0, -1), std::invalid_argument);
  EXPECT_THROW(array.trace(d, 1.0 / 128, {}, true, 0, FirstHitArray::kMaxSpecularBounces + 1), std::invalid_argument);
}
