// The sample spacecraft's layout, resolution planner, mass budget and model file (docs/sample-spacecraft.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "geometry/error.hpp"
#include "samples/model_text.hpp"
#include "samples/sample.hpp"

namespace facetray {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

// --- dimensions (metres), documented in docs/sample-spacecraft.md; body origin = centre of the bus -Z face ---
const Vector3d kBusSize(1.2, 1.0, 1.5);
constexpr double kWingLength = 2.2, kWingWidth = 1.1, kWingBorder = 0.04;
constexpr double kYokePyLength = 0.33, kYokeMyLength = 0.48, kYokeSection = 0.05;
constexpr double kWingPyHinge = 0.80, kWingMyHinge = 0.95;   // |y| of the inboard panel edge
constexpr double kWingPyZ = 0.85, kWingMyZ = 0.75;           // z of the panel centre line (deliberately unequal)
constexpr double kDishDiameter = 1.0, kDishFocal = 0.35;     // f/D = 0.35
const Vector3d kDishVertex(0.85, 0.0, 0.95);
constexpr double kMastRadius = 0.04, kMastStart = 0.59;      // starts 1 cm inside the bus +X face
constexpr double kBoomRadius = 0.025, kBoomLength = 2.0;
const Vector3d kBoomRoot(-0.59, 0.25, 1.30);                 // starts 1 cm inside the bus -X face, runs to -X
constexpr double kMagnetometerSize = 0.12, kMagnetometerOverlap = 0.01;

// --- resolution: one target edge length e, refined on curved parts ---
constexpr double kDishRefine = 0.7;      // dish edges are 0.7 e: doubly curved, and it self-shadows
constexpr double kCylinderRefine = 0.5;  // circumferential edges of the thin cylinders are 0.5 e
constexpr int kDishMinSectors = 24, kDishMinRings = 4, kCylinderMinSectors = 12;

int cells(double length, double e, int minimum = 1) {
  const double n = std::ceil(length / e - 1e-9);
  return static_cast<int>(std::clamp(n, static_cast<double>(minimum), 1e6));
}
int round_up4(int n) { return (n + 3) / 4 * 4; }  // keeps the polygons symmetric about both axes

// Meridian arc length of x = rho^2/(4f) from 0 to r (closed form of the integral of sqrt(1 + (rho/2f)^2)).
double parabola_arc(double r, double f) {
  const double t = r / (2.0 * f);
  return f * (t * std::sqrt(1.0 + t * t) + std::asinh(t));
}

PanelGrid panel_grid(double e) {
  PanelGrid g;
  g.border_cells = cells(kWingBorder, e);
  g.u = 2 * g.border_cells + cells(kWingLength - 2 * kWingBorder, e);
  g.v = 2 * g.border_cells + cells(kWingWidth - 2 * kWingBorder, e);
  return g;
}

SampleResolution resolution_for_edge(double e) {
  SampleResolution r;
  r.edge = e;
  r.bus = {cells(kBusSize[0], e), cells(kBusSize[1], e), cells(kBusSize[2], e)};
  r.wing_py = r.wing_my = panel_grid(e);
  const double ed = kDishRefine * e;
  r.dish_sectors = round_up4(cells(kPi * kDishDiameter, ed, kDishMinSectors));
  r.dish_rings = cells(parabola_arc(kDishDiameter / 2, kDishFocal), ed, kDishMinRings);
  const double ec = kCylinderRefine * e;
  r.mast_sectors = round_up4(cells(2 * kPi * kMastRadius, ec, kCylinderMinSectors));
  r.mast_rings = cells(kDishVertex.x() - kMastStart, e);
  r.boom_sectors = round_up4(cells(2 * kPi * kBoomRadius, ec, kCylinderMinSectors));
  r.boom_rings = cells(kBoomLength, e);
  r.yoke_py = {cells(kYokeSection, e), cells(kYokePyLength, e), cells(kYokeSection, e)};
  r.yoke_my = {cells(kYokeSection, e), cells(kYokeMyLength, e), cells(kYokeSection, e)};
  const int nm = cells(kMagnetometerSize, e);
  r.magnetometer = {nm, nm, nm};
  return r;
}

int64_t box_triangles(const std::array<int, 3>& n) {
  return 4 * (int64_t(n[0]) * n[1] + int64_t(n[1]) * n[2] + int64_t(n[2]) * n[0]);
}
int64_t panel_triangles(const PanelGrid& g) { return 2 * int64_t(g.u) * g.v; }
int64_t dish_triangles(int rings, int sectors) { return int64_t(sectors) * (2 * int64_t(rings) - 1); }
int64_t cylinder_triangles(int rings, int sectors) { return 2 * int64_t(sectors) * (rings + 1); }

// Placement and materials of each part, without its mesh.
struct Placement {
  std::string name;
  Vector3d translate;
  std::string material, back_material;
  std::map<std::string, std::string> material_map;
};

const std::vector<Placement>& placements() {
  static const std::vector<Placement> p = {
      {"bus", Vector3d(0, 0, kBusSize[2] / 2), "mli", "", {{"mli_blanket", "mli"}, {"radiator", "osr"}}},
      {"yoke_py", Vector3d(0, kBusSize[1] / 2 - 0.01 + kYokePyLength / 2, kWingPyZ), "cfrp", "", {}},
      {"wing_py", Vector3d(0, kWingPyHinge, kWingPyZ), "solar_cells", "cfrp",
       {{"cells", "solar_cells"}, {"frame", "cfrp"}}},
      {"yoke_my", Vector3d(0, -(kBusSize[1] / 2 - 0.01 + kYokeMyLength / 2), kWingMyZ), "cfrp", "", {}},
      {"wing_my", Vector3d(0, -kWingMyHinge, kWingMyZ), "solar_cells", "cfrp",
       {{"cells", "solar_cells"}, {"frame", "cfrp"}}},
      {"hga_mast", Vector3d(kMastStart, kDishVertex.y(), kDishVertex.z()), "aluminium", "", {}},
      {"hga_dish", kDishVertex, "white_paint", "mli", {}},
      {"mag_boom", kBoomRoot - Vector3d(kBoomLength, 0, 0), "cfrp", "", {}},
      {"magnetometer",
       kBoomRoot - Vector3d(kBoomLength + kMagnetometerSize / 2 - kMagnetometerOverlap, 0, 0), "aluminium", "", {}},
  };
  return p;
}

const Placement& placement(const std::string& name) {
  for (const Placement& p : placements())
    if (p.name == name) return p;
  throw std::out_of_range("unknown sample part '" + name + "'");
}

int64_t part_triangles(const std::string& name, const SampleResolution& r) {
  if (name == "bus") return box_triangles(r.bus);
  if (name == "yoke_py") return box_triangles(r.yoke_py);
  if (name == "yoke_my") return box_triangles(r.yoke_my);
  if (name == "wing_py") return panel_triangles(r.wing_py);
  if (name == "wing_my") return panel_triangles(r.wing_my);
  if (name == "hga_mast") return cylinder_triangles(r.mast_rings, r.mast_sectors);
  if (name == "hga_dish") return dish_triangles(r.dish_rings, r.dish_sectors);
  if (name == "mag_boom") return cylinder_triangles(r.boom_rings, r.boom_sectors);
  if (name == "magnetometer") return box_triangles(r.magnetometer);
  throw std::out_of_range("unknown sample part '" + name + "'");
}

using sample_text::num;
using sample_text::vec;

std::string with_commas(int64_t n) {
  std::string s = std::to_string(n), out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (i > 0 && (s.size() - i) % 3 == 0) out.push_back(',');
    out.push_back(s[i]);
  }
  return out;
}

// --- mass budget: each item is a mass, a centroid and its centroidal second moment S = integral (r-c)(r-c)^T dm.
// The centroidal S of each shape is the standard rigid-body table entry (e.g. Meriam & Kraige, Dynamics, App. B).
struct MassItem {
  double m;
  Vector3d c;
  Matrix3d S;
};

Matrix3d diag(double a, double b, double c) { return Vector3d(a, b, c).asDiagonal(); }
MassItem solid_box(double m, const Vector3d& c, const Vector3d& s) {
  return {m, c, diag(s.x() * s.x(), s.y() * s.y(), s.z() * s.z()) * (m / 12.0)};
}
MassItem solid_sphere(double m, const Vector3d& c, double r) { return {m, c, Matrix3d::Identity() * (m * r * r / 5.0)}; }
// Thin plate in the y-z plane.
MassItem plate_yz(double m, const Vector3d& c, double ly, double lz) {
  return {m, c, diag(0.0, ly * ly, lz * lz) * (m / 12.0)};
}
MassItem rod_y(double m, const Vector3d& c, double l) { return {m, c, diag(0.0, l * l, 0.0) * (m / 12.0)}; }
// Thin-walled tube along x, ends open: (r cos t, r sin t) spreads r^2/2 over each transverse axis.
MassItem tube_x(double m, const Vector3d& c, double r, double l) {
  return {m, c, diag(l * l / 12.0, r * r / 2.0, r * r / 2.0) * m};
}
// Paraboloid shell x = rho^2/(4f), rho <= R, of uniform areal density; moments by composite Simpson in rho.
MassItem paraboloid_shell(double m, const Vector3d& vertex, double R, double f) {
  const int n = 4096;
  const double h = R / n;
  double area = 0, mx = 0, mxx = 0, mrr = 0;
  for (int i = 0; i <= n; ++i) {
    const double rho = i * h, x = rho * rho / (4 * f);
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    const double dA = 2 * kPi * rho * std::sqrt(1 + (rho / (2 * f)) * (rho / (2 * f)));  // dA / d rho
    area += w * dA;
    mx += w * dA * x;
    mxx += w * dA * x * x;
    mrr += w * dA * rho * rho;
  }
  const double xbar = mx / area;
  const double s = m / area;  // h/3 cancels in every ratio
  return {m, vertex + Vector3d(xbar, 0, 0), diag(s * mxx - m * xbar * xbar, s * mrr / 2, s * mrr / 2)};
}

std::vector<MassItem> mass_budget() {
  const double dish_r = kDishDiameter / 2;
  const Placement& yp = placement("yoke_py");
  const Placement& ym = placement("yoke_my");
  const Vector3d boom_mid = kBoomRoot - Vector3d(kBoomLength / 2, 0, 0);
  const Vector3d mag = placement("magnetometer").translate;
  const double mast_len = kDishVertex.x() - kMastStart;
  return {
      solid_box(300.0, Vector3d(0, 0, kBusSize[2] / 2), kBusSize),            // structure and avionics
      solid_box(45.0, Vector3d(0.30, 0.12, 0.55), Vector3d(0.5, 0.5, 0.6)),   // imaging payload
      solid_sphere(30.0, Vector3d(-0.18, -0.20, 0.55), 0.20),                 // full propellant tank
      plate_yz(10.0, Vector3d(0, kWingPyHinge + kWingLength / 2, kWingPyZ), kWingLength, kWingWidth),
      plate_yz(10.0, Vector3d(0, -kWingMyHinge - kWingLength / 2, kWingMyZ), kWingLength, kWingWidth),
      rod_y(0.8, yp.translate, kYokePyLength),
      rod_y(0.8, ym.translate, kYokeMyLength),
      tube_x(1.0, Vector3d(kMastStart + mast_len / 2, kDishVertex.y(), kDishVertex.z()), kMastRadius, mast_len),
      paraboloid_shell(5.0, kDishVertex, dish_r, kDishFocal),
      tube_x(1.5, boom_mid, kBoomRadius, kBoomLength),
      solid_box(0.8, mag, Vector3d::Constant(kMagnetometerSize)),
  };
}

}  // namespace

int64_t SampleResolution::triangles() const {
  int64_t total = 0;
  for (const std::string& name : sample_component_names()) total += part_triangles(name, *this);
  return total;
}

SampleResolution plan_sample_resolution(int64_t target) {
  if (target < kSampleMinTriangles || target > kSampleMaxTriangles)
    throw InputError("sample: triangles must be between " + std::to_string(kSampleMinTriangles) + " and " +
                     std::to_string(kSampleMaxTriangles) + ", got " + std::to_string(target));
  // The count never grows with e, so bisect (in log e) for the step where it crosses the target.
  double lo = 1e-5, hi = 10.0;  // count(lo) > every allowed target >= count(hi)
  for (int i = 0; i < 200; ++i) {
    const double mid = std::sqrt(lo * hi);
    (resolution_for_edge(mid).triangles() > target ? lo : hi) = mid;
  }
  const SampleResolution fine = resolution_for_edge(lo), coarse = resolution_for_edge(hi);
  return std::llabs(fine.triangles() - target) < std::llabs(coarse.triangles() - target) ? fine : coarse;
}

std::vector<std::string> sample_component_names() {
  std::vector<std::string> names;
  for (const Placement& p : placements()) names.push_back(p.name);
  return names;
}

SamplePart build_sample_part(const std::string& name, const SampleResolution& r) {
  const Placement& p = placement(name);
  SamplePart part{p.name, {}, p.translate, p.material, p.back_material, p.material_map};
  if (name == "bus")  // MLI everywhere except the +Z radiator face
    part.mesh = make_box_mesh(kBusSize, r.bus, {"mli_blanket", "radiator"}, {0, 0, 0, 0, 1, 0});
  else if (name == "yoke_py")
    part.mesh = make_box_mesh(Vector3d(kYokeSection, kYokePyLength, kYokeSection), r.yoke_py, "yoke");
  else if (name == "yoke_my")
    part.mesh = make_box_mesh(Vector3d(kYokeSection, kYokeMyLength, kYokeSection), r.yoke_my, "yoke");
  else if (name == "wing_py") part.mesh = make_panel_mesh(kWingLength, kWingWidth, kWingBorder, 1.0, r.wing_py);
  else if (name == "wing_my") part.mesh = make_panel_mesh(kWingLength, kWingWidth, kWingBorder, -1.0, r.wing_my);
  else if (name == "hga_mast")
    part.mesh = make_cylinder_mesh(kMastRadius, kDishVertex.x() - kMastStart, r.mast_rings, r.mast_sectors, "mast");
  else if (name == "hga_dish") part.mesh = make_dish_mesh(kDishDiameter, kDishFocal, r.dish_rings, r.dish_sectors);
  else if (name == "mag_boom")
    part.mesh = make_cylinder_mesh(kBoomRadius, kBoomLength, r.boom_rings, r.boom_sectors, "boom");
  else if (name == "magnetometer")
    part.mesh = make_box_mesh(Vector3d::Constant(kMagnetometerSize), r.magnetometer, "housing");
  return part;
}

std::vector<SamplePart> build_sample(const SampleOptions& options) {
  const SampleResolution r = plan_sample_resolution(options.target_triangles);
  std::vector<SamplePart> parts;
  for (const std::string& name : sample_component_names()) parts.push_back(build_sample_part(name, r));
  return parts;
}

SampleMassProperties sample_mass_properties() {
  SampleMassProperties out;
  Vector3d first = Vector3d::Zero();
  Matrix3d second = Matrix3d::Zero();  // integral r r^T dm about the body origin
  for (const MassItem& it : mass_budget()) {
    out.mass += it.m;
    first += it.m * it.c;
    second += it.S + it.m * it.c * it.c.transpose();  // parallel-axis (Huygens-Steiner) shift
  }
  out.centre_of_mass = first / out.mass;
  const Matrix3d about_com = second - out.mass * out.centre_of_mass * out.centre_of_mass.transpose();
  out.inertia = about_com.trace() * Matrix3d::Identity() - about_com;  // I = tr(J) 1 - J
  // Typical residual dipole of a smallsat, 0.1 to 1 A m^2 (Wertz & Larson, SMAD, disturbance torques).
  out.residual_dipole = Vector3d(0.08, -0.15, 0.25);
  return out;
}

std::string sample_model_toml(const SampleResolution& r) {
  const SampleMassProperties mp = sample_mass_properties();
  std::string t;
  t += "# facetray sample spacecraft (docs/sample-spacecraft.md), written by `facetray sample`.\n";
  t += "# " + with_commas(r.triangles()) + " triangles. Body frame: origin at the centre of the bus -Z face\n";
  t += "# (launcher interface); +X carries the high-gain antenna, the wings run along +Y and -Y, +Z is the\n";
  t += "# bus long axis. Meshes are in metres, each in its own frame, placed by `translate` (no rotation).\n";
  t += "name = \"sample-sat\"\n";
  t += "description = \"Earth-observation smallsat: MLI bus, two solar-array wings, parabolic high-gain "
       "antenna, magnetometer boom\"\n";
  t += "units = \"m\"\n";
  t += "reference_point = " + vec(mp.centre_of_mass, 4) + "   # centre of mass from the mass budget\n\n";

  // Coefficients and their sources: docs/sample-spacecraft.md, section "Materials".
  struct Mat {
    const char* name;
    double rs, rd, cd, acc, tw;
    const char* what;
  };
  const Mat mats[] = {
      {"mli", 0.10, 0.50, 2.2, 1.0, 300.0, "aluminised-Kapton MLI outer layer, alpha_s = 0.40"},
      {"solar_cells", 0.07, 0.05, 2.2, 1.0, 330.0, "triple-junction GaAs cells with cover glass, alpha_s = 0.88"},
      {"cfrp", 0.02, 0.08, 2.2, 1.0, 300.0, "bare carbon-fibre composite (array backs, frames, boom), alpha_s = 0.90"},
      {"white_paint", 0.02, 0.78, 2.2, 1.0, 300.0, "white silicate/silicone paint on the reflector, alpha_s = 0.20"},
      {"osr", 0.80, 0.12, 2.2, 1.0, 290.0, "optical solar reflectors on the +Z radiator, alpha_s = 0.08"},
      {"aluminium", 0.65, 0.20, 2.2, 1.0, 300.0, "polished aluminium (mast, magnetometer housing), alpha_s = 0.15"},
  };
  for (const Mat& m : mats) t += sample_text::material_block({m.name, m.what, m.rs, m.rd, m.cd, m.acc, m.tw});
  for (const Placement& p : placements())
    t += sample_text::component_block({p.name, with_commas(part_triangles(p.name, r)), p.material, p.back_material,
                                       p.material_map, vec(p.translate, 4)});
  t += "[drag]\nmodel = \"flat_plate\"\n\n";
  t += "[rays]\ntolerance = 3e-3   # relative force error: the solver picks the pixel (docs/solver.md)\npixel = 0.08       # metres: where that search starts\n\n";
  t += "[mass]   # from the mass budget in docs/sample-spacecraft.md\n";
  t += "mass = " + num(mp.mass, 3) + "   # kg\n";
  t += "inertia = [";  // kg m^2 about the reference point, body axes
  for (int i = 0; i < 3; ++i) {
    t += std::string(i ? ", " : "") + "[";
    for (int j = 0; j < 3; ++j) t += std::string(j ? ", " : "") + num(mp.inertia(i, j), 3);
    t += "]";
  }
  t += "]   # kg m^2 about the reference point\n";
  t += "residual_dipole = " + vec(mp.residual_dipole, 3) + "   # A m^2\n";
  return t;
}

}  // namespace facetray
