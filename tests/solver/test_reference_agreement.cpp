// The solver at its default settings, with each ray method, against the independent reference (bench/reference: a first-hit pixel
// array that shares no code with solver/, here with stratified jitter at R/1024), on the real meshes the project
// ships and on the sample spacecraft, over 16 Fibonacci directions. Bounds (issue "Correct on real CAD meshes"):
// mean |error| <= 0.2 % and worst <= 0.5 %, lit area against the reference's silhouette, forces relative
// to |F| and torques relative to |F| R. The reference's own error at R/1024, measured as the spread of two jitter
// seeds, is printed with each mesh; it is about 1e-4, well below these bounds. bench_accuracy has the full runs.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "bench/reference/first_hit_array.hpp"
#include "geometry/geometry.hpp"
#include "samples/sample.hpp"
#include "solver/solver.hpp"
#include "solver_fixtures.hpp"

using namespace facetray;
using Eigen::Vector3d;
namespace fs = std::filesystem;
namespace ref = facetray::reference;

namespace {

std::vector<Vector3d> fibonacci(int n) {
  std::vector<Vector3d> d;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (i + 0.5) * 2.0 / n, r = std::sqrt(1.0 - z * z);
    d.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return d;
}

const std::string kDrag[] = {"flat_plate", "newton", "sentman"};

// The model's [drag] table for each law; Sentman with the seed's LEO stream (s from 7.5 km/s, 1000 K, 16 g/mol).
std::string drag_table(const std::string& law) {
  if (law != "sentman") return "[drag]\nmodel = \"" + law + "\"\n";
  return "[drag]\nmodel = \"sentman\"\nspeed_ratio = 7.0\ntemperature = 1000.0\n";
}
ref::DragStream stream(const std::string& law) {
  if (law == "newton") return {ref::DragLaw::newton};
  if (law == "sentman") return {ref::DragLaw::sentman, 7.0, 1000.0};
  return {ref::DragLaw::flat_plate};
}

// Aquarius (one Draco glTF, one material) as a specular and diffuse MLI-like surface; LRO as bench_rays models
// it (bus MLI, array cells with a Kapton back, dish Kapton).
fs::path write_model(const std::string& mesh, const std::string& law) {
  const fs::path dir = fixtures::temp_dir("refagree-" + mesh + "-" + law);
  const fs::path data = FACETRAY_TEST_DATA;
  std::ostringstream t;
  t << "name = \"" << mesh << "\"\nunits = \"m\"\n\n";
  if (mesh == "aquarius") {
    t << "[materials.mli]\nspecular = 0.25\ndiffuse = 0.35\n\n[[components]]\nname = \"aquarius\"\nmesh = \""
      << (data / "aquarius" / "Aquarius_A.glb").string() << "\"\nmaterial = \"mli\"\n\n";
  } else {
    t << "[materials.mli]\nspecular = 0.10\ndiffuse = 0.50\n\n[materials.cells]\nspecular = 0.05\ndiffuse = 0.15\n\n"
      << "[materials.kapton]\nspecular = 0.30\ndiffuse = 0.70\n\n";
    for (const auto& [name, mat] : {std::pair{"bus", "mli"}, {"SA", "cells"}, {"HGA", "kapton"}}) {
      t << "[[components]]\nname = \"" << name << "\"\nmesh = \"" << (data / "lro" / (std::string(name) + ".obj")).string()
        << "\"\nmaterial = \"" << mat << "\"\n" << (std::string(name) == "SA" ? "back_material = \"kapton\"\n" : "")
        << "\n";
    }
  }
  t << drag_table(law);
  fixtures::write_text(dir / "model.toml", t.str());
  return dir / "model.toml";
}

// The sample spacecraft as `facetray sample` writes it, with the [drag] table replaced.
fs::path sample_model(const std::string& law) {
  const fs::path dir = fixtures::temp_dir("refagree-sample-" + law);
  const fs::path model = write_sample(dir, SampleOptions{}, true);
  std::ifstream in(model);
  std::ostringstream s;
  std::string line;
  bool skip = false;
  while (std::getline(in, line)) {
    if (line.rfind("[", 0) == 0) skip = line == "[drag]";
    if (!skip) s << line << "\n";
  }
  fixtures::write_text(model, s.str() + "\n" + drag_table(law));
  return model;
}

struct Errors {
  std::vector<double> lit, srp_f, srp_t, drag_f, drag_t;
};

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / double(v.size());
}
double worst(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

void check(const std::string& what, const std::vector<double>& e, double mean_bound = 2e-3, double worst_bound = 5e-3) {
  EXPECT_LE(mean(e), mean_bound) << what << ": mean relative error";
  EXPECT_LE(worst(e), worst_bound) << what << ": worst relative error";
  std::cout << "  " << what << ": mean " << mean(e) << ", worst " << worst(e) << "\n";
}

// 16 directions; under the sanitizers (scripts/sanitize.sh), where the same checks run ~10x slower, every fourth
// of the same 16.
#ifdef FACETRAY_SANITIZED
constexpr int kDirections = 4;
#else
constexpr int kDirections = 16;
#endif

void agree(const std::string& mesh, SolverMethod method) {
  for (const std::string& law : kDrag) {
    const Geometry g = load_geometry(mesh == "sample" ? sample_model(law) : write_model(mesh, law));
    SolverSettings settings = settings_from_model(g.spec);  // the default, with the method given
    settings.method = method;
    const Solver solver(g, settings);
    int first_hit = 0;
    const ref::FirstHitArray array(g);
    const double pixel = array.radius() / 1024.0;
    // R about the reference point: the torque scale |F| R (|T| itself vanishes at symmetric directions).
    double R = 0;
    for (const auto& v : g.vertices) R = std::max(R, (v - g.spec.reference_point).norm());
    Errors e;
    double own = 0;  // the reference's own error, largest over directions and vectors (two seeds, flat plate)
    const std::vector<Vector3d> all = fibonacci(16);
    for (size_t k = 0; k < all.size(); k += 16 / kDirections) {
      const Vector3d& d = all[k];
      const DirectionResult r = solver.solve(d);
      first_hit += r.method == SolverMethod::first_hit;
      const ref::FirstHitResult a = array.trace(d, pixel, stream(law), true, 1);
      if (law == "flat_plate") {
        const ref::FirstHitResult b = array.trace(d, pixel, stream(law), true, 2);
        const double F = a.srp.force.norm();
        for (const double x : {(a.srp.force - b.srp.force).norm() / F, (a.srp.torque - b.srp.torque).norm() / (F * R),
                               std::abs(a.silhouette - b.silhouette) / a.silhouette})
          own = std::max(own, x / std::sqrt(2.0));
        EXPECT_LT(own, 2e-4) << "the reference must be 10x finer than the 2e-3 mean bound it judges";
        // Rays stopped first by the back of a one-sided face (float ties on coincident opposite faces) are rare.
        EXPECT_LT(a.unexposed, 1e-3 * a.silhouette) << mesh << " " << d.transpose();
      }
      e.lit.push_back(std::abs(r.lit_area - a.silhouette) / a.silhouette);
      e.srp_f.push_back((r.srp.force - a.srp.force).norm() / a.srp.force.norm());
      e.srp_t.push_back((r.srp.torque - a.srp.torque).norm() / (a.srp.force.norm() * R));
      e.drag_f.push_back((r.drag.force - a.drag.force).norm() / a.drag.force.norm());
      e.drag_t.push_back((r.drag.torque - a.drag.torque).norm() / (a.drag.force.norm() * R));
      // An opaque body: what the rays hit can never exceed the silhouette.
      EXPECT_LE(r.lit_area, a.silhouette * (1 + 5e-3)) << mesh << " " << d.transpose();
    }
    std::cout << mesh << ", drag " << law << ", method " << to_string(method) << " (first-hit in " << first_hit
              << " of " << kDirections << " directions"
              << (kDirections < 16 ? " (reduced for the sanitizer build)" : "") << "; reference R/1024 jittered"
              << (law == "flat_plate" ? ", own error <= " + std::to_string(own) : std::string()) << "):\n";
    if (law == "flat_plate") {
      check(mesh + " lit area", e.lit);
      check(mesh + " SRP force", e.srp_f);
      check(mesh + " SRP torque", e.srp_t);
    }
    check(mesh + " " + law + " drag force", e.drag_f);
    check(mesh + " " + law + " drag torque", e.drag_t);
  }
}

}  // namespace

TEST(ReferenceAgreement, Aquarius) { agree("aquarius", SolverMethod::automatic); }
TEST(ReferenceAgreement, Lro) { agree("lro", SolverMethod::automatic); }
TEST(ReferenceAgreement, SampleSpacecraft) { agree("sample", SolverMethod::automatic); }
TEST(ReferenceAgreement, AquariusFirstHit) { agree("aquarius", SolverMethod::first_hit); }
TEST(ReferenceAgreement, LroFirstHit) { agree("lro", SolverMethod::first_hit); }
TEST(ReferenceAgreement, SampleSpacecraftFirstHit) { agree("sample", SolverMethod::first_hit); }
TEST(ReferenceAgreement, AquariusExactSum) { agree("aquarius", SolverMethod::exact_sum); }
TEST(ReferenceAgreement, LroExactSum) { agree("lro", SolverMethod::exact_sum); }
TEST(ReferenceAgreement, SampleSpacecraftExactSum) { agree("sample", SolverMethod::exact_sum); }
