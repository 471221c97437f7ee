#pragma once
// The pixel-array ray pass for one direction: parallel rays along -dir over the model's projected disc, with
// stratified jitter and adaptive refinement where the shadow pattern changes. It returns the shadow correction
// (what the exact unshadowed sum over-counts) and an error estimate.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "geometry/geometry.hpp"
#include "geometry/scene.hpp"
#include "solver/facet_laws.hpp"
#include "solver/solver.hpp"

namespace facetray {

struct RayPassResult {
  std::vector<double> correction;  // Accumulator layout: to be subtracted from the unshadowed sum
  uint64_t rays = 0;
  uint32_t deepest_stack = 0;      // most hits one ray collected (every hit is kept, however many)
  double var_srp_force = 0, var_srp_torque = 0, var_drag_force = 0, var_drag_torque = 0;  // error variances
};

struct RayPassInput {
  const Scene* scene = nullptr;
  const physics::DragEnvironment* env = nullptr;
  Eigen::Vector3d dir;
  double pixel = 0.0;
  int max_depth = 0;
  bool jitter = true;
  bool basis = false;
  bool parallel = true;
  uint64_t seed = 0;
};

RayPassResult ray_pass(const RayPassInput& in);

// Bytes of per-direction pixel arrays a pass with this pixel needs (k accumulator values per pixel), so callers
// can keep a pixel search inside a memory budget.
size_t ray_pass_bytes(double radius, double pixel, int k);

// Worst-case bytes per pixel behind ray_pass_bytes: sig 8 + slot 4 + cast 1, plus k doubles of values.
constexpr double ray_pass_bytes_per_pixel(int k) { return 13.0 + 8.0 * k; }

}  // namespace facetray
