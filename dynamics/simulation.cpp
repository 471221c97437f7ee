// A free-attitude run (dynamics/simulation.hpp; docs/simulate.md).
#include "dynamics/simulation.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "environment/constants.hpp"
#include "environment/disturbances.hpp"
#include "tables/input_error.hpp"

namespace facetray::dyn {
namespace {

using env::Disturbance;

constexpr Disturbance kTableSource[] = {Disturbance::srp,  Disturbance::albedo, Disturbance::ir,
                                        Disturbance::drag, Disturbance::total,  Disturbance::gravity_gradient,
                                        Disturbance::magnetic};  // by Source; drag_damping has none (total)

env::AttitudeInput attitude_input(const env::KeplerOrbit& orbit, const env::SunModel& sun, double t) {
  const env::OrbitState st = orbit.at(t);
  env::AttitudeInput in;
  in.t = t;
  in.r = st.r;
  in.v = st.v;
  in.r_sun = sun.position(t);
  return in;
}

// The small-angle rotation vector (rad) that turns the reference frame into the body frame, in body axes.
Eigen::Vector3d rotation_vector(const Eigen::Quaterniond& q_ref, const Eigen::Quaterniond& q) {
  Eigen::Quaterniond e = q_ref.conjugate() * q;  // R(e) = R(q_ref)^T R(q): body to reference axes
  if (e.w() < 0.0) e.coeffs() = -e.coeffs();
  const Eigen::AngleAxisd aa(e);
  return aa.angle() * aa.axis();
}

struct TorqueModel {
  env::DisturbanceSetup setup;
  // The rate derivatives come from the rigid table: recombined RCD tables drop them (they have no per-material
  // terms), and the panels' optics do not change drag.
  const Table* damping = nullptr;

  // Every source's torque (N m, body, about the centre of mass) at the state, and the sample behind them.
  std::array<Eigen::Vector3d, kSourceCount> torques(const AttitudeState& st, env::DisturbanceSample* out) const {
    const env::DisturbanceSample d = env::evaluate_disturbances_at(setup, st.t, st.q_bn);
    std::array<Eigen::Vector3d, kSourceCount> t{};
    Eigen::Vector3d total = Eigen::Vector3d::Zero();
    for (int k = 0; k < kSourceCount - 1; ++k) {
      if (static_cast<Source>(k) == Source::drag_damping) {
        t[k] = Eigen::Vector3d::Zero();
        // Omega = (w - w_E) / V: the body's rate relative to the air, which turns with the Earth (docs/simulate.md,
        // "Aerodynamic damping").
        if (damping && d.speed_rel > 0.0) {
          const Eigen::Vector3d w_air = st.q_bn.conjugate() * Eigen::Vector3d(0.0, 0.0, env::kEarthRotationRate);
          t[k] = d.dynamic_pressure * damping->drag_rate(d.wind_body).torque * ((st.omega - w_air) / d.speed_rel);
        }
      } else {
        t[k] = d.load(kTableSource[k]).torque;
      }
      total += t[k];
    }
    t[static_cast<int>(Source::total)] = total;
    if (out) *out = d;
    return t;
  }
};

}  // namespace

const char* source_name(Source s) {
  static const char* const names[kSourceCount] = {"srp",  "albedo", "ir", "drag", "drag_damping", "gravity_gradient",
                                                  "magnetic", "total"};
  return names[static_cast<int>(s)];
}

Eigen::Vector3d attitude_rate(const env::AttitudeProvider& law, const env::KeplerOrbit& orbit,
                              const env::SunModel& sun, double t) {
  const double h = 1.0;
  // A history file has an end: near either one the stencil turns one-sided, inside the file's span.
  const auto [lo, hi] = law.span();
  const Eigen::Quaterniond q0 = law.attitude(attitude_input(orbit, sun, t));
  auto at = [&](double dt) {
    Eigen::Quaterniond q = law.attitude(attitude_input(orbit, sun, t + dt));
    if (q.dot(q0) < 0.0) q.coeffs() = -q.coeffs();
    return Eigen::Vector4d(q.coeffs());
  };
  // q' by a fourth-order difference (error ~ (w h)^4 / 30 relative): central, or forward / backward at a file's end.
  Eigen::Vector4d qd;
  if (t - 2.0 * h >= lo && t + 2.0 * h <= hi)
    qd = (8.0 * (at(h) - at(-h)) - (at(2.0 * h) - at(-2.0 * h))) / (12.0 * h);
  else if (t + 4.0 * h <= hi)
    qd = (-25.0 * at(0.0) + 48.0 * at(h) - 36.0 * at(2.0 * h) + 16.0 * at(3.0 * h) - 3.0 * at(4.0 * h)) / (12.0 * h);
  else if (t - 4.0 * h >= lo)
    qd = (25.0 * at(0.0) - 48.0 * at(-h) + 36.0 * at(-2.0 * h) - 16.0 * at(-3.0 * h) + 3.0 * at(-4.0 * h)) / (12.0 * h);
  else
    throw InputError(law.describe() + ": spans under 4 s around t = " + std::to_string(t) +
                     " s; give the rate (--initial-rate)");
  // [0, w] = 2 q* q' (q' = 1/2 q (x) [0, w], docs/simulate.md).
  Eigen::Quaterniond qdot;
  qdot.coeffs() = qd;
  return 2.0 * (q0.conjugate() * qdot).vec();
}

SimulateResult run_simulation(const SimulationInputs& in, const SimulationSettings& s,
                              const SimulateProgress& progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  if (!in.loads.table || !in.loads.orbit || !in.loads.sun || !in.loads.atmosphere)
    throw std::logic_error("run_simulation: incomplete SimulationInputs");
  const env::KeplerOrbit& orbit = *in.loads.orbit;
  const env::SunModel& sun = *in.loads.sun;
  const Table& base_table = *in.loads.table;
  SimulateResult result;
  const RigidBody& body = in.body;

  TorqueModel model{in.loads, nullptr};
  model.setup.inertia = body.inertia;
  for (int k = 0; k < kSourceCount - 1; ++k)
    if (static_cast<Source>(k) != Source::drag_damping)
      model.setup.enabled[static_cast<int>(kTableSource[k])] = s.enabled[k];
  const bool drag_on = s.enabled[static_cast<int>(Source::drag)];
  if (!drag_on)
    result.damping_note = "drag is off";
  else if (!s.damping)
    result.damping_note = "--no-damping";
  else if (!base_table.has_drag_rate())
    result.damping_note = !in.drag_rate_note.empty()
                              ? in.drag_rate_note
                              : "the table has no drag_rate channels (build it with --rate-derivatives, about the "
                                "centre of mass)";
  if (drag_on && s.damping && base_table.has_drag_rate()) model.damping = &base_table;
  result.damping_used = model.damping != nullptr;

  // Control: every panel state's table, recombined once from the basis.
  std::optional<RcdTables> rcd_tables;
  std::unique_ptr<env::AttitudeProvider> target;
  if (s.rcd) {
    rcd_tables.emplace(base_table, *s.rcd, in.materials);
    target = env::make_attitude(s.rcd->target, s.rcd->source + ": [rcd] target");
  }

  const auto law = env::make_attitude(s.initial_attitude, "--initial-attitude");
  const auto reference = env::make_attitude(s.reference.empty() ? s.initial_attitude : s.reference, "--reference");
  result.initial_description = law->describe();
  result.reference_description = reference->describe();
  // The offset turns the body by roll, pitch, yaw (3-2-1) from the law's attitude: R(q) = R(q_law) A_BL^T.
  const Eigen::Quaterniond offset = Eigen::AngleAxisd(s.initial_offset.z(), Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(s.initial_offset.y(), Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(s.initial_offset.x(), Eigen::Vector3d::UnitX());
  AttitudeState state;
  state.q_bn = (law->attitude(attitude_input(orbit, sun, 0.0)) * offset).normalized();
  state.omega = s.initial_rate ? *s.initial_rate
                               : Eigen::Vector3d(offset.conjugate() * attitude_rate(*law, orbit, sun, 0.0));

  unsigned rcd_state = 0;
  Eigen::Vector3d command = Eigen::Vector3d::Zero();
  auto update_control = [&](const AttitudeState& st) {
    if (!s.rcd) return;
    const Eigen::Quaterniond q_t = target->attitude(attitude_input(orbit, sun, st.t));
    const Eigen::Vector3d theta = rotation_vector(q_t, st.q_bn);
    const Eigen::Matrix3d a_bt = (q_t.conjugate() * st.q_bn).toRotationMatrix().transpose();
    const Eigen::Vector3d rate_error = st.omega - a_bt * attitude_rate(*target, orbit, sun, st.t);
    command = rcd_command(*s.rcd, theta, rate_error);
    rcd_state = rcd_switch(*s.rcd, command);
    model.setup.table = &rcd_tables->table(rcd_state);
  };

  auto record = [&](const AttitudeState& st) {
    SimulateRow row;
    row.state = st;
    env::DisturbanceSample d;
    row.torque = model.torques(st, &d);
    row.r = d.state.r;
    row.v = d.state.v;
    row.lit = d.lit;
    row.density = d.density;
    row.field_body = d.field_body;
    row.rpy = lvlh_roll_pitch_yaw(st.q_bn, d.state.r, d.state.v);
    const Eigen::Quaterniond q_ref = reference->attitude(attitude_input(orbit, sun, st.t));
    if (s.pointing_axis) {
      const Eigen::Vector3d a = st.q_bn * *s.pointing_axis, b = q_ref * *s.pointing_axis;
      row.pointing_error = std::atan2(a.cross(b).norm(), a.dot(b));
    } else {
      row.pointing_error = rotation_vector(q_ref, st.q_bn).norm();
    }
    row.rcd_state = rcd_state;
    row.rcd_command = command;
    row.impulse = st.impulse;
    row.work = st.work;
    result.rows.push_back(row);
  };

  AttitudePropagator propagator(
      body, [&](const AttitudeState& st) { return model.torques(st, nullptr)[static_cast<int>(Source::total)]; },
      s.integrator);

  const double duration = in.duration;
  std::vector<double> out_times;
  for (long long k = 1;; ++k) {
    const double t = std::min(k * s.step, duration);
    out_times.push_back(t);
    if (t >= duration * (1.0 - 1e-12)) {
      out_times.back() = duration;
      break;
    }
  }
  // Segments end on the controller's updates (a panel switch is never stepped across) or, without control, every
  // 1/200 of the run for the progress report.
  const double segment = s.rcd ? s.rcd->update_interval : std::max(duration / 200.0, s.step);
  update_control(state);
  record(state);
  size_t next = 0;
  double t0 = 0.0;
  while (t0 < duration) {
    double t1 = t0 + segment;
    if (t1 >= duration * (1.0 - 1e-12)) t1 = duration;
    if (!(t1 > t0)) throw std::runtime_error("run_simulation: the segment length underflowed at t = " +
                                             std::to_string(t0) + " s");
    std::vector<double> seg;
    while (next < out_times.size() && out_times[next] <= t1) seg.push_back(out_times[next++]);
    propagator.advance(state, t1, seg, record);
    t0 = t1;
    update_control(state);
    // The row at t1 was recorded before the update; it carries the state the segment ran with.
    if (progress) progress(t0, duration);
  }
  result.steps = propagator.steps();
  result.evaluations = propagator.evaluations();
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result;
}

}  // namespace facetray::dyn
