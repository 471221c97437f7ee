#pragma once
// All disturbance forces and torques on the spacecraft at one instant: SRP, albedo, Earth IR and drag from an
// attitude table, gravity gradient and magnetic torque from the mass properties (docs/orbit.md).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>

#include "environment/atmosphere.hpp"
#include "environment/attitude.hpp"
#include "environment/eclipse.hpp"
#include "environment/epoch.hpp"
#include "environment/orbit.hpp"
#include "environment/sun.hpp"
#include "environment/torques.hpp"
#include "tables/table.hpp"
#include "tables/wrench.hpp"

namespace facetray::env {

enum class Disturbance { srp, albedo, ir, drag, gravity_gradient, magnetic, total };
inline constexpr int kDisturbanceCount = 7;
// "srp", "albedo", "ir", "drag", "gravity_gradient", "magnetic", "total".
const char* disturbance_name(Disturbance d);

// Everything the loads depend on. The pointers must outlive the evaluation; the table's torques must be about the
// centre of mass (Table::about), which is also the point the inertia refers to.
struct DisturbanceSetup {
  const Table* table = nullptr;
  const KeplerOrbit* orbit = nullptr;
  const SunModel* sun = nullptr;
  const AttitudeProvider* attitude = nullptr;
  const Atmosphere* atmosphere = nullptr;
  ShadowModel shadow = ShadowModel::conical;
  double solar_flux_1au = kSolarFlux1AU;   // W/m^2
  std::optional<Eigen::Matrix3d> inertia;  // kg m^2, body axes, about the centre of mass
  std::optional<Eigen::Vector3d> dipole;   // A m^2, body axes
  DipoleField field;
  // Which loads to evaluate (indexed by Disturbance, total excluded); a disabled load is left zero and costs
  // nothing (`facetray simulate --torques`).
  std::array<bool, kDisturbanceCount - 1> enabled{true, true, true, true, true, true};
};

struct DisturbanceSample {
  double t = 0.0;    // s since the epoch
  OrbitState state;  // ECI
  Eigen::Quaterniond q_bn = Eigen::Quaterniond::Identity();
  Eigen::Vector3d sun_body = Eigen::Vector3d::Zero();  // unit, spacecraft to Sun, body
  Eigen::Vector3d nadir_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d wind_body = Eigen::Vector3d::Zero();   // unit v_rel in body axes (the drag table's dir)
  Eigen::Vector3d field_body = Eigen::Vector3d::Zero();  // T
  double altitude = 0.0;                                 // m
  double lit = 1.0;                                      // eclipse lit fraction
  double srp_pressure = 0.0;                             // Pa, Phi(d)/c before the eclipse factor
  double albedo_flux = 0.0, ir_flux = 0.0;               // W/m^2
  double density = 0.0;                                  // kg/m^3
  double speed_rel = 0.0;                                // m/s, |v_rel|
  double dynamic_pressure = 0.0;                         // Pa, rho v_rel^2 / 2
  std::array<Wrench, kDisturbanceCount> loads{};         // N and N m in body axes about the centre of mass
  const Wrench& load(Disturbance d) const { return loads[static_cast<int>(d)]; }
};

// Evaluates every load t seconds after the epoch:
//   SRP     F = lit P(d) table.srp(sun_b),   P(d) = Phi_1AU (1 AU/d)^2 / c, d = |r_sun - r|
//   albedo  F = (albedo flux / c) table.srp(nadir_b);  IR  F = (IR flux / c) table.srp(nadir_b)
//   drag    F = (rho |v_rel|^2 / 2) table.drag(v_rel_b / |v_rel_b|)
//   gravity gradient and magnetic torques from torques.hpp (zero when inertia / dipole are absent).
// Throws InputError where a model does (altitude outside the atmosphere's range, attitude time out of range).
DisturbanceSample evaluate_disturbances(const DisturbanceSetup& setup, double t);
// The same at a given attitude q_BN (setup.attitude is not used and may be null): the free-motion simulator's
// torques at its integrated attitude.
DisturbanceSample evaluate_disturbances_at(const DisturbanceSetup& setup, double t, const Eigen::Quaterniond& q_bn);

}  // namespace facetray::env
