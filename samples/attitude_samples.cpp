// The attitude samples' layouts, meshes, materials and mass budgets (docs/sample-spacecraft.md, one section each).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "geometry/error.hpp"
#include "samples/attitude_samples.hpp"

namespace facetray {

namespace {

using Eigen::Vector3d;
constexpr double kDeg = std::numbers::pi / 180.0;

// --- materials: the sat's values where the names overlap (docs/sample-spacecraft.md, "Materials") ---
const SampleMaterial kSolarCells{"solar_cells", 0.07, 0.05, 2.2, 1.0, 330.0, "GaAs cells with cover glass"};
const SampleMaterial kCfrp{"cfrp", 0.02, 0.08, 2.2, 1.0, 300.0, "bare carbon-fibre composite"};
const SampleMaterial kAluminium{"aluminium", 0.65, 0.20, 2.2, 1.0, 300.0, "polished or bare aluminium"};
const SampleMaterial kMli{"mli", 0.10, 0.50, 2.2, 1.0, 300.0, "aluminised-Kapton MLI outer layer"};

// A 3U CubeSat structure, long axis body x (CubeSat Design Specification rev. 14: 100 x 100 x 340.5 mm).
const Vector3d k3U(0.34, 0.10, 0.10);

SamplePart part(std::string name, SampleMesh mesh, const Vector3d& translate, std::string material,
                std::string back = "", std::map<std::string, std::string> map = {}) {
  return {std::move(name), std::move(mesh), translate, std::move(material), std::move(back), std::move(map)};
}

// A 3U bus: solar cells on the four long faces, aluminium end faces (+X, -X).
SampleMesh cubesat_mesh() { return make_box_mesh(k3U, {7, 2, 2}, {"cells", "end"}, {1, 1, 0, 0, 0, 0}); }
const std::map<std::string, std::string> kCubesatMap = {{"cells", "solar_cells"}, {"end", "aluminium"}};

// --- shuttlecock: 3U bus flying +X first, four feathers at the aft end swept back by kSweep ---
constexpr double kFeatherLength = 0.30, kFeatherWidth = 0.10;
constexpr double kSweep = 25.0 * kDeg;  // from the normal to the bus axis, as a wing's sweep angle

AttitudeSample shuttlecock() {
  AttitudeSample s;
  s.name = "shuttlecock";
  s.description = "3U CubeSat with four aft feathers: aerodynamically stable in pitch and yaw, flying +X first";
  s.frame_comment = {"Body frame: origin at the centre of the 3U bus, +X the flight direction (trim: drag dir = +X),",
                     "feathers in the +Y, -Y, +Z, -Z planes, hinged on the aft (-X) end and swept back 25 deg."};
  s.materials = {kSolarCells, kCfrp, kAluminium};
  s.pixel = 0.01;
  s.parts.push_back(part("bus", cubesat_mesh(), Vector3d::Zero(), "solar_cells", "", kCubesatMap));
  s.budget.push_back(solid_box_item("bus structure, avionics", 3.0, Vector3d::Zero(), k3U));
  s.budget.push_back(
      solid_box_item("battery and payload block", 0.6, Vector3d(0.12, 0, 0), Vector3d(0.08, 0.09, 0.09)));
  const std::pair<const char*, Vector3d> sides[] = {
      {"feather_py", Vector3d::UnitY()}, {"feather_my", -Vector3d::UnitY()},
      {"feather_pz", Vector3d::UnitZ()}, {"feather_mz", -Vector3d::UnitZ()}};
  for (const auto& [name, e] : sides) {
    // Span u swept back from e, width w across it; the front u x w = cos(sweep) X + sin(sweep) e meets the flow.
    const Vector3d u = -std::sin(kSweep) * Vector3d::UnitX() + std::cos(kSweep) * e;
    const Vector3d w = Vector3d::UnitX().cross(e);
    const Vector3d hinge = Vector3d(-k3U.x() / 2, 0, 0) + (k3U.y() / 2) * e;  // centre of the aft bus edge
    s.parts.push_back(part(name, make_quad_mesh(hinge - w * (kFeatherWidth / 2), u * kFeatherLength,
                                                w * kFeatherWidth, 6, 2, "feather"),
                           Vector3d::Zero(), "solar_cells", "cfrp"));
    s.budget.push_back(thin_plate_item(std::string(name) + " (deployable panel)", 0.1,
                                       hinge + u * (kFeatherLength / 2), u, kFeatherLength, w, kFeatherWidth));
  }
  return s;
}

// --- gg-boom: microsat with a 4 m boom to nadir (+Z) and a tip mass ---
const Vector3d kGgBus(0.40, 0.30, 0.30);  // longer along X (along track): I_y > I_x (docs)
constexpr double kBoomRadius = 0.015, kBoomLength = 4.0, kBoomRoot = 0.14;  // root 1 cm inside the bus +Z face
constexpr double kTipSize = 0.10, kTipCentre = kBoomRoot + kBoomLength + kTipSize / 2 - 0.01;  // 1 cm overlap

AttitudeSample gg_boom() {
  AttitudeSample s;
  s.name = "gg-boom";
  s.description = "Gravity-gradient microsat: 20 kg bus, 4 m boom to nadir with a 2 kg tip mass";
  s.frame_comment = {"Body frame: origin at the bus centre; +Z to nadir along the boom, +X along track, +Y the pitch",
                     "axis. Principal moments I_y > I_x >> I_z: the Lagrange region of gravity-gradient stability."};
  s.materials = {kSolarCells, kCfrp, kAluminium, kMli};
  s.pixel = 0.005;
  s.parts.push_back(part("bus", make_box_mesh(kGgBus, {8, 6, 6}, {"cells", "top"}, {0, 0, 0, 0, 1, 1}),
                         Vector3d::Zero(), "solar_cells", "", {{"cells", "solar_cells"}, {"top", "mli"}}));
  const Vector3d boom_mid(0, 0, kBoomRoot + kBoomLength / 2);
  s.parts.push_back(part("boom", make_drum_mesh(kBoomRadius, kBoomLength, 8, 16, "boom", "boom"), boom_mid, "cfrp"));
  s.parts.push_back(part("tip_mass", make_box_mesh(Vector3d::Constant(kTipSize), {2, 2, 2}, "housing"),
                         Vector3d(0, 0, kTipCentre), "aluminium"));
  s.budget = {solid_box_item("bus (structure, avionics, battery)", 20.0, Vector3d::Zero(), kGgBus),
              thin_tube_z_item("boom (thin-walled CFRP tube)", 1.0, boom_mid, kBoomRadius, kBoomLength),
              solid_box_item("tip mass", 2.0, Vector3d(0, 0, kTipCentre), Vector3d::Constant(kTipSize))};
  return s;
}

// --- spinner: a drum spun about its axis (body Z), the major axis ---
constexpr double kDrumRadius = 0.50, kDrumHeight = 0.50;  // h = r: a uniform drum has I_z / I_x = 6/(3+1) = 1.5

AttitudeSample spinner() {
  AttitudeSample s;
  s.name = "spinner";
  s.description = "Spin-stabilised drum, 1.0 m diameter x 0.5 m, spinning about its major axis (body Z)";
  s.frame_comment = {"Body frame: origin at the drum centre, +Z the drum axis and spin axis (I_z / I_x = 1.53);",
                     "body-mounted cells on the mantle, MLI on both end faces."};
  s.materials = {kSolarCells, kMli};
  s.pixel = 0.02;
  s.parts.push_back(part("drum", make_drum_mesh(kDrumRadius, kDrumHeight, 4, 48, "cells", "cap"), Vector3d::Zero(),
                         "solar_cells", "", {{"cells", "solar_cells"}, {"cap", "mli"}}));
  s.budget = {solid_cylinder_z_item("structure and equipment (uniform drum)", 60.0, Vector3d::Zero(), kDrumRadius,
                                    kDrumHeight),
              thin_tube_z_item("solar-array shell", 5.0, Vector3d::Zero(), kDrumRadius, kDrumHeight)};
  return s;
}

// --- dual-spinner: a prolate drum (I_z the minor axis) with a momentum wheel along Z ---
constexpr double kProlateRadius = 0.40, kProlateHeight = 1.60;
constexpr double kRotorRadius = 0.15, kRotorThickness = 0.05, kRotorMass = 5.0;
constexpr double kWheelMomentum = 20.0;  // N m s: I_w Omega = 0.05625 kg m^2 x 355.6 rad/s (3,400 rpm)

AttitudeSample dual_spinner() {
  AttitudeSample s;
  s.name = "dual-spinner";
  s.description = "Prolate dual-spin craft: 0.8 m x 1.6 m drum with a 20 N m s momentum wheel along its minor axis";
  s.frame_comment = {"Body frame: origin at the drum centre, +Z the drum axis (the minor axis, I_z / I_x = 0.33) and",
                     "the wheel axis; the platform (the drum) is despun or spins slowly about +Z."};
  s.materials = {kSolarCells, kMli};
  s.pixel = 0.02;
  s.parts.push_back(part("body", make_drum_mesh(kProlateRadius, kProlateHeight, 8, 40, "cells", "cap"),
                         Vector3d::Zero(), "solar_cells", "", {{"cells", "solar_cells"}, {"cap", "mli"}}));
  s.budget = {solid_cylinder_z_item("structure and equipment (uniform drum)", 140.0, Vector3d::Zero(),
                                    kProlateRadius, kProlateHeight),
              thin_tube_z_item("solar-array shell", 5.0, Vector3d::Zero(), kProlateRadius, kProlateHeight),
              solid_cylinder_z_item("momentum-wheel rotor (solid disc)", kRotorMass, Vector3d::Zero(), kRotorRadius,
                                    kRotorThickness)};
  s.wheel_momentum = Vector3d(0, 0, kWheelMomentum);
  return s;
}

// --- cubesail: 5 m x 5 m sail in the plane x = 0, normal +X, 3U bus behind it, RCD strips on the four edges ---
constexpr double kSail = 5.0, kStripWidth = 0.25, kStripLength = 4.0;
constexpr double kBusGap = 0.005;  // the bus's +X face stays 5 mm behind the film: never coplanar

uint8_t sail_cell(double y, double z) {
  const double edge = kSail / 2 - kStripWidth, half = kStripLength / 2;
  if (std::abs(z) < half && y > edge) return 1;   // rcd_py
  if (std::abs(z) < half && y < -edge) return 2;  // rcd_my
  if (std::abs(y) < half && z > edge) return 3;   // rcd_pz
  if (std::abs(y) < half && z < -edge) return 4;  // rcd_mz
  return 0;
}

std::vector<double> sail_lines() {
  const double a = kSail / 2, b = a - kStripWidth, c = kStripLength / 2;
  return {-a, -b, -c, -1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5, c, b, a};
}

AttitudeSample cubesail() {
  AttitudeSample s;
  const RcdDesign rcd;  // the on/off coefficients (the model carries the off state)
  s.name = "cubesail";
  s.description = "CubeSail: 5 m x 5 m solar sail (normal +X) on a 3U bus, four reflectivity-control strips";
  s.frame_comment = {"Body frame: origin at the sail centre, the sail in the plane x = 0 facing +X (the Sun side),",
                     "the 3U bus behind it along -X; RCD strips on the +Y, -Y, +Z, -Z edges in their OFF state."};
  s.materials = {{"sail", 0.88, 0.05, 2.2, 1.0, 300.0, "aluminised polyimide film (both faces)"}};
  char on[96];
  std::snprintf(on, sizeof on, "RCD strip, OFF (diffuse); ON is specular %.2g, diffuse %.2g (cubesail-rcd.toml)",
                rcd.on_specular, rcd.on_diffuse);
  for (const char* n : {"rcd_py", "rcd_my", "rcd_pz", "rcd_mz"})
    s.materials.push_back({n, rcd.off_specular, rcd.off_diffuse, 2.2, 1.0, 300.0, on});
  s.materials.insert(s.materials.end(), {kSolarCells, kAluminium});
  s.pixel = 0.02;
  const std::vector<double> lines = sail_lines();
  s.parts.push_back(part("sail",
                         make_yz_grid_mesh(lines, lines, {"film", "rcd_py", "rcd_my", "rcd_pz", "rcd_mz"}, sail_cell),
                         Vector3d::Zero(), "sail", "sail",
                         {{"film", "sail"}, {"rcd_py", "rcd_py"}, {"rcd_my", "rcd_my"}, {"rcd_pz", "rcd_pz"},
                          {"rcd_mz", "rcd_mz"}}));
  const Vector3d bus_centre(-kBusGap - k3U.x() / 2, 0, 0);
  s.parts.push_back(part("bus", cubesat_mesh(), bus_centre, "solar_cells", "", kCubesatMap));
  const Vector3d Y = Vector3d::UnitY(), Z = Vector3d::UnitZ();
  const double r = kSail / 2 - kStripWidth / 2;
  s.budget = {solid_box_item("3U bus (structure, avionics, sail deployer)", 3.4, bus_centre, k3U),
              thin_plate_item("sail membrane", 0.12, Vector3d::Zero(), Y, kSail, Z, kSail),
              thin_plate_item("rcd_py strip", 0.03, Vector3d(0, r, 0), Y, kStripWidth, Z, kStripLength),
              thin_plate_item("rcd_my strip", 0.03, Vector3d(0, -r, 0), Y, kStripWidth, Z, kStripLength),
              thin_plate_item("rcd_pz strip", 0.03, Vector3d(0, 0, r), Y, kStripLength, Z, kStripWidth),
              thin_plate_item("rcd_mz strip", 0.03, Vector3d(0, 0, -r), Y, kStripLength, Z, kStripWidth)};
  const double boom = kSail / std::sqrt(2.0);  // centre to corner, along the diagonals (not meshed)
  for (double sy : {1.0, -1.0})
    for (double sz : {1.0, -1.0}) {
      const Vector3d e = Vector3d(0, sy, sz).normalized();
      s.budget.push_back(thin_rod_item("diagonal boom", 0.1, e * (boom / 2), e, boom));
    }
  return s;
}

}  // namespace

const std::vector<std::string>& sample_names() {
  static const std::vector<std::string> names = {"sat", "shuttlecock", "gg-boom", "spinner", "dual-spinner",
                                                 "cubesail"};
  return names;
}

std::string sample_stem(const std::string& name) { return "sample-" + name; }

void check_sample_name(const std::string& name) {
  for (const std::string& n : sample_names())
    if (n == name) return;
  std::string list;
  for (const std::string& n : sample_names()) list += (list.empty() ? "" : ", ") + n;
  const std::string near = closest_match(name, sample_names());
  throw InputError("sample: unknown spacecraft '" + name + "'" + (near.empty() ? "" : "; did you mean '" + near + "'?") +
                   " (expected one of " + list + ")");
}

AttitudeSample build_attitude_sample(const std::string& name) {
  check_sample_name(name);
  AttitudeSample s = name == "shuttlecock"    ? shuttlecock()
                     : name == "gg-boom"      ? gg_boom()
                     : name == "spinner"      ? spinner()
                     : name == "dual-spinner" ? dual_spinner()
                     : name == "cubesail"     ? cubesail()
                                              : throw InputError("sample: 'sat' is not an attitude sample");
  s.mass = sum_mass_items(s.budget);
  if (s.name == "cubesail")
    s.extra_files.emplace_back("cubesail-rcd.toml", cubesail_control_toml(cubesail_rcd_design()));
  return s;
}

RcdDesign cubesail_rcd_design() {
  RcdDesign d;
  const MassSummary mp = sum_mass_items(cubesail().budget);
  d.inertia = std::max(mp.inertia(1, 1), mp.inertia(2, 2));
  // Solar pressure at 1 AU, P = S / c with S = 1361 W/m^2 (Kopp & Lean 2011). At normal incidence the facet law
  // (docs/physics.md, "SRP facet law") pushes a plate with P A (1 + rho_s + 2/3 rho_d) along -n.
  const double pressure = 1361.0 / 299792458.0;
  const double gain = (d.on_specular - d.off_specular) + 2.0 / 3.0 * (d.on_diffuse - d.off_diffuse);
  const double arm = kSail / 2 - kStripWidth / 2;  // the strip's centre line; the force is along X, so x drops out
  d.torque = pressure * kStripWidth * kStripLength * gain * arm;
  // Bang-bang along the switching line u = 0: sliding needs |omega| <= alpha tau, and the line stays inside the
  // time-optimal parabola omega^2 = 2 alpha |theta| up to theta_capture when tau >= sqrt(theta_capture / (2 alpha)).
  const double alpha = d.torque / d.inertia, capture = 20.0 * kDeg;
  d.tau = 10.0 * std::ceil(std::sqrt(capture / (2.0 * alpha)) / 10.0);
  // The same ratio as a critically damped linear PD loop on this inertia: kp = 4 I / tau^2, kd = 4 I / tau.
  d.kp = 4.0 * d.inertia / (d.tau * d.tau);
  d.kd = 4.0 * d.inertia / d.tau;
  d.deadband = d.kp * 0.1 * kDeg;  // the panels rest inside a 0.1 deg attitude error (at zero rate error)
  d.update_interval = 10.0;        // tau / 22: a held state barely moves the state along the line
  return d;
}

}  // namespace facetray
