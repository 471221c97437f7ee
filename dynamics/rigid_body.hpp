#pragma once
// Free rigid-body attitude motion: Euler's equations with an internal wheel, quaternion kinematics, integrated by
// Boost.Odeint's Dormand-Prince 5(4) stepper with dense output (docs/simulate.md, "Equations of motion").
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <vector>

namespace facetray::dyn {

// Mass properties about the centre of mass, body axes.
struct RigidBody {
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Identity();  // kg m^2, symmetric positive definite
  Eigen::Vector3d wheel_momentum = Eigen::Vector3d::Zero();  // N m s, an internal rotor spinning at constant rate
                                                             // relative to the body (dual-spin), body axes
};

// The attitude state at time t (s since the epoch). q_bn follows environment/frames.hpp: scalar first, A_BN =
// q_bn.toRotationMatrix()^T maps ECI components to body components. omega is the body's angular velocity relative
// to inertial space, in body axes, rad/s.
struct AttitudeState {
  double t = 0.0;
  Eigen::Quaterniond q_bn = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();
  // Integrated alongside, for the conservation checks of a run with torques: the torque impulse in ECI,
  // int A_BN^T T dt (N m s, equals the change of inertial_momentum), and the work int w . T dt (J, equals the
  // change of kinetic_energy).
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero();
  double work = 0.0;
};

// External torque (N m, body axes, about the centre of mass) as a function of the state.
using TorqueFunction = std::function<Eigen::Vector3d(const AttitudeState&)>;

// The right-hand side, for tests and for anyone integrating with another scheme:
//   I w' = T - w x (I w + h_w)                    (Euler's equations with a rotor; Hughes 1986, Sec. 3.7)
//   q'   = 1/2 q (x) [0, w]                        (Hamilton product; q maps body to ECI as a rotation)
Eigen::Vector3d angular_acceleration(const RigidBody& body, const Eigen::Vector3d& omega, const Eigen::Vector3d& torque);
Eigen::Quaterniond quaternion_rate(const Eigen::Quaterniond& q_bn, const Eigen::Vector3d& omega);

// Angular momentum in ECI, N m s: A_BN^T (I w + h_w). Constant without external torque.
Eigen::Vector3d inertial_momentum(const RigidBody& body, const AttitudeState& s);
// Rotational kinetic energy of the body, J: 1/2 w^T I w (the rotor's own energy is constant and left out).
double kinetic_energy(const RigidBody& body, const AttitudeState& s);

struct IntegratorSettings {
  double abs_tolerance = 1e-10;  // per state component (quaternion: 1; rates: rad/s)
  double rel_tolerance = 1e-10;
  double max_step = 10.0;        // s; the stepper never takes a longer step (torques vary along the orbit)
  double initial_step = 0.1;     // s
};

// Integrates the attitude with an adaptive Dormand-Prince 5(4) stepper and dense output. The quaternion is
// renormalised after every accepted step (the error control keeps |q| - 1 at the tolerance in between), with the
// FSAL derivative rescaled to match; observed states carry a normalised q. Bad inertia (not finite, not symmetric,
// not positive definite) or settings (not finite, <= 0) throw InputError. An empty TorqueFunction means no torque.
class AttitudePropagator {
 public:
  AttitudePropagator(const RigidBody& body, TorqueFunction torque, const IntegratorSettings& settings);
  // Advances `state` to `t_end` (> state.t) and calls `observe` at each of `times` (increasing, within
  // (state.t, t_end]) with the densely interpolated state. The stepper restarts at each call (a fresh derivative,
  // the step size the controller last proposed) and its last step ends on t_end exactly, so a torque that jumps at
  // t_end (a controller's switch) is never stepped across. Throws std::invalid_argument for a non-finite state.t
  // or t_end, t_end < state.t or times that do not increase within (state.t, t_end]; InputError for a non-finite
  // or zero initial state; std::runtime_error for a non-finite torque. q keeps its sign continuous (w may turn
  // negative).
  void advance(AttitudeState& state, double t_end, const std::vector<double>& times,
               const std::function<void(const AttitudeState&)>& observe) const;
  long long steps() const { return steps_; }              // accepted steps so far
  long long evaluations() const { return evaluations_; }  // torque evaluations so far

 private:
  RigidBody body_;
  Eigen::Matrix3d inertia_inverse_;
  TorqueFunction torque_;
  IntegratorSettings settings_;
  mutable long long steps_ = 0, evaluations_ = 0;
  mutable double next_step_ = 0.0;  // the controller's last proposed step, s (0: none yet, use initial_step)
};

// Roll, pitch and yaw (rad) of the body relative to LVLH as a 3-2-1 (yaw about z, then pitch about y', then roll
// about x'') sequence: A_BL = R1(roll) R2(pitch) R3(yaw). LVLH: z to nadir (-r), y = -(r x v)/|r x v| (the negative
// orbit normal), x = y x z (along the velocity for a circular orbit); the attitude `nadir` is all zeros.
Eigen::Vector3d lvlh_roll_pitch_yaw(const Eigen::Quaterniond& q_bn, const Eigen::Vector3d& r_eci,
                                    const Eigen::Vector3d& v_eci);

}  // namespace facetray::dyn
