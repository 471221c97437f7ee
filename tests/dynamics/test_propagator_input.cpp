// The propagator's refusals (bad inertia, settings, times, states) and its observer contract: called exactly at
// the requested times, in order, with the state the run ends on at t_end.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "dyn_test_support.hpp"
#include "dynamics/rigid_body.hpp"
#include "tables/input_error.hpp"

using namespace facetray;
using namespace facetray::dyn;
using namespace facetray::dyn_test;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

RigidBody asymmetric() {
  RigidBody b;
  b.inertia = Eigen::Vector3d(100.0, 120.0, 80.0).asDiagonal();
  return b;
}

AttitudeState tumbling() {
  AttitudeState s;
  s.t = 10.0;
  s.q_bn = Eigen::Quaterniond(0.3, -0.5, 0.7, 0.2).normalized();
  s.omega = Eigen::Vector3d(0.05, 0.1, -0.03);
  return s;
}

// Asserts that constructing a propagator throws InputError whose message contains `fragment`.
void expect_refused(const RigidBody& body, const IntegratorSettings& settings, const std::string& fragment) {
  try {
    AttitudePropagator(body, {}, settings);
    ADD_FAILURE() << "expected InputError (" << fragment << ")";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(PropagatorInput, BadInertiaIsRefused) {
  RigidBody b = asymmetric();
  b.inertia(0, 1) = 1.0;  // (1, 0) stays 0
  expect_refused(b, {}, "not symmetric");
  b = asymmetric();
  b.inertia(2, 2) = -80.0;
  expect_refused(b, {}, "not positive definite");
  b = asymmetric();  // positive diagonal, eigenvalues 220, -20, 80
  b.inertia(0, 1) = b.inertia(1, 0) = 120.0;
  b.inertia(1, 1) = 100.0;
  expect_refused(b, {}, "not positive definite");
  b = asymmetric();
  b.inertia(1, 2) = b.inertia(2, 1) = kNaN;
  expect_refused(b, {}, "inertia is not finite");
  b = asymmetric();
  b.wheel_momentum.y() = kInf;
  expect_refused(b, {}, "wheel momentum is not finite");
  // A symmetric, positive definite non-diagonal inertia is fine.
  b = asymmetric();
  b.inertia(0, 2) = b.inertia(2, 0) = 10.0;
  EXPECT_NO_THROW(AttitudePropagator(b, {}, IntegratorSettings{}));
}

TEST(PropagatorInput, BadSettingsAreRefused) {
  const RigidBody b = asymmetric();
  IntegratorSettings s;
  s.abs_tolerance = kNaN;
  expect_refused(b, s, "integrator setting is not finite");
  s = {};
  s.rel_tolerance = 0.0;
  expect_refused(b, s, "must be > 0");
  s = {};
  s.max_step = -1.0;
  expect_refused(b, s, "must be > 0");
  s = {};
  s.initial_step = kInf;
  expect_refused(b, s, "integrator setting is not finite");
}

TEST(PropagatorInput, BadTimesAreRefused) {
  const AttitudePropagator prop(asymmetric(), {}, IntegratorSettings{});
  auto advance = [&](double t_end, const std::vector<double>& times, AttitudeState s = tumbling()) {
    prop.advance(s, t_end, times, [](const AttitudeState&) {});
  };
  EXPECT_THROW(advance(9.0, {}), std::invalid_argument);   // t_end < t
  EXPECT_THROW(advance(kNaN, {}), std::invalid_argument);  // t_end not finite
  EXPECT_THROW(advance(kInf, {}), std::invalid_argument);
  EXPECT_THROW(advance(20.0, {12.0, 12.0}), std::invalid_argument);  // not increasing
  EXPECT_THROW(advance(20.0, {15.0, 12.0}), std::invalid_argument);
  EXPECT_THROW(advance(20.0, {10.0}), std::invalid_argument);  // at state.t: outside (t, t_end]
  EXPECT_THROW(advance(20.0, {20.5}), std::invalid_argument);  // after t_end
  EXPECT_THROW(advance(20.0, {kNaN}), std::invalid_argument);
  AttitudeState nan_t = tumbling();
  nan_t.t = kNaN;  // would otherwise skip the loop and come back unchanged, labelled t_end
  EXPECT_THROW(advance(20.0, {}, nan_t), std::invalid_argument);
  // t_end == t with no times: nothing to do, the state is untouched.
  AttitudeState s = tumbling();
  EXPECT_NO_THROW(prop.advance(s, 10.0, {}, {}));
  EXPECT_EQ(s.omega, tumbling().omega);
  EXPECT_EQ(prop.steps(), 0);
}

TEST(PropagatorInput, BadStatesAndTorquesAreRefused) {
  const AttitudePropagator prop(asymmetric(), {}, IntegratorSettings{});
  AttitudeState s = tumbling();
  s.omega.z() = kNaN;
  EXPECT_THROW(prop.advance(s, 20.0, {}, {}), InputError);
  s = tumbling();
  s.q_bn = Eigen::Quaterniond(0.0, 0.0, 0.0, 0.0);
  EXPECT_THROW(prop.advance(s, 20.0, {}, {}), InputError);
  // A torque that turns NaN mid-run stops the run instead of filling the state with NaN.
  const AttitudePropagator nan_torque(
      asymmetric(), [](const AttitudeState& x) { return Eigen::Vector3d(x.t > 15.0 ? kNaN : 0.0, 0.0, 0.0); },
      IntegratorSettings{});
  s = tumbling();
  EXPECT_THROW(nan_torque.advance(s, 20.0, {}, {}), std::runtime_error);
}

TEST(PropagatorInput, ObserverSeesExactlyTheRequestedTimesInOrder) {
  // Irregular times: denser than the steps, sparser, one on t_end; an unnormalised initial q is normalised.
  const AttitudePropagator prop(asymmetric(), {}, IntegratorSettings{});
  AttitudeState s = tumbling();
  s.q_bn.coeffs() *= 3.0;
  const std::vector<double> times = {10.0 + 1e-9, 10.001, 10.002, 10.5, 11.0, 17.25, 99.0, 99.0 + 1e-7, 250.0, 300.0};
  std::vector<double> seen;
  AttitudeState last;
  prop.advance(s, 300.0, times, [&](const AttitudeState& o) {
    seen.push_back(o.t);
    last = o;
    EXPECT_NEAR(o.q_bn.norm(), 1.0, 1e-14);
  });
  EXPECT_EQ(seen, times);  // exact equality: the observer gets the requested times, not step times
  EXPECT_EQ(s.t, 300.0);
  EXPECT_EQ(last.omega, s.omega);  // observed at t_end = the state the run ends on
  EXPECT_EQ(last.q_bn.coeffs(), s.q_bn.coeffs());
  EXPECT_NEAR(s.q_bn.norm(), 1.0, 1e-14);
  // The dense output agrees with a run that ends at the observer time (within the tolerance).
  AttitudeState t = tumbling();
  const AttitudePropagator stop(asymmetric(), {}, IntegratorSettings{});
  std::vector<AttitudeState> at;
  stop.advance(t, 99.0, {17.25}, [&](const AttitudeState& o) { at.push_back(o); });
  ASSERT_EQ(at.size(), 1u);
  AttitudeState u = tumbling();
  stop.advance(u, 17.25, {}, {});
  EXPECT_LT((at[0].omega - u.omega).norm(), 1e-10);
  EXPECT_LT(at[0].q_bn.angularDistance(u.q_bn), 1e-10);
}
