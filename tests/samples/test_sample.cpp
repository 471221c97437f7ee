// Sample spacecraft: mesh builders against closed-form geometry, topology counted independently, the planner's
// triangle budget, the mass budget's physical constraints, and the written files (docs/sample-spacecraft.md).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "geometry/error.hpp"
#include "geometry/geometry.hpp"
#include "geometry/mesh.hpp"
#include "geometry/model.hpp"
#include "samples/sample.hpp"

namespace facetray {
namespace {

using Eigen::Vector3d;
namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

Vector3d corner(const SampleMesh& m, size_t t, int k) { return m.vertices[m.triangles[t][k]]; }

double tri_area(const SampleMesh& m, size_t t) {
  return 0.5 * (corner(m, t, 1) - corner(m, t, 0)).cross(corner(m, t, 2) - corner(m, t, 0)).norm();
}

double mesh_area(const SampleMesh& m) {
  double a = 0;
  for (size_t t = 0; t < m.size(); ++t) a += tri_area(m, t);
  return a;
}

// Divergence theorem: V = (1/6) sum a . (b x c) over outward-wound triangles of a closed surface.
double signed_volume(const SampleMesh& m) {
  double v = 0;
  for (size_t t = 0; t < m.size(); ++t) v += corner(m, t, 0).dot(corner(m, t, 1).cross(corner(m, t, 2)));
  return v / 6.0;
}

double longest_edge(const SampleMesh& m) {
  double e = 0;
  for (size_t t = 0; t < m.size(); ++t)
    for (int k = 0; k < 3; ++k) e = std::max(e, (corner(m, t, (k + 1) % 3) - corner(m, t, k)).norm());
  return e;
}

// Counted here, independently of the library: undirected edge -> (uses, sum of +1/-1 per direction).
struct EdgeCensus {
  size_t boundary = 0;       // used by one triangle
  size_t manifold = 0;       // used by two triangles in opposite directions
  size_t inconsistent = 0;   // used by two triangles in the same direction (flipped winding)
  size_t nonmanifold = 0;    // used by three or more
};
EdgeCensus census(const SampleMesh& m) {
  std::map<std::pair<uint32_t, uint32_t>, std::pair<int, int>> edges;
  for (const auto& tri : m.triangles)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = tri[k], b = tri[(k + 1) % 3];
      auto& e = edges[{std::min(a, b), std::max(a, b)}];
      e.first += 1;
      e.second += a < b ? 1 : -1;
    }
  EdgeCensus c;
  for (const auto& [key, e] : edges) {
    if (e.first == 1) ++c.boundary;
    else if (e.first == 2 && e.second == 0) ++c.manifold;
    else if (e.first == 2) ++c.inconsistent;
    else ++c.nonmanifold;
  }
  return c;
}

void expect_closed_outward(const SampleMesh& m, const std::string& what) {
  const EdgeCensus c = census(m);
  EXPECT_EQ(c.boundary, 0u) << what;
  EXPECT_EQ(c.inconsistent, 0u) << what;
  EXPECT_EQ(c.nonmanifold, 0u) << what;
  // Euler: a closed triangulated surface has E = 3F/2.
  EXPECT_EQ(2 * c.manifold, 3 * m.size()) << what;
  EXPECT_GT(signed_volume(m), 0.0) << what;
  EXPECT_TRUE(m.closed) << what;
}

// Shape quality 4 sqrt(3) A / (a^2 + b^2 + c^2): 1 for an equilateral triangle, 0 for a degenerate one.
double min_quality(const SampleMesh& m) {
  double q = 1.0;
  for (size_t t = 0; t < m.size(); ++t) {
    double s = 0;
    for (int k = 0; k < 3; ++k) s += (corner(m, t, (k + 1) % 3) - corner(m, t, k)).squaredNorm();
    q = std::min(q, 4.0 * std::sqrt(3.0) * tri_area(m, t) / s);
  }
  return q;
}

// --- builders against closed forms ---

TEST(SampleMesh, BoxAreaAndVolumeAreExactAndTheSurfaceIsClosed) {
  const double a = 1.2, b = 1.0, c = 1.5;
  for (const std::array<int, 3> n : {std::array<int, 3>{1, 1, 1}, {3, 5, 7}, {12, 10, 15}}) {
    const SampleMesh m = make_box_mesh(Vector3d(a, b, c), n, "g");
    EXPECT_EQ(m.size(), size_t(4 * (n[0] * n[1] + n[1] * n[2] + n[2] * n[0])));
    EXPECT_NEAR(mesh_area(m), 2 * (a * b + b * c + c * a), 1e-12);
    EXPECT_NEAR(signed_volume(m), a * b * c, 1e-12);
    expect_closed_outward(m, "box");
    // V - E + F = 2 for a sphere-like closed surface.
    EXPECT_EQ(static_cast<long>(m.vertices.size()) - static_cast<long>(3 * m.size() / 2) +
                  static_cast<long>(m.size()),
              2);
  }
}

TEST(SampleMesh, PanelIsASingleSidedRectangleFacingMinusX) {
  const double L = 2.2, W = 1.1, border = 0.04;
  for (double sign : {1.0, -1.0}) {
    const PanelGrid g{23, 13, 2};
    const SampleMesh m = make_panel_mesh(L, W, border, sign, g);
    EXPECT_FALSE(m.closed);
    EXPECT_EQ(m.size(), size_t(2 * g.u * g.v));
    EXPECT_NEAR(mesh_area(m), L * W, 1e-12);  // one layer: the area is counted once
    double frame = 0;
    for (size_t t = 0; t < m.size(); ++t) {
      const Vector3d n = (corner(m, t, 1) - corner(m, t, 0)).cross(corner(m, t, 2) - corner(m, t, 0));
      EXPECT_GT(-n.x(), 0.999999 * n.norm());  // front normal -X
      if (m.groups[m.group[t]] == "frame") frame += tri_area(m, t);
    }
    EXPECT_NEAR(frame, L * W - (L - 2 * border) * (W - 2 * border), 1e-12);
    const EdgeCensus c = census(m);
    EXPECT_EQ(c.boundary, size_t(2 * (g.u + g.v)));  // the rim of the grid
    EXPECT_EQ(c.inconsistent + c.nonmanifold, 0u);
    double ymin = 1e9, ymax = -1e9;
    for (const Vector3d& v : m.vertices) ymin = std::min(ymin, v.y()), ymax = std::max(ymax, v.y());
    EXPECT_NEAR(sign > 0 ? ymax : -ymin, L, 1e-15);
    EXPECT_NEAR(sign > 0 ? ymin : ymax, 0.0, 1e-15);
  }
}

// A = (pi r / (6 h^2)) [(r^2 + 4 h^2)^(3/2) - r^3] for a paraboloid of rim radius r and depth h.
double paraboloid_area(double r, double h) {
  return kPi * r / (6 * h * h) * (std::pow(r * r + 4 * h * h, 1.5) - r * r * r);
}

TEST(SampleMesh, DishAreaConvergesToTheParaboloidAtSecondOrder) {
  const double D = 1.0, f = 0.35, r = D / 2, h = r * r / (4 * f);
  const double exact = paraboloid_area(r, h);
  double previous = 0;
  for (int level = 0; level < 5; ++level) {
    const int rings = 8 << level, sectors = 32 << level;
    const SampleMesh m = make_dish_mesh(D, f, rings, sectors);
    EXPECT_EQ(m.size(), size_t(sectors * (2 * rings - 1)));
    const double err = std::abs(mesh_area(m) - exact) / exact;
    // Chord-error bound: an edge e on a surface of smallest principal radius R_c = 2f (at the vertex) tilts by
    // ~e/(2 R_c), so |dA|/A <~ e^2 / (8 R_c^2); bounded here by (e/R_c)^2 to allow for skewed triangles.
    const double bound = std::pow(longest_edge(m) / (2 * f), 2);
    EXPECT_LT(err, bound) << "rings " << rings;
    if (level > 0) EXPECT_GT(previous / err, 3.5) << "halving every edge should quarter the error";
    previous = err;
  }
  EXPECT_LT(previous, 1e-4);
}

TEST(SampleMesh, DishIsAnOpenParaboloidWhoseFrontIsTheConcaveSide) {
  const double D = 1.0, f = 0.35;
  const int rings = 12, sectors = 40;
  const SampleMesh m = make_dish_mesh(D, f, rings, sectors);
  EXPECT_FALSE(m.closed);
  double depth = 0, rim = 0;
  for (const Vector3d& v : m.vertices) {
    const double rho2 = v.y() * v.y() + v.z() * v.z();
    EXPECT_NEAR(v.x(), rho2 / (4 * f), 1e-15);  // on the paraboloid with focus (f, 0, 0)
    depth = std::max(depth, v.x());
    rim = std::max(rim, std::sqrt(rho2));
  }
  EXPECT_NEAR(depth, D * D / (16 * f), 1e-15);
  EXPECT_NEAR(rim, D / 2, 1e-15);
  for (size_t t = 0; t < m.size(); ++t) {
    const Vector3d n = (corner(m, t, 1) - corner(m, t, 0)).cross(corner(m, t, 2) - corner(m, t, 0));
    // The concave side's normal points back toward the axis and forward (+X); the focus lies in front.
    EXPECT_GT(n.x(), 0.0);
    EXPECT_GT(n.dot(Vector3d(f, 0, 0) - corner(m, t, 0)), 0.0);
  }
  const EdgeCensus c = census(m);
  EXPECT_EQ(c.boundary, size_t(sectors));  // only the rim is open
  EXPECT_EQ(c.inconsistent + c.nonmanifold, 0u);
}

// 1 - sin(x)/x <= x^2/6: the side (x = pi/n) and the caps (x = 2 pi/n) of the inscribed prism fall short of
// 2 pi r L and 2 pi r^2 by at most these fractions.
double cylinder_bound(double r, double L, int n) {
  const double x = kPi / n;
  return x * x / 6 * (L + 4 * r) / (L + r);
}

TEST(SampleMesh, CylinderIsAClosedPrismConvergingToTheCylinder) {
  const double r = 0.025, L = 2.0;
  double previous = 0;
  for (int sectors : {12, 24, 48, 96}) {
    const int rings = 10;
    const SampleMesh m = make_cylinder_mesh(r, L, rings, sectors, "boom");
    EXPECT_EQ(m.size(), size_t(2 * sectors * (rings + 1)));
    // Inscribed regular n-gon prism: side n 2 r sin(pi/n) L, two caps (n/2) r^2 sin(2 pi/n) each.
    const double n = sectors;
    const double prism = n * 2 * r * std::sin(kPi / n) * L + n * r * r * std::sin(2 * kPi / n);
    EXPECT_NEAR(mesh_area(m), prism, 1e-12);
    EXPECT_NEAR(signed_volume(m), n / 2 * r * r * std::sin(2 * kPi / n) * L, 1e-14);
    expect_closed_outward(m, "cylinder");
    const double exact = 2 * kPi * r * L + 2 * kPi * r * r;
    const double err = (exact - mesh_area(m)) / exact;
    EXPECT_GT(err, 0.0);  // sin(x) < x: the inscribed prism is always smaller
    EXPECT_LT(err, cylinder_bound(r, L, sectors));
    if (previous > 0) EXPECT_NEAR(previous / err, 4.0, 0.05);
    previous = err;
  }
}

// --- the assembled sample ---

TEST(Sample, TriangleCountIsWithinTenPercentOfTheRequest) {
  for (int64_t n : {2'000, 20'000, 200'000}) {
    const std::vector<SamplePart> parts = build_sample(SampleOptions{n});
    size_t total = 0;
    for (const SamplePart& p : parts) total += p.mesh.size();
    EXPECT_LE(std::abs(static_cast<double>(total) - n), 0.10 * n) << n;
    EXPECT_EQ(static_cast<int64_t>(total), plan_sample_resolution(n).triangles());
  }
  // The plan alone (no meshes) over the whole allowed range, log-spaced.
  for (double n = kSampleMinTriangles; n <= kSampleMaxTriangles; n *= 1.37) {
    const int64_t target = std::llround(n);
    EXPECT_LE(std::abs(static_cast<double>(plan_sample_resolution(target).triangles() - target)), 0.10 * target)
        << target;
  }
  EXPECT_LE(std::abs(static_cast<double>(plan_sample_resolution(kSampleMaxTriangles).triangles()) - 2e7), 2e6);
}

TEST(Sample, RequestsOutsideTheRangeAreInputErrors) {
  EXPECT_THROW(plan_sample_resolution(kSampleMinTriangles - 1), InputError);
  EXPECT_THROW(plan_sample_resolution(kSampleMaxTriangles + 1), InputError);
  EXPECT_THROW(plan_sample_resolution(0), InputError);
}

TEST(Sample, PartsHaveTheDocumentedShapesAndTopology) {
  const std::vector<SamplePart> parts = build_sample(SampleOptions{20'000});
  std::vector<std::string> names;
  for (const SamplePart& p : parts) names.push_back(p.name);
  EXPECT_EQ(names, (std::vector<std::string>{"bus", "yoke_py", "wing_py", "yoke_my", "wing_my", "hga_mast",
                                             "hga_dish", "mag_boom", "magnetometer"}));
  std::map<std::string, const SamplePart*> by;
  for (const SamplePart& p : parts) by[p.name] = &p;
  // Dimensions from docs/sample-spacecraft.md.
  EXPECT_NEAR(mesh_area(by["bus"]->mesh), 2 * (1.2 * 1.0 + 1.0 * 1.5 + 1.5 * 1.2), 1e-10);
  EXPECT_NEAR(signed_volume(by["bus"]->mesh), 1.2 * 1.0 * 1.5, 1e-10);
  EXPECT_NEAR(mesh_area(by["wing_py"]->mesh), 2.2 * 1.1, 1e-11);
  EXPECT_NEAR(mesh_area(by["wing_my"]->mesh), 2.2 * 1.1, 1e-11);
  const double dish = paraboloid_area(0.5, 0.25 / 1.4);
  EXPECT_NEAR(mesh_area(by["hga_dish"]->mesh), dish, dish * std::pow(longest_edge(by["hga_dish"]->mesh) / 0.7, 2));
  const double boom = 2 * kPi * 0.025 * 2.0 + 2 * kPi * 0.025 * 0.025;
  const int boom_sectors = plan_sample_resolution(20'000).boom_sectors;
  EXPECT_NEAR(mesh_area(by["mag_boom"]->mesh), boom, boom * cylinder_bound(0.025, 2.0, boom_sectors));

  for (const SamplePart& p : parts) {
    if (p.mesh.closed) expect_closed_outward(p.mesh, p.name);
    EXPECT_GT(min_quality(p.mesh), 0.01) << p.name << ": degenerate or sliver triangle";
    for (const auto& t : p.mesh.triangles) EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) << p.name;
    EXPECT_EQ(p.mesh.group.size(), p.mesh.size());
  }
  // The open parts: thin two-sided panels and the dish, each with a back material.
  for (const char* open : {"wing_py", "wing_my", "hga_dish"}) {
    EXPECT_FALSE(by[open]->mesh.closed) << open;
    EXPECT_FALSE(by[open]->back_material.empty()) << open;
    EXPECT_NE(by[open]->back_material, by[open]->material) << open;
  }
  EXPECT_EQ(census(by["hga_dish"]->mesh).boundary, size_t(plan_sample_resolution(20'000).dish_sectors));
  // The wings are not mirror images: unequal yokes and hinge heights give a net torque (docs).
  EXPECT_NE(by["wing_py"]->translate.y(), -by["wing_my"]->translate.y());
  EXPECT_NE(by["wing_py"]->translate.z(), by["wing_my"]->translate.z());
}

TEST(Sample, OutputIsDeterministic) {
  const std::vector<SamplePart> a = build_sample(SampleOptions{5'000}), b = build_sample(SampleOptions{5'000});
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].mesh.triangles, b[i].mesh.triangles);
    EXPECT_EQ(a[i].mesh.vertices, b[i].mesh.vertices);
  }
  EXPECT_EQ(sample_model_toml(plan_sample_resolution(5'000)), sample_model_toml(plan_sample_resolution(5'000)));
}

TEST(Sample, MassPropertiesArePhysical) {
  const SampleMassProperties mp = sample_mass_properties();
  EXPECT_NEAR(mp.mass, 404.9, 1e-9);  // the budget's sum in docs/sample-spacecraft.md
  const Eigen::Matrix3d& I = mp.inertia;
  EXPECT_LT((I - I.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
  const Vector3d p = es.eigenvalues();  // ascending
  EXPECT_GT(p[0], 0.0);
  EXPECT_GE(p[0] + p[1], p[2]);  // triangle inequality of principal moments of any real body
  // Bounding radius: every mass element lies within 4 m of the centre of mass, so I_ii < M (4 m)^2.
  EXPECT_LT(p[2], mp.mass * 16.0);
  // The centre of mass is off the bus centre (0, 0, 0.75) and off the body origin, and inside the bus.
  EXPECT_GT((mp.centre_of_mass - Vector3d(0, 0, 0.75)).norm(), 0.01);
  EXPECT_GT(mp.centre_of_mass.norm(), 0.5);
  EXPECT_LT(std::abs(mp.centre_of_mass.x()), 0.6);
  EXPECT_LT(std::abs(mp.centre_of_mass.y()), 0.5);
  EXPECT_GT(mp.centre_of_mass.z(), 0.0);
  EXPECT_LT(mp.centre_of_mass.z(), 1.5);
}

// --- files ---

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("facetray_test_sample_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SampleFiles, WritesLoadableModelAndRefusesToOverwrite) {
  const fs::path dir = fresh_dir("write");
  const fs::path model = write_sample(dir, SampleOptions{3'000}, false);
  EXPECT_EQ(model, dir / "sample-sat.toml");
  ASSERT_TRUE(fs::is_regular_file(model));
  for (const std::string& name : sample_component_names()) EXPECT_TRUE(fs::is_regular_file(dir / (name + ".obj")));
  for (const auto& e : fs::directory_iterator(dir))  // no temporaries left behind
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();

  // The project's own parser accepts every key, including [mass], and warns about nothing.
  const ModelSpec spec = load_model_spec(model);
  EXPECT_TRUE(spec.warnings.empty()) << (spec.warnings.empty() ? "" : spec.warnings.front());
  EXPECT_EQ(spec.name, "sample-sat");
  std::vector<std::string> names;
  for (const ComponentSpec& c : spec.components) names.push_back(c.name);
  EXPECT_EQ(names, sample_component_names());
  const SampleMassProperties mp = sample_mass_properties();
  EXPECT_LT((spec.reference_point - mp.centre_of_mass).cwiseAbs().maxCoeff(), 0.51e-4);  // printed to 0.1 mm
  ASSERT_TRUE(spec.mass.has_value());
  EXPECT_NEAR(*spec.mass, mp.mass, 1e-3);
  ASSERT_TRUE(spec.inertia.has_value());
  EXPECT_LT((*spec.inertia - mp.inertia).cwiseAbs().maxCoeff(), 0.51e-3);
  for (const ComponentSpec& c : spec.components) {
    const bool open = c.name == "wing_py" || c.name == "wing_my" || c.name == "hga_dish";
    EXPECT_EQ(c.back_material.has_value(), open) << c.name;
  }

  // Refusal without --force leaves the files alone; with it, they are rewritten identically.
  const std::string before = slurp(model);
  EXPECT_THROW(write_sample(dir, SampleOptions{3'000}, false), InputError);
  EXPECT_EQ(slurp(model), before);
  fs::remove(model);
  EXPECT_THROW(write_sample(dir, SampleOptions{3'000}, false), InputError) << "an existing mesh also blocks";
  EXPECT_NO_THROW(write_sample(dir, SampleOptions{3'000}, true));
  EXPECT_EQ(slurp(model), before);
  fs::remove_all(dir);
}

TEST(SampleFiles, SameRequestGivesByteIdenticalFiles) {
  const fs::path a = fresh_dir("det_a"), b = fresh_dir("det_b");
  write_sample(a, SampleOptions{4'000}, false);
  write_sample(b, SampleOptions{4'000}, false);
  for (const auto& e : fs::directory_iterator(a))
    EXPECT_EQ(slurp(e.path()), slurp(b / e.path().filename())) << e.path().filename();
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(SampleFiles, ObjMeshesReadBackThroughAssimp) {
  const fs::path dir = fresh_dir("obj");
  write_sample(dir, SampleOptions{2'500}, false);
  const SampleResolution res = plan_sample_resolution(2'500);
  for (const std::string& name : sample_component_names()) {
    const SamplePart part = build_sample_part(name, res);
    const RawMesh raw = read_mesh(dir / (name + ".obj"));
    ASSERT_EQ(raw.triangles.size(), part.mesh.size()) << name;
    double area = 0;
    for (const auto& t : raw.triangles)
      area += 0.5 * (raw.vertices[t[1]] - raw.vertices[t[0]]).cross(raw.vertices[t[2]] - raw.vertices[t[0]]).norm();
    // assimp stores vertices as 32-bit floats (ai_real), so agreement is to float precision only.
    EXPECT_NEAR(area, mesh_area(part.mesh), 1e-6 * mesh_area(part.mesh)) << name;
    std::set<std::string> got(raw.material_names.begin(), raw.material_names.end());
    EXPECT_EQ(got, std::set<std::string>(part.mesh.groups.begin(), part.mesh.groups.end())) << name;
    // Every usemtl name either is mapped or falls back to the component's material, never to nothing.
    for (const std::string& g : part.mesh.groups)
      if (!part.material_map.empty()) EXPECT_TRUE(part.material_map.count(g)) << name << " " << g;
  }
  fs::remove_all(dir);
}

TEST(SampleFiles, LoadsAsGeometryThatPassesTheMeshChecks) {
  const fs::path dir = fresh_dir("load");
  const int64_t n = 6'000;
  const fs::path model = write_sample(dir, SampleOptions{n}, false);
  const Geometry g = load_geometry(model);
  EXPECT_TRUE(g.warnings.empty()) << (g.warnings.empty() ? "" : g.warnings.front());
  EXPECT_EQ(g.units_warning, "");
  EXPECT_EQ(g.degenerate_dropped, 0u);
  EXPECT_EQ(g.nonmanifold_edges, 0u);
  const SampleResolution res = plan_sample_resolution(n);
  EXPECT_EQ(static_cast<int64_t>(g.size()), res.triangles());
  ASSERT_EQ(g.components.size(), sample_component_names().size());
  for (size_t i = 0; i < g.components.size(); ++i) {
    const ComponentInfo& c = g.components[i];
    const SamplePart part = build_sample_part(sample_component_names()[i], res);
    EXPECT_EQ(c.name, part.name);
    EXPECT_EQ(c.triangle_count, part.mesh.size()) << c.name;
    EXPECT_NEAR(c.area, mesh_area(part.mesh), 1e-6 * mesh_area(part.mesh)) << c.name;
    EXPECT_EQ(c.degenerate_dropped, 0u) << c.name;
    if (part.mesh.closed) {
      EXPECT_EQ(c.orientation, "outward") << c.name;
      EXPECT_EQ(c.open_edges, 0u) << c.name;
    } else {
      EXPECT_EQ(c.orientation, "open") << c.name;
      EXPECT_EQ(c.open_edges, census(part.mesh).boundary) << c.name;  // the rim only: seams are welded
    }
  }
  // Materials bound through the usemtl map: the wing frame strip is CFRP, the rest cells, the back CFRP.
  const int cells = g.spec.material_index("solar_cells"), cfrp = g.spec.material_index("cfrp");
  ASSERT_GE(cells, 0);
  ASSERT_GE(cfrp, 0);
  for (const ComponentInfo& c : g.components) {
    if (c.name != "wing_py" && c.name != "wing_my") continue;
    double frame = 0, cell = 0;
    for (uint32_t t = c.first_triangle; t < c.first_triangle + c.triangle_count; ++t) {
      (g.front_material[t] == cfrp ? frame : cell) += g.area(t);
      EXPECT_EQ(g.back_material(t), cfrp);
      EXPECT_NEAR(g.normal(t).x(), -1.0, 1e-9);  // cells face -X
    }
    EXPECT_NEAR(frame, 2.2 * 1.1 - 2.12 * 1.02, 1e-6) << c.name;
    EXPECT_NEAR(cell, 2.12 * 1.02, 1e-6) << c.name;
  }
  // The bus: MLI everywhere but the 1.2 m x 1.0 m +Z radiator face, which carries optical solar reflectors.
  const int osr = g.spec.material_index("osr"), mli = g.spec.material_index("mli");
  ASSERT_GE(osr, 0);
  ASSERT_GE(mli, 0);
  double radiator = 0, blanket = 0;
  for (uint32_t t = g.components[0].first_triangle; t < g.components[0].triangle_count; ++t) {
    (g.front_material[t] == osr ? radiator : blanket) += g.area(t);
    if (g.front_material[t] == osr) EXPECT_NEAR(g.normal(t).z(), 1.0, 1e-9);
    else EXPECT_EQ(g.front_material[t], mli);
  }
  EXPECT_NEAR(radiator, 1.2 * 1.0, 1e-6);
  EXPECT_NEAR(blanket, 9.0 - 1.2, 1e-6);

  const Eigen::AlignedBox3d box = g.bbox();  // the documented envelope
  EXPECT_NEAR(box.min().x(), -2.70, 1e-6);
  EXPECT_NEAR(box.max().x(), 0.85 + 1.0 / (16 * 0.35), 1e-6);
  EXPECT_NEAR(box.min().y(), -0.95 - 2.2, 1e-6);
  EXPECT_NEAR(box.max().y(), 0.80 + 2.2, 1e-6);
  EXPECT_NEAR(box.min().z(), 0.0, 1e-6);
  EXPECT_NEAR(box.max().z(), 1.5, 1e-6);
  fs::remove_all(dir);
}

#ifdef FACETRAY_EXE
int run_cli(const std::string& args) {
  const int status = std::system((std::string("\"") + FACETRAY_EXE + "\" " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(SampleCli, ExitCodes) {
  if (!fs::is_regular_file(FACETRAY_EXE)) GTEST_SKIP() << "facetray binary not built";
  const fs::path dir = fresh_dir("cli");
  EXPECT_EQ(run_cli("sample --out " + dir.string() + " --triangles 2e3"), 0);
  EXPECT_TRUE(fs::is_regular_file(dir / "sample-sat.toml"));
  EXPECT_EQ(run_cli("sample --out " + dir.string() + " --triangles 2000"), 2);  // exists, no --force
  EXPECT_EQ(run_cli("sample --out " + dir.string() + " --triangles 2000 --force"), 0);
  EXPECT_EQ(run_cli("sample --out " + dir.string() + " --force --triangles 1999"), 2);
  EXPECT_EQ(run_cli("sample --out " + dir.string() + " --force --triangles 3.5"), 2);
  EXPECT_EQ(run_cli("sample --out " + dir.string() + " --force --triangles lots"), 2);
  fs::remove_all(dir);
}
#endif

}  // namespace
}  // namespace facetray
