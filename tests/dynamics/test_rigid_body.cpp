// The rigid-body propagator against conservation laws (torque-free momentum and energy, torque impulse), the
// closed-form body-frame nutation of an axisymmetric body with and without a wheel, the exact spin-up under a
// principal-axis torque, and a brute-force fixed-step RK4 of Euler's equations.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "dyn_test_support.hpp"
#include "dynamics/rigid_body.hpp"

using namespace facetray;
using namespace facetray::dyn;
using namespace facetray::dyn_test;

namespace {

RigidBody body_of(const Eigen::Vector3d& principal, const Eigen::Vector3d& wheel = Eigen::Vector3d::Zero()) {
  RigidBody b;
  b.inertia = principal.asDiagonal();
  b.wheel_momentum = wheel;
  return b;
}

AttitudeState start(const Eigen::Vector3d& omega) {
  AttitudeState s;
  s.q_bn = Eigen::Quaterniond(0.3, -0.5, 0.7, 0.2).normalized();  // a generic attitude
  s.omega = omega;
  return s;
}

// Euler's equations I w' = -w x I w by classical RK4 with a fixed step: an independent few-line integrator.
Eigen::Vector3d rk4_torque_free(const Eigen::Matrix3d& I, Eigen::Vector3d w, double t_end, double h) {
  const Eigen::Matrix3d inv = I.inverse();
  auto f = [&](const Eigen::Vector3d& x) -> Eigen::Vector3d { return -inv * x.cross(I * x); };
  const int n = static_cast<int>(std::lround(t_end / h));
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d k1 = f(w), k2 = f(w + 0.5 * h * k1), k3 = f(w + 0.5 * h * k2), k4 = f(w + h * k3);
    w += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return w;
}

}  // namespace

TEST(RigidBody, TorqueFreeAsymmetricConservesMomentumAndEnergy) {
  // An asymmetric body tumbling about no principal axis: H_N and E are constants of the motion (Hughes 1986),
  // held to 1e-9 relative over 1e4 s with the default settings.
  const RigidBody body = body_of({100.0, 120.0, 80.0});
  const AttitudePropagator prop(body, {}, IntegratorSettings{});
  AttitudeState s = start({0.05, 0.1, -0.03});
  const Eigen::Vector3d h0 = inertial_momentum(body, s);
  const double e0 = kinetic_energy(body, s);
  double worst_h = 0.0, worst_e = 0.0;
  const auto seen = run(prop, s, 1e4, grid(0.0, 100.0, 100));
  ASSERT_EQ(seen.size(), 100u);
  for (const auto& o : seen) {
    worst_h = std::max(worst_h, (inertial_momentum(body, o) - h0).norm() / h0.norm());
    worst_e = std::max(worst_e, std::abs(kinetic_energy(body, o) - e0) / e0);
    EXPECT_NEAR(o.q_bn.norm(), 1.0, 1e-14);
  }
  EXPECT_LT(worst_h, 1e-9);
  EXPECT_LT(worst_e, 1e-9);
  EXPECT_DOUBLE_EQ(s.t, 1e4);
  EXPECT_NEAR((inertial_momentum(body, s) - h0).norm() / h0.norm(), 0.0, 1e-9);
  // The body really tumbles: the rate changes by more than its own size over the run.
  EXPECT_GT((s.omega - Eigen::Vector3d(0.05, 0.1, -0.03)).norm(), 0.01);
  // Cost: at least t/max_step = 1000 steps; the 1e-10 tolerances at |w| ~ 0.1 rad/s need a few thousand.
  std::printf("torque-free 1e4 s: %lld steps, %lld evaluations, |dH|/H %.2e, |dE|/E %.2e\n", prop.steps(),
              prop.evaluations(), worst_h, worst_e);
  EXPECT_GE(prop.steps(), 1000);
  EXPECT_LT(prop.steps(), 20000);
}

TEST(RigidBody, TorqueFreeRateMatchesBruteForceRk4) {
  // The same asymmetric tumble: w(1000 s) against a fixed-step RK4 of Euler's equations (h = 0.005 s, global
  // error ~ (|w| h)^4 * t / h, far below 1e-9).
  const RigidBody body = body_of({100.0, 120.0, 80.0});
  const AttitudePropagator prop(body, {}, IntegratorSettings{});
  AttitudeState s = start({0.05, 0.1, -0.03});
  run(prop, s, 1000.0, {});
  const Eigen::Vector3d ref = rk4_torque_free(body.inertia, {0.05, 0.1, -0.03}, 1000.0, 0.005);
  EXPECT_LT((s.omega - ref).norm(), 1e-9 * ref.norm()) << s.omega.transpose() << " vs " << ref.transpose();
}

TEST(RigidBody, AxisymmetricBodyNutatesAtTheClosedFormRate) {
  // I1 = I2: w3 is constant and Euler's equations give (w1 + i w2)' = i lambda (w1 + i w2), lambda =
  // (I3 - I1)/I1 w3 (the body-frame precession of the axisymmetric body; Hughes 1986; Wie 2008). Phase of
  // (w1, w2) at 400 dense-output times over 2000 s (100 rad of phase).
  const double i1 = 100.0, i3 = 150.0, w3 = 0.1, lambda = (i3 - i1) / i1 * w3;
  const RigidBody body = body_of({i1, i1, i3});
  const AttitudePropagator prop(body, {}, IntegratorSettings{});
  AttitudeState s = start({0.03, 0.01, w3});
  const double phase0 = std::atan2(0.01, 0.03), wt = std::hypot(0.03, 0.01);
  const std::vector<double> times = grid(0.0, 5.0, 400);
  const auto seen = run(prop, s, 2000.0, times);
  ASSERT_EQ(seen.size(), times.size());
  double worst = 0.0;
  for (const auto& o : seen) {
    worst = std::max(worst, std::abs(angle_diff(std::atan2(o.omega.y(), o.omega.x()), phase0 + lambda * o.t)));
    EXPECT_NEAR(o.omega.z(), w3, 1e-12);
    EXPECT_NEAR(std::hypot(o.omega.x(), o.omega.y()), wt, 1e-8 * wt);  // a slow drift, ~2e-9 at 2000 s
  }
  std::printf("axisymmetric nutation: worst phase error %.2e rad over %.0f rad\n", worst, lambda * 2000.0);
  EXPECT_LT(worst, 1e-8);
}

TEST(RigidBody, WheelShiftsTheNutationRate) {
  // A rotor of body-frame momentum h along z: lambda = ((I3 - I1) w3 + h)/I1, from
  // I1 w1' = -w2 ((I3 - I1) w3 + h) and I1 w2' = w1 ((I3 - I1) w3 + h). A prolate
  // body (I3 < I1) whose wheel turns the body-frame nutation from retrograde (-0.02 rad/s) to prograde (+0.18).
  // The fast nutation of a small transverse rate (0.02 rad/s against the 1e-10 rad/s absolute tolerance) makes
  // this the least accurate case at the default settings: measured 1.9e-8 rad of phase after 90 rad, dE/E 1.1e-8
  // and dH/H 5.9e-10 after 500 s, each ten times smaller per decade of tolerance.
  const double i1 = 100.0, i3 = 80.0, w3 = 0.1, h = 20.0, lambda = ((i3 - i1) * w3 + h) / i1;
  const RigidBody body = body_of({i1, i1, i3}, {0.0, 0.0, h});
  const AttitudePropagator prop(body, {}, IntegratorSettings{});
  AttitudeState s = start({0.02, 0.0, w3});
  const Eigen::Vector3d h0 = inertial_momentum(body, s);
  const double e0 = kinetic_energy(body, s);
  const auto seen = run(prop, s, 500.0, grid(0.0, 2.5, 200));
  double worst = 0.0;
  for (const auto& o : seen) {
    worst = std::max(worst, std::abs(angle_diff(std::atan2(o.omega.y(), o.omega.x()), lambda * o.t)));
    EXPECT_NEAR(o.omega.z(), w3, 1e-12);
  }
  EXPECT_LT(worst, 5e-8);
  // The system momentum (body + rotor) is fixed in ECI and the body's 1/2 w^T I w is conserved too.
  EXPECT_LT((inertial_momentum(body, s) - h0).norm() / h0.norm(), 2e-9);
  EXPECT_NEAR(kinetic_energy(body, s) / e0, 1.0, 3e-8);
  // Tighter tolerances converge on the closed form: 1e-12 gives ~1e-10 rad.
  IntegratorSettings tight;
  tight.abs_tolerance = tight.rel_tolerance = 1e-12;
  const AttitudePropagator fine(body, {}, tight);
  AttitudeState f = start({0.02, 0.0, w3});
  fine.advance(f, 500.0, {}, {});
  EXPECT_LT(std::abs(angle_diff(std::atan2(f.omega.y(), f.omega.x()), lambda * 500.0)), 5e-10);
  EXPECT_NEAR(kinetic_energy(body, f) / e0, 1.0, 5e-10);
}

TEST(RigidBody, ConstantPrincipalTorqueFromRestSpinsUpExactly) {
  // T along principal y from rest: w x I w = 0 all the way, so w(t) = T/I_y t and the attitude turns about body y
  // by 1/2 (T/I_y) t^2: q(t) = q0 (x) [cos(th/2), 0, sin(th/2), 0].
  const RigidBody body = body_of({100.0, 120.0, 80.0});
  const double torque = 0.01, alpha = torque / 120.0;
  const AttitudePropagator prop(
      body, [&](const AttitudeState&) { return Eigen::Vector3d(0.0, torque, 0.0); }, IntegratorSettings{});
  AttitudeState s = start(Eigen::Vector3d::Zero());
  const Eigen::Quaterniond q0 = s.q_bn;
  const auto seen = run(prop, s, 200.0, grid(0.0, 7.0, 28));
  for (const auto& o : seen) {
    EXPECT_NEAR(o.omega.y(), alpha * o.t, 1e-13);
    EXPECT_EQ(o.omega.x(), 0.0);
    EXPECT_EQ(o.omega.z(), 0.0);
    const double th = 0.5 * alpha * o.t * o.t;
    const Eigen::Quaterniond q = q0 * Eigen::Quaterniond(std::cos(th / 2), 0.0, std::sin(th / 2), 0.0);
    EXPECT_LT(q.angularDistance(o.q_bn), 1e-9) << "t = " << o.t << ", th = " << th;
  }
}

TEST(RigidBody, TorqueImpulseEqualsMomentumChange) {
  // A torque fixed in ECI, varying in time, on a tumbling asymmetric body: H_N(t) - H_N(0) = int_0^t T_N dt
  // (Euler's second law), with T_N = (a sin wt, b cos wt, c) integrating to (a (1 - cos wt)/w, b sin wt / w, c t).
  const RigidBody body = body_of({100.0, 120.0, 80.0});
  const double a = 2e-3, b = -1e-3, c = 5e-4, w = 0.013;
  auto torque_eci = [&](double t) { return Eigen::Vector3d(a * std::sin(w * t), b * std::cos(w * t), c); };
  const AttitudePropagator prop(
      body,
      [&](const AttitudeState& s) { return Eigen::Vector3d(s.q_bn.toRotationMatrix().transpose() * torque_eci(s.t)); },
      IntegratorSettings{});
  AttitudeState s = start({0.05, 0.1, -0.03});
  const Eigen::Vector3d h0 = inertial_momentum(body, s);
  const double e0 = kinetic_energy(body, s);
  const auto seen = run(prop, s, 3000.0, grid(0.0, 50.0, 60));
  double worst = 0.0;
  for (const auto& o : seen) {
    const Eigen::Vector3d impulse(a * (1.0 - std::cos(w * o.t)) / w, b * std::sin(w * o.t) / w, c * o.t);
    const Eigen::Vector3d h = inertial_momentum(body, o);
    worst = std::max(worst, (h - h0 - impulse).norm() / h.norm());
    // The impulse integrated alongside the state is the same closed form.
    EXPECT_LT((o.impulse - impulse).norm(), 1e-9 * h.norm());
    // The work integrated alongside is the change of kinetic energy (dE/dt = w . T).
    EXPECT_NEAR(o.work, kinetic_energy(body, o) - e0, 1e-9 * e0);
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(RigidBody, ResultDoesNotDependOnHowTheRunIsCut) {
  // One advance to 1e4 s against 100 advances of 100 s, and the observed state at 5000 s against the state a
  // call ending there returns: equal within the integration tolerance (each cut restarts the stepper).
  const RigidBody body = body_of({100.0, 120.0, 80.0});
  const AttitudeState s0 = start({0.05, 0.1, -0.03});
  const AttitudePropagator one(body, {}, IntegratorSettings{}), many(body, {}, IntegratorSettings{});
  AttitudeState a = s0, b = s0;
  const auto mid = run(one, a, 1e4, {5000.0});
  for (int k = 1; k <= 100; ++k) many.advance(b, 100.0 * k, {}, {});
  ASSERT_EQ(mid.size(), 1u);
  EXPECT_DOUBLE_EQ(b.t, 1e4);
  EXPECT_LT((a.omega - b.omega).norm(), 1e-8 * a.omega.norm());
  EXPECT_LT(a.q_bn.angularDistance(b.q_bn), 1e-8);
  AttitudeState c = s0;
  const AttitudePropagator half(body, {}, IntegratorSettings{});
  half.advance(c, 5000.0, {}, {});
  EXPECT_LT((mid[0].omega - c.omega).norm(), 1e-8 * c.omega.norm());
  EXPECT_LT(mid[0].q_bn.angularDistance(c.q_bn), 1e-8);
  // The cuts cost steps (each restarts) but not many: at most one more per cut.
  EXPECT_LE(many.steps(), one.steps() + 100);
}

TEST(RigidBody, StepsLandOnControllerUpdates) {
  // A controller holds its torque between advance() calls and switches it at the call boundary: the propagator
  // must evaluate the torque only within [state.t, t_end] of each call (no step straddles the switch), and end on
  // t_end exactly, so the spin-up from rest is exact: w = T/I 50 s, then constant.
  const RigidBody body = body_of({100.0, 120.0, 80.0});
  double held = 0.02, t_lo = 1e300, t_hi = -1e300;
  const AttitudePropagator prop(
      body,
      [&](const AttitudeState& s) {
        t_lo = std::min(t_lo, s.t);
        t_hi = std::max(t_hi, s.t);
        return Eigen::Vector3d(held, 0.0, 0.0);
      },
      IntegratorSettings{});
  AttitudeState s = start(Eigen::Vector3d::Zero());
  for (const double t_end : {13.7, 50.0}) {
    prop.advance(s, t_end, {}, {});
    EXPECT_EQ(s.t, t_end);
  }
  EXPECT_EQ(t_lo, 0.0);
  EXPECT_EQ(t_hi, 50.0);
  EXPECT_NEAR(s.omega.x(), 0.02 / 100.0 * 50.0, 1e-14);
  held = 0.0;
  t_lo = 1e300;
  t_hi = -1e300;
  prop.advance(s, 137.0, {}, {});
  EXPECT_EQ(t_lo, 50.0);
  EXPECT_EQ(t_hi, 137.0);
  EXPECT_NEAR(s.omega.x(), 0.02 / 100.0 * 50.0, 1e-14);
  EXPECT_EQ(s.omega.y(), 0.0);
  EXPECT_EQ(s.omega.z(), 0.0);
}

TEST(RigidBody, RightHandSideFunctions) {
  // angular_acceleration: I w' = T - w x (I w + h), checked on components written out for a diagonal inertia;
  // quaternion_rate: R(q)' = R(q) [w x] (body to ECI), against a central difference of q (x) exp(w dt / 2).
  const RigidBody body = body_of({100.0, 120.0, 80.0}, {0.0, 0.0, 3.0});
  const Eigen::Vector3d w(0.05, 0.1, -0.03), t(0.01, -0.02, 0.005);
  const Eigen::Vector3d wd = angular_acceleration(body, w, t);
  // Euler's equations in components: I1 w1' = T1 - (I3 - I2) w2 w3 - w2 h3, I2 w2' = T2 - (I1 - I3) w3 w1 + w1 h3, ...
  EXPECT_NEAR(wd.x(), (0.01 - (80.0 - 120.0) * 0.1 * -0.03 - 0.1 * 3.0) / 100.0, 1e-15);
  EXPECT_NEAR(wd.y(), (-0.02 - (100.0 - 80.0) * -0.03 * 0.05 + 0.05 * 3.0) / 120.0, 1e-15);
  EXPECT_NEAR(wd.z(), (0.005 - (120.0 - 100.0) * 0.05 * 0.1) / 80.0, 1e-15);
  const Eigen::Quaterniond q = Eigen::Quaterniond(0.3, -0.5, 0.7, 0.2).normalized();
  const double dt = 1e-4;
  const Eigen::Quaterniond plus = q * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm() * dt, w.normalized()));
  const Eigen::Quaterniond minus = q * Eigen::Quaterniond(Eigen::AngleAxisd(-w.norm() * dt, w.normalized()));
  const Eigen::Vector4d fd = (plus.coeffs() - minus.coeffs()) / (2.0 * dt);
  EXPECT_LT((quaternion_rate(q, w).coeffs() - fd).norm(), 1e-10);
}
