// Free rigid-body attitude motion (dynamics/rigid_body.hpp; docs/simulate.md, "Equations of motion").
#include "dynamics/rigid_body.hpp"

#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tables/input_error.hpp"

namespace facetray::dyn {
namespace {

namespace odeint = boost::numeric::odeint;

// [q_w, q_x, q_y, q_z, w_x, w_y, w_z, J_x, J_y, J_z, W]: q_BN scalar first, the body rate (rad/s, body axes), the
// torque impulse in ECI (N m s) and the torque's work (J).
using State = std::array<double, 11>;

Eigen::Quaterniond quaternion_of(const State& x) { return {x[0], x[1], x[2], x[3]}; }
Eigen::Vector3d omega_of(const State& x) { return {x[4], x[5], x[6]}; }

// w' = I^-1 (T - w x (I w + h_w)): Euler's equations with a rotor of constant body-frame momentum h_w
// (dH/dt|_N = dH/dt|_B + w x H = T with H = I w + h_w; Hughes 1986, Sec. 3.7; Wie 2008, Sec. 6.4).
Eigen::Vector3d euler_rate(const RigidBody& body, const Eigen::Matrix3d& inertia_inverse, const Eigen::Vector3d& w,
                           const Eigen::Vector3d& torque) {
  return inertia_inverse * (torque - w.cross(body.inertia * w + body.wheel_momentum));
}

// q' = 1/2 q (x) [0, w]: A_BN^T = R(q) maps body to ECI, so R' = R [w x] (Shuster 1993, Eq. 305 written for the
// Hamilton product; Markley & Crassidis 2014, Eq. 3.20). Linear in q, so it holds for a non-unit q too.
Eigen::Quaterniond kinematic_rate(const Eigen::Quaterniond& q, const Eigen::Vector3d& w) {
  Eigen::Quaterniond r = q * Eigen::Quaterniond(0.0, w.x(), w.y(), w.z());
  r.coeffs() *= 0.5;
  return r;
}

// odeint's default error norm over the attitude (q, w) only: the impulse and work ride along as integrals the
// steps do not control, so their tiny magnitudes (N m s, J) never meet the absolute tolerance meant for q and w.
// Same per-component scale as default_error_checker: eps_abs + eps_rel (|x| + dt |x'|).
struct AttitudeErrorChecker {
  using value_type = double;
  using algebra_type = odeint::array_algebra;
  double eps_abs = 1e-10, eps_rel = 1e-10;
  template <class S, class D, class E, class T>
  double error(algebra_type&, const S& x_old, const D& dxdt_old, E& x_err, T dt) const {
    double worst = 0.0;
    for (int i = 0; i < 7; ++i)
      worst = std::max(worst, std::abs(x_err[i]) /
                                  (eps_abs + eps_rel * (std::abs(x_old[i]) + std::abs(dt) * std::abs(dxdt_old[i]))));
    return worst;
  }
};

void check_finite(double v, const char* what) {
  if (!std::isfinite(v)) throw InputError(std::string("attitude propagator: ") + what + " is not finite");
}

}  // namespace

Eigen::Vector3d angular_acceleration(const RigidBody& body, const Eigen::Vector3d& omega,
                                     const Eigen::Vector3d& torque) {
  return euler_rate(body, body.inertia.inverse(), omega, torque);
}

Eigen::Quaterniond quaternion_rate(const Eigen::Quaterniond& q_bn, const Eigen::Vector3d& omega) {
  return kinematic_rate(q_bn, omega);
}

Eigen::Vector3d inertial_momentum(const RigidBody& body, const AttitudeState& s) {
  // H_N = A_BN^T (I w + h_w) (the rotor's momentum is part of the system's).
  return s.q_bn.normalized().toRotationMatrix() * (body.inertia * s.omega + body.wheel_momentum);
}

double kinetic_energy(const RigidBody& body, const AttitudeState& s) {
  return 0.5 * s.omega.dot(body.inertia * s.omega);  // E = 1/2 w^T I w
}

AttitudePropagator::AttitudePropagator(const RigidBody& body, TorqueFunction torque,
                                       const IntegratorSettings& settings)
    : body_(body), torque_(std::move(torque)), settings_(settings) {
  for (int i = 0; i < 9; ++i) check_finite(body.inertia.data()[i], "the inertia");
  for (int i = 0; i < 3; ++i) check_finite(body.wheel_momentum[i], "the wheel momentum");
  if ((body.inertia - body.inertia.transpose()).cwiseAbs().maxCoeff() > 1e-9 * body.inertia.cwiseAbs().maxCoeff())
    throw InputError("attitude propagator: the inertia matrix is not symmetric");
  const Eigen::LLT<Eigen::Matrix3d> llt(body.inertia);
  if (llt.info() != Eigen::Success || body.inertia.diagonal().minCoeff() <= 0.0)
    throw InputError("attitude propagator: the inertia matrix is not positive definite");
  inertia_inverse_ = body.inertia.inverse();
  for (double v : {settings.abs_tolerance, settings.rel_tolerance, settings.max_step, settings.initial_step}) {
    check_finite(v, "an integrator setting");
    if (v <= 0.0) throw InputError("attitude propagator: tolerances, max_step and initial_step must be > 0");
  }
}

void AttitudePropagator::advance(AttitudeState& state, double t_end, const std::vector<double>& times,
                                 const std::function<void(const AttitudeState&)>& observe) const {
  // A NaN state.t would fail every comparison below and return the state unchanged, labelled t_end.
  if (!std::isfinite(state.t) || !std::isfinite(t_end) || t_end < state.t)
    throw std::invalid_argument("AttitudePropagator::advance: state.t and t_end must be finite, t_end >= state.t");
  for (std::size_t i = 0; i < times.size(); ++i)
    if (!(times[i] > state.t && times[i] <= t_end && (i == 0 || times[i] > times[i - 1])))
      throw std::invalid_argument("AttitudePropagator::advance: observer times must increase within (t, t_end]");
  if (t_end == state.t) return;

  // The right-hand side; the torque sees the normalised quaternion, so a renormalisation of q changes only the
  // quaternion part of the derivative, by the same factor (q' is linear in q) -- see the loop below.
  auto system = [this](const State& x, State& dxdt, double t) {
    AttitudeState s;
    s.t = t;
    s.q_bn = quaternion_of(x).normalized();
    s.omega = omega_of(x);
    const Eigen::Vector3d torque = torque_ ? torque_(s) : Eigen::Vector3d::Zero();
    ++evaluations_;
    // A NaN error estimate passes odeint's `err > 1` test, so a NaN torque would be accepted and spread silently.
    if (!torque.allFinite())
      throw std::runtime_error("AttitudePropagator: the torque at t = " + std::to_string(t) + " s is not finite");
    const Eigen::Quaterniond qd = kinematic_rate(quaternion_of(x), s.omega);
    const Eigen::Vector3d wd = euler_rate(body_, inertia_inverse_, s.omega, torque);
    const Eigen::Vector3d jd = s.q_bn.toRotationMatrix() * torque;  // dH_N/dt = A_BN^T T
    dxdt = {qd.w(), qd.x(), qd.y(), qd.z(), wd.x(), wd.y(), wd.z(), jd.x(), jd.y(), jd.z(), s.omega.dot(torque)};
  };
  // Renormalises q in place and scales the quaternion part of its derivative to match (exact: the torque and
  // w' depend on q/|q| only, q' = 1/2 q (x) w is linear in q).
  auto renormalise = [](State& x, State* dxdt) {
    const double n = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3]);
    for (int i = 0; i < 4; ++i) {
      x[i] /= n;
      if (dxdt) (*dxdt)[i] /= n;
    }
  };
  auto to_state = [](const State& x, double t) {
    AttitudeState s;
    s.t = t;
    s.q_bn = quaternion_of(x).normalized();
    s.omega = omega_of(x);
    s.impulse = {x[7], x[8], x[9]};
    s.work = x[10];
    return s;
  };

  // Dormand-Prince 5(4) with odeint's step-size controller (the error norm over q and w, step adjuster capped at
  // max_step), driven step by step: dense_output_runge_kutta keeps its state
  // and FSAL derivative private, so renormalising q there would need initialize() and one more torque evaluation
  // per step. Here the accepted state is renormalised and its derivative rescaled instead (6 evaluations a step).
  using Stepper = odeint::runge_kutta_dopri5<State>;
  odeint::controlled_runge_kutta<Stepper, AttitudeErrorChecker,
                                 odeint::default_step_adjuster<double, double>>
      controlled(AttitudeErrorChecker{settings_.abs_tolerance, settings_.rel_tolerance},
                 odeint::default_step_adjuster<double, double>(settings_.max_step));
  State x = {state.q_bn.w(), state.q_bn.x(), state.q_bn.y(), state.q_bn.z(),
             state.omega.x(), state.omega.y(), state.omega.z(), state.impulse.x(), state.impulse.y(),
             state.impulse.z(), state.work};
  for (double v : x) check_finite(v, "the initial state");
  if (state.q_bn.norm() == 0.0) throw InputError("attitude propagator: the initial quaternion is zero");
  State dxdt{}, x_new{}, dxdt_new{};
  renormalise(x, nullptr);
  double t = state.t;
  system(x, dxdt, t);  // a restart: no derivative is carried over from an earlier call
  double dt = std::min(next_step_ > 0.0 ? next_step_ : settings_.initial_step, settings_.max_step);
  std::size_t next = 0;
  while (t < t_end) {
    odeint::failed_step_checker fail_checker;  // throws after 500 rejections in a row
    double t_new = t, dt_used = 0.0;
    bool last = false;
    for (;;) {
      last = dt >= t_end - t;
      if (last) dt = t_end - t;  // land on t_end exactly: never step across a torque switch
      dt_used = dt;
      t_new = t;
      if (controlled.try_step(system, x, dxdt, t_new, x_new, dxdt_new, dt) == odeint::success) break;
      fail_checker();
    }
    if (last) {
      t_new = t_end;
    } else {
      next_step_ = dt;  // the controller's proposal for the next step (not the t_end-clipped one)
    }
    if (dt_used <= 0.0 || !(t_new > t))  // t + dt == t: the loop would never end
      throw std::runtime_error("AttitudePropagator::advance: the step size underflowed at t = " + std::to_string(t) +
                               " s");
    ++steps_;
    const State dxdt_end = dxdt_new;  // the derivative at the step's own (not yet renormalised) end state
    renormalise(x_new, &dxdt_new);
    // Dense output on [t, t_new]: the Dormand-Prince continuous extension (Hairer, Norsett & Wanner 1993, II.6),
    // from the old state and derivative, the stages of this accepted step and the derivative at the step's own
    // end (dxdt_end: the rescaled one would bend the interpolant off the method's by |q| - 1). The interpolated q
    // is normalised before it is handed out.
    for (; next < times.size() && times[next] <= t_new; ++next) {
      if (times[next] == t_new) {
        observe(to_state(x_new, t_new));
      } else {
        State xo{};
        controlled.stepper().calc_state(times[next], xo, x, dxdt, t, x_new, dxdt_end, t_new);
        observe(to_state(xo, times[next]));
      }
    }
    x.swap(x_new);
    dxdt.swap(dxdt_new);
    t = t_new;
  }
  state = to_state(x, t_end);
}

Eigen::Vector3d lvlh_roll_pitch_yaw(const Eigen::Quaterniond& q_bn, const Eigen::Vector3d& r_eci,
                                    const Eigen::Vector3d& v_eci) {
  // LVLH axes in ECI: z = -r/|r|, y = -(r x v)/|r x v|, x = y x z (the rows of A_LN).
  const Eigen::Vector3d z = -r_eci.normalized();
  const Eigen::Vector3d y = -r_eci.cross(v_eci).normalized();
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Matrix3d a_ln;
  a_ln.row(0) = x.transpose();
  a_ln.row(1) = y.transpose();
  a_ln.row(2) = z.transpose();
  const Eigen::Matrix3d a_bl = q_bn.normalized().toRotationMatrix().transpose() * a_ln.transpose();
  // A_BL = R1(roll) R2(pitch) R3(yaw): A_BL(0,2) = -sin(pitch), A_BL(0,1)/A_BL(0,0) = tan(yaw),
  // A_BL(1,2)/A_BL(2,2) = tan(roll) (Wertz 1978, App. E, 3-2-1 Euler angles; Diebel 2006, Eq. 290).
  const double pitch = std::asin(std::clamp(-a_bl(0, 2), -1.0, 1.0));
  const double yaw = std::atan2(a_bl(0, 1), a_bl(0, 0));
  const double roll = std::atan2(a_bl(1, 2), a_bl(2, 2));
  return {roll, pitch, yaw};
}

}  // namespace facetray::dyn
