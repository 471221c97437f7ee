// One-instant evaluation of every disturbance load from the environment models and the table
// (environment/disturbances.hpp).
#include "environment/disturbances.hpp"

#include "environment/earth_radiation.hpp"
#include "environment/frames.hpp"
#include "tables/input_error.hpp"

namespace facetray::env {

const char* disturbance_name(Disturbance d) {
  static const char* const names[kDisturbanceCount] = {"srp",      "albedo", "ir", "drag", "gravity_gradient",
                                                       "magnetic", "total"};
  return names[static_cast<int>(d)];
}

DisturbanceSample evaluate_disturbances(const DisturbanceSetup& s, double t) {
  if (!s.attitude) throw std::logic_error("evaluate_disturbances: incomplete DisturbanceSetup");
  const OrbitState state = s.orbit ? s.orbit->at(t) : OrbitState{};
  AttitudeInput in;
  in.t = t;
  in.r = state.r;
  in.v = state.v;
  in.r_sun = s.sun ? s.sun->position(t) : Eigen::Vector3d::UnitX();
  return evaluate_disturbances_at(s, t, s.attitude->attitude(in));
}

DisturbanceSample evaluate_disturbances_at(const DisturbanceSetup& s, double t, const Eigen::Quaterniond& q_bn) {
  if (!s.table || !s.orbit || !s.sun || !s.atmosphere)
    throw std::logic_error("evaluate_disturbances: incomplete DisturbanceSetup");
  DisturbanceSample out;
  out.t = t;
  out.state = s.orbit->at(t);
  const Eigen::Vector3d& r = out.state.r;
  const Eigen::Vector3d r_sun = s.sun->position(t);
  out.q_bn = q_bn;
  const Eigen::Matrix3d a_bn = dcm_from_quaternion(out.q_bn);
  const Table& table = *s.table;
  auto on = [&](Disturbance d) { return s.enabled[static_cast<int>(d)]; };
  auto set = [&](Disturbance d, const Wrench& w, double scale) {
    out.loads[static_cast<int>(d)] = {w.force * scale, w.torque * scale};
  };

  // Direct sunlight: the table is per unit P, toward the Sun from the spacecraft (parallax included).
  const Eigen::Vector3d to_sun = r_sun - r;
  out.sun_body = a_bn * to_sun.normalized();
  out.lit = lit_fraction(s.shadow, r, r_sun);
  out.srp_pressure = radiation_pressure(solar_flux(to_sun.norm(), s.solar_flux_1au));
  if (on(Disturbance::srp)) set(Disturbance::srp, table.srp(out.sun_body), out.lit * out.srp_pressure);

  // Albedo and Earth IR: collimated beams from nadir, pressure flux / c (docs/environment.md).
  out.nadir_body = a_bn * (-r.normalized());
  if (on(Disturbance::albedo) || on(Disturbance::ir)) {
    const EarthFlux earth = earth_flux(r, r_sun);
    out.albedo_flux = earth.albedo;
    out.ir_flux = earth.ir;
    const Wrench nadir = table.srp(out.nadir_body);
    if (on(Disturbance::albedo)) set(Disturbance::albedo, nadir, radiation_pressure(earth.albedo));
    if (on(Disturbance::ir)) set(Disturbance::ir, nadir, radiation_pressure(earth.ir));
  }

  // Drag: dynamic pressure q = rho v_rel^2 / 2 times the per-unit-q table along v_rel.
  out.altitude = r.norm() - kEarthRadius;
  const Epoch now = s.orbit->elements().epoch.plus_seconds(t);
  const Eigen::Vector3d v_rel = relative_velocity(r, out.state.v);
  out.speed_rel = v_rel.norm();
  out.wind_body = a_bn * (v_rel / out.speed_rel);
  if (on(Disturbance::drag)) {
    out.density = s.atmosphere->density(AtmosphereQuery{r, now, r_sun});
    out.dynamic_pressure = 0.5 * out.density * out.speed_rel * out.speed_rel;
    set(Disturbance::drag, table.drag(out.wind_body), out.dynamic_pressure);
  }

  // Torque-only disturbances.
  if (on(Disturbance::magnetic)) {
    const Eigen::Vector3d b_eci = s.field.field_eci(r, now);
    out.field_body = a_bn * b_eci;
    if (s.dipole) out.loads[static_cast<int>(Disturbance::magnetic)].torque = magnetic_torque(*s.dipole, out.field_body);
  }
  if (s.inertia && on(Disturbance::gravity_gradient))
    out.loads[static_cast<int>(Disturbance::gravity_gradient)].torque =
        gravity_gradient_torque(a_bn * r, r.norm(), *s.inertia);

  Wrench total;
  for (int k = 0; k < kDisturbanceCount - 1; ++k) total += out.loads[k];
  out.loads[static_cast<int>(Disturbance::total)] = total;
  return out;
}

}  // namespace facetray::env
