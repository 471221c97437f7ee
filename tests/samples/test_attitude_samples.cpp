// The attitude samples (docs/sample-spacecraft.md): each loads and passes the mesh checks, its inertia equals a
// closed-form sum written here from the documented dimensions (textbook per-axis formulas, rotated and shifted),
// its reference point is that centre of mass, and the CubeSail's controller file carries the r x F axis signs.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <toml++/toml.h>

#include "geometry/error.hpp"
#include "geometry/geometry.hpp"
#include "geometry/model.hpp"
#include "samples/attitude_samples.hpp"

namespace facetray {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

// --- an independent mass budget: principal moments in the part's own axes, rotated, then parallel-axis shifted ---
struct Body {
  double m = 0;
  Vector3d first = Vector3d::Zero();
  Matrix3d about_origin = Matrix3d::Zero();  // inertia about the body origin
  // A part with principal moments p along the columns of R (its own axes), centroid c.
  void add(double mass, const Vector3d& c, const Vector3d& p, const Matrix3d& R = Matrix3d::Identity()) {
    m += mass;
    first += mass * c;
    about_origin += R * p.asDiagonal() * R.transpose() +
                    mass * (c.squaredNorm() * Matrix3d::Identity() - c * c.transpose());
  }
  Vector3d com() const { return first / m; }
  Matrix3d about_com() const {
    const Vector3d g = com();
    return about_origin - m * (g.squaredNorm() * Matrix3d::Identity() - g * g.transpose());
  }
};
// Solid box a x b x c: I_x = m (b^2 + c^2) / 12, ...
Vector3d box(double m, double a, double b, double c) {
  return Vector3d(b * b + c * c, a * a + c * c, a * a + b * b) * (m / 12);
}
// Solid cylinder about z: I_z = m r^2 / 2, I_x = m (3 r^2 + h^2) / 12.
Vector3d cylinder(double m, double r, double h) {
  const double t = m * (3 * r * r + h * h) / 12;
  return Vector3d(t, t, m * r * r / 2);
}
// Thin-walled open tube about z: I_z = m r^2, I_x = m (r^2 / 2 + h^2 / 12).
Vector3d tube(double m, double r, double h) {
  const double t = m * (r * r / 2 + h * h / 12);
  return Vector3d(t, t, m * r * r);
}

// --- the written files ---
struct Loaded {
  fs::path dir, model;
  ModelSpec spec;
  Geometry geometry;
};

Loaded write_and_load(const std::string& name) {
  Loaded l;
  l.dir = fs::temp_directory_path() / ("facetray_test_attitude_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(l.dir);
  l.model = write_named_sample(name, l.dir, SampleOptions{}, false);
  l.spec = load_model_spec(l.model);
  l.geometry = load_geometry(l.model);
  return l;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const ComponentInfo& component(const Geometry& g, const std::string& name) {
  for (const ComponentInfo& c : g.components)
    if (c.name == name) return c;
  throw std::runtime_error("no component " + name);
}

// Area of the triangles whose front material is `material`.
double material_area(const Geometry& g, const std::string& material) {
  const int id = g.spec.material_index(material);
  double a = 0;
  for (uint32_t t = 0; t < g.size(); ++t)
    if (g.front_material[t] == id) a += g.area(t);
  return a;
}

// The prism over a regular n-gon inscribed in radius r, height h: mantle n 2 r sin(pi/n) h, two caps.
double prism_area(double r, double h, int n) {
  return n * 2 * r * std::sin(kPi / n) * h + n * r * r * std::sin(2 * kPi / n);
}

// Every sample: no warnings, nothing degenerate or non-manifold, closed parts outward, symmetric positive-definite
// inertia, and the written inertia / reference point equal to the independent budget.
void common_checks(const Loaded& l, const Body& b) {
  EXPECT_TRUE(l.spec.warnings.empty()) << (l.spec.warnings.empty() ? "" : l.spec.warnings.front());
  EXPECT_TRUE(l.geometry.warnings.empty()) << (l.geometry.warnings.empty() ? "" : l.geometry.warnings.front());
  EXPECT_EQ(l.geometry.degenerate_dropped, 0u);
  EXPECT_EQ(l.geometry.nonmanifold_edges, 0u);
  for (const ComponentInfo& c : l.geometry.components)
    if (c.orientation != "open") {
      EXPECT_EQ(c.orientation, "outward") << c.name;
      EXPECT_EQ(c.open_edges, 0u) << c.name;
    }
  ASSERT_TRUE(l.spec.mass && l.spec.inertia);
  EXPECT_NEAR(*l.spec.mass, b.m, 1e-6);
  EXPECT_LT((l.spec.reference_point - b.com()).cwiseAbs().maxCoeff(), 0.51e-6);  // printed to 1 um
  const Matrix3d& I = *l.spec.inertia;
  EXPECT_LT((I - b.about_com()).cwiseAbs().maxCoeff(), 0.51e-6 + 1e-9 * I.norm());  // printed to 1e-6 kg m^2
  EXPECT_LT((I - I.transpose()).cwiseAbs().maxCoeff(), 1e-15);
  const Eigen::SelfAdjointEigenSolver<Matrix3d> es(I);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
  // Every design is symmetric about its body axes: the body axes are the principal axes.
  EXPECT_LT((I - Matrix3d(I.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 1e-12 * I.norm());
  const Vector3d p = I.diagonal();
  EXPECT_LE(p.maxCoeff(), p.sum() - p.maxCoeff() + 1e-12);  // triangle inequality of any real body
}

TEST(AttitudeSamples, NamesAndUnknownNames) {
  EXPECT_EQ(sample_names(), (std::vector<std::string>{"sat", "shuttlecock", "gg-boom", "spinner", "dual-spinner",
                                                      "cubesail"}));
  try {
    check_sample_name("spiner");
    FAIL() << "unknown name accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'spiner'"), std::string::npos) << what;
    for (const std::string& n : sample_names()) EXPECT_NE(what.find(n), std::string::npos) << what;
  }
  EXPECT_THROW(build_attitude_sample("sat"), InputError);  // the sat has its own builder (sample.hpp)
  EXPECT_EQ(sample_stem("sat"), "sample-sat");
  EXPECT_EQ(sample_stem("gg-boom"), "sample-gg-boom");
}

TEST(AttitudeSamples, Shuttlecock) {
  const Loaded l = write_and_load("shuttlecock");
  const double sweep = 25 * kPi / 180, L = 0.30, W = 0.10;
  Body b;
  b.add(3.0, Vector3d::Zero(), box(3.0, 0.34, 0.10, 0.10));
  b.add(0.6, Vector3d(0.12, 0, 0), box(0.6, 0.08, 0.09, 0.09));
  for (const Vector3d& e : {Vector3d(0, 1, 0), Vector3d(0, -1, 0), Vector3d(0, 0, 1), Vector3d(0, 0, -1)}) {
    // A thin plate's own moments: about the span m W^2/12, across it m L^2/12, about the normal the sum.
    const Vector3d span = Vector3d(-std::sin(sweep), 0, 0) + std::cos(sweep) * e, width = Vector3d::UnitX().cross(e);
    Matrix3d R;
    R << span, width, span.cross(width);
    const Vector3d c = Vector3d(-0.17, 0, 0) + 0.05 * e + 0.15 * span;
    b.add(0.1, c, Vector3d(W * W, L * L, L * L + W * W) * (0.1 / 12), R);
  }
  common_checks(l, b);
  const Matrix3d& I = *l.spec.inertia;
  EXPECT_NEAR(I(1, 1), I(2, 2), 1e-12);  // four-fold symmetric about the flight axis
  EXPECT_LT(I(0, 0), I(1, 1));
  EXPECT_LT(l.spec.reference_point.x(), 0.0);  // the feathers pull the centre of mass aft of the bus centre
  // Areas: the bus 2 (2 x 0.34 x 0.1 + 0.01), each feather 0.3 x 0.1 (one layer).
  EXPECT_NEAR(component(l.geometry, "bus").area, 0.156, 1e-12);
  for (const char* f : {"feather_py", "feather_my", "feather_pz", "feather_mz"})
    EXPECT_NEAR(component(l.geometry, f).area, L * W, 1e-12) << f;
  // The feathers' fronts face the flow (+X) and sweep aft: tips at x = -0.17 - 0.3 sin 25 deg.
  EXPECT_NEAR(l.geometry.bbox().min().x(), -0.17 - L * std::sin(sweep), 1e-9);
  EXPECT_NEAR(l.geometry.bbox().max().y(), 0.05 + L * std::cos(sweep), 1e-9);
  for (const ComponentInfo& c : l.geometry.components)
    if (c.name != "bus")
      for (uint32_t t = c.first_triangle; t < c.first_triangle + c.triangle_count; ++t)
        EXPECT_NEAR(l.geometry.normal(t).x(), std::cos(sweep), 1e-9) << c.name;
  // LEO free-molecular drag at about 400 km (docs): Sentman with s = V / sqrt(2 R T / M) near 7.5.
  EXPECT_EQ(l.spec.drag.model, "sentman");
  const double s = *l.spec.drag.velocity / std::sqrt(2 * 8.314462618 * *l.spec.drag.temperature /
                                                      (*l.spec.drag.molar_mass * 1e-3));
  EXPECT_NEAR(s, 7.52, 0.01);
  fs::remove_all(l.dir);
}

TEST(AttitudeSamples, GravityGradientBoom) {
  const Loaded l = write_and_load("gg-boom");
  Body b;
  b.add(20.0, Vector3d::Zero(), box(20.0, 0.40, 0.30, 0.30));
  b.add(1.0, Vector3d(0, 0, 0.14 + 2.0), tube(1.0, 0.015, 4.0));
  b.add(2.0, Vector3d(0, 0, 4.18), box(2.0, 0.1, 0.1, 0.1));
  common_checks(l, b);
  const Vector3d p = l.spec.inertia->diagonal();
  // Lagrange region (Hughes, Spacecraft Attitude Dynamics, ch. 9): I_pitch > I_roll > I_yaw, here I_y > I_x > I_z.
  EXPECT_GT(p.y(), p.x());
  EXPECT_LT(p.y() - p.x(), 0.01 * p.x());  // "slightly": only the bus's 0.4 m x 0.3 m footprint separates them
  EXPECT_GT(p.x(), 50 * p.z());
  const double k1 = (p.y() - p.z()) / p.x(), k3 = (p.y() - p.x()) / p.z();
  EXPECT_GT(k1 * k3, 0.0);
  EXPECT_GT(1 + 3 * k1 + k1 * k3, 4 * std::sqrt(k1 * k3));  // roll-yaw stability (Hughes eq. 9.4.x)
  EXPECT_NEAR(component(l.geometry, "bus").area, 2 * (0.4 * 0.3 + 0.3 * 0.3 + 0.4 * 0.3), 1e-12);
  EXPECT_NEAR(component(l.geometry, "boom").area, prism_area(0.015, 4.0, 16), 1e-12);
  EXPECT_NEAR(component(l.geometry, "tip_mass").area, 0.06, 1e-12);
  EXPECT_NEAR(l.geometry.bbox().max().z(), 4.23, 1e-12);
  fs::remove_all(l.dir);
}

TEST(AttitudeSamples, Spinner) {
  const Loaded l = write_and_load("spinner");
  Body b;
  b.add(60.0, Vector3d::Zero(), cylinder(60.0, 0.5, 0.5));
  b.add(5.0, Vector3d::Zero(), tube(5.0, 0.5, 0.5));
  common_checks(l, b);
  const Vector3d p = l.spec.inertia->diagonal();
  EXPECT_NEAR(p.x(), p.y(), 1e-12);
  EXPECT_GT(p.z() / p.x(), 1.4);  // a major-axis spinner with margin (docs: 1.527)
  EXPECT_LT(p.z() / p.x(), 1.6);
  EXPECT_NEAR(p.z() / p.x(), 8.75 / 5.729167, 1e-6);
  EXPECT_NEAR(component(l.geometry, "drum").area, prism_area(0.5, 0.5, 48), 1e-11);
  EXPECT_NEAR(material_area(l.geometry, "mli"), 2 * 48 * 0.25 / 2 * std::sin(2 * kPi / 48), 1e-12);
  EXPECT_FALSE(l.spec.wheel_momentum.has_value());
  fs::remove_all(l.dir);
}

TEST(AttitudeSamples, DualSpinner) {
  const Loaded l = write_and_load("dual-spinner");
  Body b;
  b.add(140.0, Vector3d::Zero(), cylinder(140.0, 0.4, 1.6));
  b.add(5.0, Vector3d::Zero(), tube(5.0, 0.4, 1.6));
  b.add(5.0, Vector3d::Zero(), cylinder(5.0, 0.15, 0.05));
  common_checks(l, b);
  const Vector3d p = l.spec.inertia->diagonal();
  EXPECT_LT(p.z(), 0.5 * p.x());  // prolate: spin about the minor axis
  ASSERT_TRUE(l.spec.wheel_momentum.has_value());
  EXPECT_EQ(*l.spec.wheel_momentum, Vector3d(0, 0, 20.0));
  // Dual-spin condition I_z w + h > I_x w (Likins 1967; Hughes ch. 7) holds for platform rates below
  // h / (I_x - I_z) = 0.80 rad/s: far above a despun platform (0) or a slow roll (0.1 rad/s).
  const double h = l.spec.wheel_momentum->z(), limit = h / (p.x() - p.z());
  EXPECT_NEAR(limit, 0.80, 0.005);
  for (double w : {0.0, 0.0011, 0.1}) EXPECT_GT(p.z() * w + h, p.x() * w) << w;
  // The rotor: a 5 kg disc of radius 0.15 m spins at h / I_w, 3,400 rpm.
  EXPECT_NEAR(h / (5.0 * 0.15 * 0.15 / 2) * 60 / (2 * kPi), 3395, 1);
  EXPECT_NEAR(component(l.geometry, "body").area, prism_area(0.4, 1.6, 40), 1e-11);
  fs::remove_all(l.dir);
}

TEST(AttitudeSamples, CubeSailModelAndController) {
  const Loaded l = write_and_load("cubesail");
  Body b;
  b.add(3.4, Vector3d(-0.175, 0, 0), box(3.4, 0.34, 0.1, 0.1));
  // A plate in the y-z plane of extent a (y) x c (z): I_x = m (a^2 + c^2)/12, I_y = m c^2/12, I_z = m a^2/12.
  auto plate = [](double m, double a, double c) -> Vector3d { return Vector3d(a * a + c * c, c * c, a * a) * (m / 12); };
  b.add(0.12, Vector3d::Zero(), plate(0.12, 5, 5));
  b.add(0.03, Vector3d(0, 2.375, 0), plate(0.03, 0.25, 4.0));
  b.add(0.03, Vector3d(0, -2.375, 0), plate(0.03, 0.25, 4.0));
  b.add(0.03, Vector3d(0, 0, 2.375), plate(0.03, 4.0, 0.25));
  b.add(0.03, Vector3d(0, 0, -2.375), plate(0.03, 4.0, 0.25));
  const double boom = 5 / std::sqrt(2.0);
  for (double sy : {1.0, -1.0})
    for (double sz : {1.0, -1.0}) {  // slender rod: m L^2/12 about both axes across it
      const Vector3d e = Vector3d(0, sy, sz) / std::sqrt(2.0);
      Matrix3d R;
      R << e, Vector3d::UnitX(), e.cross(Vector3d::UnitX());
      b.add(0.1, e * boom / 2, Vector3d(0, 1, 1) * (0.1 * boom * boom / 12), R);
    }
  common_checks(l, b);
  const Vector3d p = l.spec.inertia->diagonal();
  EXPECT_NEAR(p.y(), p.z(), 1e-12);
  EXPECT_GT(p.x(), p.y());
  // Areas: the film plate 25 m^2 (one two-sided layer), each strip 4.0 x 0.25 m, the film the rest.
  EXPECT_NEAR(component(l.geometry, "sail").area, 25.0, 1e-12);
  for (const char* m : {"rcd_py", "rcd_my", "rcd_pz", "rcd_mz"})
    EXPECT_NEAR(material_area(l.geometry, m), 1.0, 1e-12) << m;
  EXPECT_NEAR(material_area(l.geometry, "sail"), 21.0, 1e-12);
  EXPECT_NEAR(l.geometry.bbox().max().x(), 0.0, 1e-15);  // nothing sunward of the film
  const ModelSpec& spec = l.spec;
  const Material& film = spec.materials[spec.material_index("sail")];
  EXPECT_NEAR(film.specular, 0.88, 1e-12);
  EXPECT_NEAR(film.diffuse, 0.05, 1e-12);

  // The controller file: TOML, four panels, states equal to the model's (off), axes from r x F.
  const toml::table root = toml::parse(slurp(l.dir / "cubesail-rcd.toml"));
  const toml::table* rcd = root["rcd"].as_table();
  ASSERT_NE(rcd, nullptr);
  EXPECT_EQ((*rcd)["target"].value<std::string>(), "sun:axis=+x");
  const double kp = (*rcd)["kp"].value<double>().value(), kd = (*rcd)["kd"].value<double>().value();
  const double deadband = (*rcd)["deadband"].value<double>().value();
  const double interval = (*rcd)["update_interval"].value<double>().value();
  const toml::array* panels = (*rcd)["panels"].as_array();
  ASSERT_NE(panels, nullptr);
  ASSERT_EQ(panels->size(), 4u);
  std::map<std::string, std::string> axis_of;
  for (const toml::node& node : *panels) {
    const toml::table& t = *node.as_table();
    const std::string material = t["material"].value<std::string>().value();
    axis_of[material] = t["axis"].value<std::string>().value();
    const Material& model = spec.materials[spec.material_index(material)];
    EXPECT_DOUBLE_EQ(t["off"]["specular"].value<double>().value(), model.specular) << material;
    EXPECT_DOUBLE_EQ(t["off"]["diffuse"].value<double>().value(), model.diffuse) << material;
    EXPECT_DOUBLE_EQ(t["on"]["specular"].value<double>().value(), 0.7) << material;
    EXPECT_DOUBLE_EQ(t["on"]["diffuse"].value<double>().value(), 0.1) << material;
    // Switched on, the strip pushes harder along -X at its own centroid r: torque (r - p) x (-X).
    const int id = spec.material_index(material);
    Vector3d r = Vector3d::Zero();
    double area = 0;
    for (uint32_t k = 0; k < l.geometry.size(); ++k)
      if (l.geometry.front_material[k] == id) {
        const auto& tri = l.geometry.triangles[k];
        const Vector3d c = (l.geometry.vertices[tri[0]] + l.geometry.vertices[tri[1]] + l.geometry.vertices[tri[2]]) / 3;
        r += l.geometry.area(k) * c;
        area += l.geometry.area(k);
      }
    const Vector3d torque = (r / area - spec.reference_point).cross(-Vector3d::UnitX());
    int a = 0;
    torque.cwiseAbs().maxCoeff(&a);
    const std::string want = std::string(torque[a] > 0 ? "+" : "-") + "xyz"[a];
    EXPECT_EQ(axis_of[material], want) << material;
  }
  EXPECT_EQ(axis_of, (std::map<std::string, std::string>{
                         {"rcd_py", "+z"}, {"rcd_my", "-z"}, {"rcd_pz", "-y"}, {"rcd_mz", "+y"}}));
  // Gains (docs): strip torque T = P A dC arm, P = 1361 W m^-2 / c, dC = 0.7 + 2/3 (0.1 - 0.3), arm 2.375 m;
  // tau = kd / kp clears sqrt(20 deg / (2 T / I)); kp = 4 I / tau^2 (critically damped); 0.1 deg deadband.
  const double T = 1361.0 / 299792458.0 * 1.0 * (0.7 - 0.4 / 3) * 2.375, I = p.y();
  const double tau = kd / kp;
  EXPECT_GE(tau, std::sqrt(20 * kPi / 180 / (2 * T / I)));
  EXPECT_LT(tau, std::sqrt(20 * kPi / 180 / (2 * T / I)) + 10.5);
  EXPECT_NEAR(kp, 4 * I / (tau * tau), 0.01 * kp);
  EXPECT_NEAR(deadband / kp, 0.1 * kPi / 180, 0.01 * deadband / kp);
  EXPECT_LE(interval, tau / 20);
  fs::remove_all(l.dir);
}

TEST(AttitudeSamples, FilesAreDeterministicAndRefuseToOverwrite) {
  for (const std::string& name : {std::string("shuttlecock"), std::string("cubesail")}) {
    const fs::path a = fs::temp_directory_path() / ("facetray_test_att_det_a_" + std::to_string(::getpid()));
    const fs::path b = fs::temp_directory_path() / ("facetray_test_att_det_b_" + std::to_string(::getpid()));
    fs::remove_all(a);
    fs::remove_all(b);
    const fs::path model = write_named_sample(name, a, SampleOptions{}, false);
    write_named_sample(name, b, SampleOptions{}, false);
    EXPECT_EQ(model, a / ("sample-" + name + ".toml"));
    size_t files = 0;
    for (const auto& e : fs::directory_iterator(a)) {
      EXPECT_EQ(slurp(e.path()), slurp(b / e.path().filename())) << e.path().filename();
      EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos);
      ++files;
    }
    EXPECT_EQ(files, attitude_sample_files(build_attitude_sample(name)).size());
    const std::string before = slurp(model);
    EXPECT_THROW(write_named_sample(name, a, SampleOptions{}, false), InputError);
    EXPECT_NO_THROW(write_named_sample(name, a, SampleOptions{}, true));
    EXPECT_EQ(slurp(model), before);
    fs::remove_all(a);
    fs::remove_all(b);
  }
}

}  // namespace
}  // namespace facetray
