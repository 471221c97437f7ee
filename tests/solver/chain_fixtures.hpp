#pragma once
// Settings and sums the reflection and re-emission tests share (test_reflections.cpp, test_thermal.cpp).
#include "solver/solver.hpp"

namespace facetray::fixtures {

// The library defaults with light chains of `bounces` secondary rays and `diffuse_samples` Lambertian samples.
inline SolverSettings chains(int bounces, int diffuse_samples, SolverMethod method = SolverMethod::automatic) {
  SolverSettings s;
  s.bounces = bounces;
  s.diffuse_samples = diffuse_samples;
  s.method = method;
  return s;
}

// What the four energy fractions add up to: 1 by construction (docs/physics.md, "Energy bookkeeping").
inline double energy_sum(const EnergyBudget& e) {
  return e.retained + e.reflected_escaped + e.emitted_escaped + e.in_flight;
}

}  // namespace facetray::fixtures
