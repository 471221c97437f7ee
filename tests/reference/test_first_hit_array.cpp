// The independent first-hit reference (bench/reference) against geometry and closed forms only: nothing here
// comes from facetray's solver.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "bench/reference/first_hit_array.hpp"
#include "geometry/geometry.hpp"
#include "tests/solver/solver_fixtures.hpp"

using namespace facetray;
using namespace facetray::reference;
using Eigen::Vector3d;
namespace fs = std::filesystem;
namespace fx = facetray::fixtures;

namespace {

const fs::path kData = FACETRAY_TEST_DATA;

struct Part {
  std::string name;
  fx::Mesh mesh;
  std::string material, back;  // back "" = no back_material
};

// Writes the parts and a TOML model into a temp folder, loads it, removes the folder.
Geometry make_model(const std::string& tag, const std::string& materials, const std::vector<Part>& parts,
                    const Vector3d& ref = Vector3d::Zero()) {
  const fs::path dir = fx::temp_dir("reference-" + tag);
  std::ostringstream t;
  t.precision(17);
  t << "name = \"" << tag << "\"\nunits = \"m\"\nreference_point = [" << ref.x() << ", " << ref.y() << ", " << ref.z()
    << "]\n\n"
    << materials << "\n";
  for (const Part& p : parts) {
    fx::write_text(dir / (p.name + ".obj"), p.mesh.obj());
    t << "[[components]]\nname = \"" << p.name << "\"\nmesh = \"" << p.name << ".obj\"\nmaterial = \"" << p.material
      << "\"\n"
      << (p.back.empty() ? "" : "back_material = \"" + p.back + "\"\n") << "\n";
  }
  fx::write_text(dir / "model.toml", t.str());
  Geometry g = load_geometry(dir / "model.toml");
  fs::remove_all(dir);
  return g;
}

fx::Mesh merge(const std::vector<fx::Mesh>& ms) {
  fx::Mesh out;
  for (const auto& m : ms) {
    const int o = int(out.v.size());
    out.v.insert(out.v.end(), m.v.begin(), m.v.end());
    for (auto f : m.f) out.f.push_back({f[0] + o, f[1] + o, f[2] + o});
  }
  return out;
}

// Rigorous pixel-count bound for a convex silhouette of perimeter L: only pixels cut by the boundary are wrong (each
// by at most p^2), and they lie within p*sqrt(2) of it, a band of area <= 2 r L + pi r^2 (Steiner), r = p sqrt 2.
double pixel_bound(double perimeter, double p) { return 2 * std::sqrt(2.0) * p * perimeter + 2 * M_PI * p * p; }

// Projected area and perimeter of an axis-aligned box of sides e seen along unit d.
double box_area(const Vector3d& e, const Vector3d& d) {
  return e.y() * e.z() * std::abs(d.x()) + e.x() * e.z() * std::abs(d.y()) + e.x() * e.y() * std::abs(d.z());
}
double box_perimeter(const Vector3d& e, const Vector3d& d) {  // each edge family appears twice on the hexagon
  double l = 0;
  for (int i = 0; i < 3; ++i) l += 2 * e[i] * std::sqrt(std::max(0.0, 1 - d[i] * d[i]));
  return l;
}

// Sentman (1961) flat plate per unit area, written out again from the formula (Moe et al. 2004 for V_r/V).
Vector3d sentman_by_hand(const Vector3d& n, const Vector3d& d, double s, double t_inf, double alpha, double t_w) {
  const double c = n.dot(d), rp = std::sqrt(M_PI);
  const double ti = 2.0 / 3.0 * s * s * t_inf, vr = std::sqrt(2.0 / 3.0 * (1 + alpha * (t_w / ti - 1)));
  const double E = 1 + std::erf(s * c), X = std::exp(-s * s * c * c);
  const double cp = (c * c + 0.5 / (s * s)) * E + c / (rp * s) * X + 0.5 * vr * (rp * c * E + X / s);
  const double ct = std::sqrt(1 - c * c) * (c * E + X / (rp * s));
  const Vector3d t = (-d + c * n).norm() < 1e-12 ? Vector3d::Zero() : Vector3d((-d + c * n).normalized());
  return ct * t - cp * n;
}

bool same(const Vector3d& a, const Vector3d& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0; }
bool same(const FirstHitResult& a, const FirstHitResult& b) {
  return std::memcmp(&a.silhouette, &b.silhouette, sizeof(double)) == 0 &&
         std::memcmp(&a.lit, &b.lit, sizeof(double)) == 0 &&
         std::memcmp(&a.unexposed, &b.unexposed, sizeof(double)) == 0 && same(a.srp.force, b.srp.force) &&
         same(a.srp.torque, b.srp.torque) && same(a.drag.force, b.drag.force) && same(a.drag.torque, b.drag.torque) &&
         a.rays == b.rays;
}

// On a silhouette edge the front face and the back face behind it meet at the same t; within a float rounding of t
// of that edge Embree may return the back face first, so a closed box shows a few "unexposed" pixels.
constexpr double kTiePixels = 8;

const char* kBlack = "[materials.black]\n";
const char* kBlackMirror = "[materials.black]\n[materials.mirror]\nspecular = 1\n";

}  // namespace

TEST(FirstHitArray, CubeFaceOnIsExact) {
  // Cube [-0.5, 0.5]^3 along +x with p = 1/256: the face's edges lie on pixel edges, so the pixel error bound is 0.
  const Vector3d ref(0.1, 0.2, 0.3);
  const Geometry g = make_model(
      "cube", kBlack, {{"cube", fx::box(Vector3d::Constant(-0.5), Vector3d::Constant(0.5)), "black", ""}}, ref);
  const FirstHitArray fha(g);
  EXPECT_NEAR(fha.radius(), std::sqrt(0.75) * (1 + 1e-6), 1e-15);
  EXPECT_LT(fha.centre().norm(), 1e-15);
  const Vector3d d = Vector3d::UnitX();
  const double p = 1.0 / 256;
  const FirstHitResult r = fha.trace(d, p);
  EXPECT_NEAR(r.silhouette, 1.0, 1e-12);
  EXPECT_NEAR(r.lit, 1.0, 1e-12);
  EXPECT_EQ(r.unexposed, 0.0);
  EXPECT_LT((r.srp.force + d).norm(), 1e-12);
  // About the centre the torque vanishes, so about ref it is (centre - ref) x F.
  EXPECT_LT((r.srp.torque - (-ref).cross(-d)).norm(), 1e-12);
  EXPECT_LT((r.drag.force + 2.2 * d).norm(), 1e-12);  // default drag_cd, flat plate
  // Rays: the pixels touching the disc of radius R, within the same band bound (perimeter 2 pi R).
  EXPECT_NEAR(double(r.rays) * p * p, M_PI * fha.radius() * fha.radius(), pixel_bound(2 * M_PI * fha.radius(), p));
  EXPECT_EQ(r.pixel, p);
  EXPECT_GE(r.seconds, 0.0);
}

TEST(FirstHitArray, CubeGenericDirectionConverges) {
  const Geometry g =
      make_model("cube-generic", kBlack, {{"cube", fx::box(Vector3d::Zero(), Vector3d::Ones()), "black", ""}},
                 Vector3d::Constant(0.5));
  const FirstHitArray fha(g);
  for (const Vector3d& d0 : {Vector3d(0.3, -0.5, 0.8), Vector3d(-0.7, 0.2, -0.1), Vector3d(0.01, 0.9, 0.4)}) {
    const Vector3d d = d0.normalized();
    const double exact = box_area(Vector3d::Ones(), d), perim = box_perimeter(Vector3d::Ones(), d);
    double err[2];
    int k = 0;
    for (const double div : {64.0, 1024.0}) {
      const double p = fha.radius() / div;
      const FirstHitResult r = fha.trace(d, p);
      err[k++] = std::abs(r.silhouette - exact);
      EXPECT_LE(std::abs(r.silhouette - exact), pixel_bound(perim, p)) << d.transpose() << " p = R/" << div;
      std::printf("cube d=(%.3f %.3f %.3f) p=R/%g: S-exact=%.3g bound=%.3g unexposed=%.3g (%g pixels)\n", d.x(), d.y(),
                  d.z(), div, r.silhouette - exact, pixel_bound(perim, p), r.unexposed, r.unexposed / (p * p));
      EXPECT_LE(r.unexposed, kTiePixels * p * p);
      EXPECT_LT((r.srp.force + r.lit * d).norm(), 1e-12 * r.lit);
      // The hexagon is symmetric about the centre: torque about it only from pixel errors (arm <= R).
      EXPECT_LE(r.srp.torque.norm(), fha.radius() * pixel_bound(perim, p));
    }
    EXPECT_LT(err[1], err[0]) << d.transpose();
    EXPECT_LT(err[1] / exact, 1e-3) << d.transpose();
  }
}

TEST(FirstHitArray, SphereSilhouetteAndCannonball) {
  const double rad = 1.0;
  const fx::Mesh sphere = fx::uv_sphere(rad, 96);
  const Geometry g = make_model("sphere", "[materials.black]\n[materials.paint]\nspecular = 0.3\ndiffuse = 0.4\n",
                                {{"sphere", sphere, "black", ""}});
  // The tessellation lies between the spheres of radius r_in (nearest facet plane) and r.
  double r_in = rad;
  for (const auto& t : g.triangles) {
    const Vector3d &a = g.vertices[t[0]], &b = g.vertices[t[1]], &c = g.vertices[t[2]];
    r_in = std::min(r_in, std::abs((b - a).cross(c - a).normalized().dot(a)));
  }
  const FirstHitArray fha(g);
  const Vector3d d = Vector3d(0.2, -0.4, 0.7).normalized();
  const double p = fha.radius() / 1024, band = pixel_bound(2 * M_PI * rad, p);
  const FirstHitResult r = fha.trace(d, p);
  std::printf("sphere: S/(pi r^2) = %.7f, r_in/r = %.7f, band = %.3g m^2\n", r.silhouette / M_PI, r_in, band);
  EXPECT_GE(r.silhouette, M_PI * r_in * r_in - band);
  EXPECT_LE(r.silhouette, M_PI * rad * rad + band);
  EXPECT_NEAR(r.silhouette / (M_PI * rad * rad), 1.0, 1e-3);
  EXPECT_EQ(r.unexposed, 0.0);
  EXPECT_LT((r.srp.force + r.silhouette * d).norm(), 1e-12);
  EXPECT_LT(r.srp.torque.norm(), 1e-3);

  // Cannonball: a sphere with rho_s, rho_d feels pi r^2 (1 + 4/9 rho_d) along -d, whatever rho_s (the lit
  // hemisphere integrals of c^2 and c^3 are 2/3 and 1/2 of pi r^2).
  const Geometry gp = make_model("sphere-paint", "[materials.paint]\nspecular = 0.3\ndiffuse = 0.4\n",
                                 {{"sphere", sphere, "paint", ""}});
  const FirstHitResult rp = FirstHitArray(gp).trace(d, p);
  const double cannon = M_PI * rad * rad * (1 + 4.0 / 9.0 * 0.4);
  std::printf("cannonball: -F.d / (pi r^2 (1 + 4/9 rho_d)) = %.7f\n", -rp.srp.force.dot(d) / cannon);
  EXPECT_NEAR(-rp.srp.force.dot(d) / cannon, 1.0, 2e-3);
  EXPECT_LT((rp.srp.force - rp.srp.force.dot(d) * d).norm() / cannon, 1e-3);
}

TEST(FirstHitArray, PlateSrpFollowsFacetLawBothSides) {
  const Vector3d ref(0.3, -0.2, 0.7);
  const std::string mats =
      "[materials.cells]\nspecular = 0.3\ndiffuse = 0.5\n[materials.gold]\nspecular = 0.6\ndiffuse = 0.1\n";
  const Geometry g = make_model("plate-srp", mats, {{"plate", fx::plate(1.0, 0.0), "cells", "gold"}}, ref);
  const FirstHitArray fha(g);
  const double p = fha.radius() / 1024;
  struct Case {
    Vector3d d;
    Vector3d n;
    double rs, rd;
  };
  for (const Case& k : {Case{Vector3d(0.4, 0.2, 0.9).normalized(), Vector3d::UnitZ(), 0.3, 0.5},
                        Case{Vector3d(-0.5, 0.3, -0.6).normalized(), -Vector3d::UnitZ(), 0.6, 0.1}}) {
    const Vector3d& d = k.d;
    const double c = k.n.dot(d);
    const Vector3d unit = -((1 - k.rs) * d + (2 * k.rs * c + 2.0 / 3.0 * k.rd) * k.n);  // per projected m^2
    const double bound = pixel_bound(box_perimeter(Vector3d(1, 1, 0), d), p);
    const FirstHitResult r = fha.trace(d, p);
    std::printf("plate SRP: lit - A c = %.3g (bound %.3g), |F - F_exact| = %.3g\n", r.lit - c, bound,
                (r.srp.force - c * unit).norm());
    EXPECT_NEAR(r.lit, c, bound);
    EXPECT_EQ(r.unexposed, 0.0);
    EXPECT_LT((r.srp.force - r.lit * unit).norm(), 1e-12);
    EXPECT_LE((r.srp.force - c * unit).norm(), unit.norm() * bound);
    // The lit pixels' centroid is the plate centre (up to the band), so torque = (0 - ref) x F.
    EXPECT_LE((r.srp.torque - (-ref).cross(c * unit)).norm(), (ref.norm() + fha.radius()) * unit.norm() * bound);
  }
}

TEST(FirstHitArray, BackOfOneSidedTriangleIsUnexposed) {
  Geometry g;  // one triangle of a (notionally) closed shell: only its front side is exposed
  g.spec.materials = {Material{}};
  g.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  g.triangles = {{0, 1, 2}};
  g.front_material = {0}, g.two_sided = {0};
  g.components = {ComponentInfo{}};  // one component holding triangle 0, no back_material
  g.component_first = {0}, g.component_back = {-1};
  const FirstHitArray fha(g);
  const double p = fha.radius() / 1024, bound = pixel_bound(2 + std::sqrt(2.0), p);
  const Vector3d d = Vector3d(0.1, 0.2, -1).normalized();
  const FirstHitResult back = fha.trace(d, p, {DragLaw::sentman, 7, 1000});
  EXPECT_NEAR(back.unexposed, 0.5 * std::abs(d.z()), bound);
  EXPECT_EQ(back.silhouette, back.unexposed);
  EXPECT_EQ(back.lit, 0.0);
  EXPECT_EQ(back.srp.force.norm(), 0.0);
  // Sentman: the front is the lee side (c < 0), the back is never exposed: only the front's lee term remains.
  EXPECT_LT((back.drag.force - 0.5 * sentman_by_hand(Vector3d::UnitZ(), d, 7, 1000, 1, 300)).norm(), 1e-12);
  const FirstHitResult front = fha.trace(-d, p);
  EXPECT_EQ(front.unexposed, 0.0);
  EXPECT_NEAR(front.lit, 0.5 * std::abs(d.z()), bound);
}

TEST(FirstHitArray, PlateDragLaws) {
  const std::string mats =
      "[materials.front]\ndrag_cd = 2.3\naccommodation = 1.0\nwall_temperature = 300\n"
      "[materials.rear]\ndrag_cd = 1.7\naccommodation = 0.5\nwall_temperature = 500\n";
  const Geometry g = make_model("plate-drag", mats, {{"plate", fx::plate(1.0, 0.0), "front", "rear"}});
  const FirstHitArray fha(g);
  const Vector3d n = Vector3d::UnitZ(), d = Vector3d(0.3, -0.4, 0.3).normalized();
  const double c = d.z(), p = fha.radius() / 1024, bound = pixel_bound(box_perimeter(Vector3d(1, 1, 0), d), p);

  const FirstHitResult fp = fha.trace(d, p, {DragLaw::flat_plate});
  EXPECT_LT((fp.drag.force + 2.3 * fp.lit * d).norm(), 1e-12);
  EXPECT_LE((fp.drag.force + 2.3 * c * d).norm(), 2.3 * bound);

  const FirstHitResult nw = fha.trace(d, p, {DragLaw::newton});
  EXPECT_LT((nw.drag.force + 2 * c * nw.lit * n).norm(), 1e-12);
  EXPECT_LE((nw.drag.force + 2 * c * c * n).norm(), 2 * c * bound);  // c_p = 2 c^2 on area A = 1

  // Sentman: windward front at c (pixels, area lit / c) plus the lee-side back at -c (whole area, rear material).
  const double s = 2, t_inf = 1000;  // slow and oblique (s c = 1.03), so the lee term is large
  const FirstHitResult sm = fha.trace(d, p, {DragLaw::sentman, s, t_inf});
  const Vector3d wind = sentman_by_hand(n, d, s, t_inf, 1.0, 300), lee = sentman_by_hand(-n, d, s, t_inf, 0.5, 500);
  std::printf("plate Sentman: |F - (wind + lee)| = %.3g, |lee| = %.4f, |wind| = %.4f\n",
              (sm.drag.force - (wind + lee)).norm(), lee.norm(), wind.norm());
  EXPECT_LT((sm.drag.force - (sm.lit / c * wind + lee)).norm(), 1e-12);
  EXPECT_LE((sm.drag.force - (wind + lee)).norm(), wind.norm() / c * bound);
  EXPECT_GT(lee.norm(), 0.01 * wind.norm());  // far above the 1e-12 of the identity above
}

TEST(FirstHitArray, SentmanHighSpeedLimit) {
  // Face-on plate (c = 1, t = 0) with alpha = 0, so V_r/V = sqrt(2/3) exactly. For s -> inf, erf(s) -> 1 and
  // exp(-s^2) -> 0, so c_p = (1 + 1/(2 s^2)) 2 + 1/2 sqrt(2/3) 2 sqrt(pi) = 2 + 1/s^2 + sqrt(2 pi / 3), and the lee
  // back (c = -1) gets (1 - erf s)(...) ~ 0. With pixel edges on the plate edges, lit = 1 exactly.
  const Geometry g =
      make_model("plate-s", "[materials.cold]\naccommodation = 0\n", {{"plate", fx::plate(1.0, 0.0), "cold", ""}});
  const double s = 50;
  const FirstHitResult r = FirstHitArray(g).trace(Vector3d::UnitZ(), 1.0 / 256, {DragLaw::sentman, s, 1000});
  EXPECT_NEAR(r.lit, 1.0, 1e-12);
  EXPECT_NEAR(-r.drag.force.z(), 2 + 1 / (s * s) + std::sqrt(2 * M_PI / 3), 1e-12);
  EXPECT_LT(r.drag.force.head<2>().norm(), 1e-12);
}

TEST(FirstHitArray, SentmanSphereMatchesClosedForm) {
  // Free-molecular sphere, diffuse re-emission, alpha = 1 (Schaaf & Chambre 1958; Sentman 1961):
  // C_D = e^{-s^2}(2s^2+1)/(sqrt(pi) s^3) + (4s^4+4s^2-1)/(2s^4) erf(s) + (2 sqrt(pi)/3) sqrt(T_w/T_inf)/s.
  const double s = 5, t_inf = 1000, t_w = 300, rad = 1;
  const Geometry g = make_model("sphere-sentman", "[materials.w]\nwall_temperature = 300\n",
                                {{"sphere", fx::uv_sphere(rad, 96), "w", ""}});
  const Vector3d d = Vector3d(-0.3, 0.5, 0.2).normalized();
  const FirstHitArray fha(g);
  const FirstHitResult r = fha.trace(d, fha.radius() / 1024, {DragLaw::sentman, s, t_inf});
  const double cd = std::exp(-s * s) * (2 * s * s + 1) / (std::sqrt(M_PI) * s * s * s) +
                    (4 * s * s * s * s + 4 * s * s - 1) / (2 * s * s * s * s) * std::erf(s) +
                    2 * std::sqrt(M_PI) / 3 * std::sqrt(t_w / t_inf) / s;
  EXPECT_NEAR(cd, 2.2086417275, 1e-9);
  std::printf("Sentman sphere: C_D = %.7f, traced / closed form = %.7f\n", cd, -r.drag.force.dot(d) / (cd * M_PI));
  EXPECT_NEAR(-r.drag.force.dot(d) / (cd * M_PI * rad * rad), 1.0, 2e-3);
  EXPECT_LT((r.drag.force - r.drag.force.dot(d) * d).norm() / (cd * M_PI), 1e-3);
}

TEST(FirstHitArray, Occlusion) {
  {  // A small mirror plate behind a larger black one: no mirror pixel, lit = front plate's projection.
    const Geometry g =
        make_model("occl-2", kBlackMirror,
                   {{"front", fx::plate(2.0, 0.0), "black", ""}, {"back", fx::plate(1.0, -0.5), "mirror", ""}});
    const FirstHitArray fha(g);
    const Vector3d d = Vector3d(0.1, 0.15, 1).normalized();  // shadow shift 0.5 tan(theta) < 0.1, margin 0.5
    const double p = fha.radius() / 1024;
    const FirstHitResult r = fha.trace(d, p);
    EXPECT_NEAR(r.lit, 4 * d.z(), pixel_bound(box_perimeter(Vector3d(2, 2, 0), d), p));
    EXPECT_EQ(r.silhouette, r.lit);
    EXPECT_LT((r.srp.force + r.lit * d).norm(), 1e-12);  // a mirror pixel would add a (d + 2 c n)
  }
  {  // 40 equal plates stacked along z, seen along z: only the top (black) one is hit.
    std::vector<fx::Mesh> rest;
    for (int k = 0; k < 39; ++k) rest.push_back(fx::plate(1.0, 0.05 * k));
    const Geometry g =
        make_model("occl-40", kBlackMirror,
                   {{"top", fx::plate(1.0, 0.05 * 39), "black", ""}, {"rest", merge(rest), "mirror", ""}});
    const FirstHitResult r = FirstHitArray(g).trace(Vector3d::UnitZ(), 1.0 / 256);
    EXPECT_NEAR(r.lit, 1.0, 1e-12);  // pixel edges on the plate edges
    EXPECT_EQ(r.silhouette, r.lit);
    EXPECT_LT((r.srp.force + Vector3d::UnitZ()).norm(), 1e-12);
  }
  {  // A closed mirror box inside a closed black box.
    const Vector3d e(2, 1.5, 1);
    const Geometry g =
        make_model("occl-box", kBlackMirror,
                   {{"outer", fx::box(-e / 2, e / 2), "black", ""},
                    {"inner", fx::box(Vector3d::Constant(-0.3), Vector3d::Constant(0.3)), "mirror", ""}});
    const FirstHitArray fha(g);
    const Vector3d d = Vector3d(0.5, -0.3, 0.6).normalized();
    const double p = fha.radius() / 1024;
    const FirstHitResult r = fha.trace(d, p);
    EXPECT_NEAR(r.silhouette, box_area(e, d), pixel_bound(box_perimeter(e, d), p));
    EXPECT_LE(r.unexposed, kTiePixels * p * p);
    EXPECT_LT((r.srp.force + r.lit * d).norm(), 1e-12);
  }
}

namespace {

Geometry lro() {  // the model bench/common.cpp lro_model writes
  const fs::path dir = fx::temp_dir("reference-lro");
  std::ostringstream t;
  t << "name = \"lro\"\nunits = \"m\"\n\n[materials.mli]\nspecular = 0.10\ndiffuse = 0.50\n\n"
    << "[materials.cells]\nspecular = 0.05\ndiffuse = 0.15\n\n[materials.kapton]\nspecular = 0.30\ndiffuse = 0.70\n\n";
  for (const auto& [name, mat] : {std::pair{"bus", "mli"}, {"SA", "cells"}, {"HGA", "kapton"}}) {
    t << "[[components]]\nname = \"" << name << "\"\nmesh = \""
      << (kData / "lro" / (std::string(name) + ".obj")).string() << "\"\nmaterial = \"" << mat << "\"\n"
      << (std::string(name) == "SA" ? "back_material = \"kapton\"\n" : "") << "\n";
  }
  fx::write_text(dir / "lro.toml", t.str());
  Geometry g = load_geometry(dir / "lro.toml");
  fs::remove_all(dir);
  return g;
}

void sanity(const char* name, const Geometry& g) {
  const FirstHitArray fha(g);
  const double R = fha.radius();
  for (const Vector3d& d0 : {Vector3d(0.866, 0.0, 0.5), Vector3d(-0.3, 0.8, -0.52), Vector3d(0.1, -0.2, 0.97)}) {
    const Vector3d d = d0.normalized();
    const FirstHitResult a = fha.trace(d, R / 512, {DragLaw::sentman, 7.5, 1000});
    const FirstHitResult b = fha.trace(d, R / 1024, {DragLaw::sentman, 7.5, 1000});
    std::printf(
        "%s d=(%.3f %.3f %.3f): S=%.6f lit=%.6f unexposed=%.3g m^2 (R=%.4f m), S(R/512)-S(R/1024)=%.3g, "
        "%llu rays in %.3f s (%.2f Mrays/s)\n",
        name, d.x(), d.y(), d.z(), b.silhouette, b.lit, b.unexposed, R, a.silhouette - b.silhouette,
        (unsigned long long)b.rays, b.seconds, b.rays / b.seconds * 1e-6);
    EXPECT_LE(b.silhouette, M_PI * R * R);
    EXPECT_GT(b.silhouette, 0.0);
    EXPECT_NEAR(a.silhouette, b.silhouette, 2e-3 * b.silhouette);
    EXPECT_NEAR(b.silhouette, b.lit + b.unexposed, 1e-9 * b.silhouette);
    EXPECT_TRUE(b.srp.force.allFinite() && b.srp.torque.allFinite() && b.drag.force.allFinite() &&
                b.drag.torque.allFinite());
    EXPECT_LT(b.srp.force.dot(d), 0.0);   // light pushes away from the Sun
    EXPECT_LT(b.drag.force.dot(d), 0.0);  // drag opposes the velocity
  }
}

}  // namespace

TEST(FirstHitArray, AquariusSanity) { sanity("aquarius", load_geometry(kData / "aquarius" / "Aquarius_A.glb")); }
TEST(FirstHitArray, LroSanity) { sanity("lro", lro()); }

TEST(FirstHitArray, BitIdenticalForAnyThreadCount) {
  const Geometry g = lro();
  const FirstHitArray fha(g);
  const Vector3d d = Vector3d(-0.3, 0.8, -0.52).normalized();
  const double p = fha.radius() / 300;
  const DragStream st{DragLaw::sentman, 7.5, 1000};
  const FirstHitResult serial = fha.trace(d, p, st, false);
  EXPECT_TRUE(same(serial, fha.trace(d, p, st, true)));
  for (int threads : {1, 2, tbb::this_task_arena::max_concurrency()}) {
    tbb::task_arena arena(threads);
    FirstHitResult r;
    arena.execute([&] { r = fha.trace(d, p, st, true); });
    EXPECT_TRUE(same(serial, r)) << threads << " threads";
  }
}

TEST(FirstHitArray, RejectsBadInput) {
  const Geometry g = make_model("bad", kBlack, {{"cube", fx::box(Vector3d::Zero(), Vector3d::Ones()), "black", ""}});
  FirstHitArray fha(g);
  const double p = 0.01, nan = std::nan("");
  EXPECT_THROW(fha.trace(Vector3d::Zero(), p), std::invalid_argument);
  EXPECT_THROW(fha.trace(Vector3d(nan, 0, 1), p), std::invalid_argument);
  EXPECT_THROW(fha.trace(Vector3d(INFINITY, 0, 1), p), std::invalid_argument);
  EXPECT_THROW(fha.trace(Vector3d::UnitX(), 0.0), std::invalid_argument);
  EXPECT_THROW(fha.trace(Vector3d::UnitX(), -1.0), std::invalid_argument);
  EXPECT_THROW(fha.trace(Vector3d::UnitX(), nan), std::invalid_argument);
  EXPECT_THROW(fha.trace(Vector3d::UnitX(), fha.radius() / 30000), std::invalid_argument);  // ~2.8e9 rays
  EXPECT_THROW(fha.trace(Vector3d::UnitX(), p, {DragLaw::sentman, 0, 1000}), std::invalid_argument);
  EXPECT_THROW(fha.trace(Vector3d::UnitX(), p, {DragLaw::sentman, 7, -1}), std::invalid_argument);
  EXPECT_NO_THROW(fha.trace(Vector3d(0, 0, 5), p));  // any non-zero length: normalised
  FirstHitArray moved = std::move(fha);
  EXPECT_NO_THROW(moved.trace(Vector3d::UnitX(), p));
}


// Stratified jitter is unbiased: over 32 seeds the cube's mean silhouette lies within 4 standard errors of the
// exact |dx| + |dy| + |dz| (the spread of the seeds gives the standard error), while pixel centres at the same
// pitch alias against the cube's edges. Seed 0 is the classic pixel-centre array.
TEST(FirstHitArray, JitteredIsUnbiasedAndSeedZeroIsCentres) {
  const Geometry g =
      make_model("cube-jitter", kBlack, {{"cube", fx::box(Vector3d::Zero(), Vector3d::Ones()), "black", ""}},
                 Vector3d::Constant(0.5));
  const FirstHitArray fha(g);
  const Vector3d d = Vector3d(0.3, -0.5, 0.8).normalized();
  const double exact = box_area(Vector3d::Ones(), d), p = fha.radius() / 64;
  EXPECT_EQ(fha.trace(d, p, {}, true, 0).silhouette, fha.trace(d, p).silhouette);
  double sum = 0, sum2 = 0;
  const int n = 32;
  for (int seed = 1; seed <= n; ++seed) {
    const double s = fha.trace(d, p, {}, true, uint64_t(seed)).silhouette;
    sum += s, sum2 += s * s;
  }
  const double mean = sum / n, sd = std::sqrt(std::max(0.0, sum2 / n - mean * mean)), se = sd / std::sqrt(n - 1.0);
  EXPECT_GT(sd, 0.0);  // the seeds do move the rays
  EXPECT_LT(std::abs(mean - exact), 4 * se) << "mean " << mean << " exact " << exact << " se " << se;
  EXPECT_LE(sd, pixel_bound(box_perimeter(Vector3d::Ones(), d), p));
}
