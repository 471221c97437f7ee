#pragma once
// Shared by the dynamics tests: running a propagator while recording the observed states, and small geometry helpers.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dynamics/rigid_body.hpp"

namespace facetray::dyn_test {

// Advances `state` to t_end and returns the states observed at `times`.
inline std::vector<dyn::AttitudeState> run(const dyn::AttitudePropagator& prop, dyn::AttitudeState& state, double t_end,
                                           const std::vector<double>& times) {
  std::vector<dyn::AttitudeState> seen;
  prop.advance(state, t_end, times, [&](const dyn::AttitudeState& s) { seen.push_back(s); });
  return seen;
}

// The n times t0 + k dt, k = 1..n.
inline std::vector<double> grid(double t0, double dt, int n) {
  std::vector<double> t;
  for (int k = 1; k <= n; ++k) t.push_back(t0 + k * dt);
  return t;
}

// a - b wrapped into (-pi, pi].
inline double angle_diff(double a, double b) { return std::remainder(a - b, 2.0 * M_PI); }

}  // namespace facetray::dyn_test
