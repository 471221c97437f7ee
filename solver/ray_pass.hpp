#pragma once
// The pixel-array ray pass for one direction: parallel rays along -dir over the model's projected disc (only where
// its footprint may be), with stratified jitter and adaptive refinement where the pattern of what the rays meet
// changes. Two kinds (docs/solver.md, "Two ray methods"): the shadow correction (what the exact unshadowed sum
// over-counts: every exposed side behind the first surface) or the first-hit integral of the facet laws over the
// lit surface itself. Either comes with an error estimate.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "geometry/geometry.hpp"
#include "geometry/scene.hpp"
#include "solver/facet_laws.hpp"
#include "solver/solver.hpp"

namespace facetray {

enum class RayMethod : uint8_t {
  shadow_correction,  // all hits along each ray; sum = what to subtract from the exact unshadowed sum
  first_hit,          // each ray stops one surface layer behind its first hit; sum = the lit surface's laws
};

class Footprint;
class LightChains;
struct RateLayout;

struct RayPassResult {
  std::vector<double> sum;     // Accumulator layout; what it means depends on RayMethod
  uint64_t rays = 0;            // primary rays
  uint64_t secondary_rays = 0;  // reflected and emitted rays followed on (RayPassInput::chains)
  uint32_t deepest_stack = 0;  // most hits one ray collected: the whole stack (shadow_correction, every hit is
                               // kept) or its first layer (first_hit)
  double var_srp_force = 0, var_srp_torque = 0, var_drag_force = 0, var_drag_torque = 0;  // error variances
};

struct RayPassInput {
  const Scene* scene = nullptr;
  const physics::DragEnvironment* env = nullptr;
  const Footprint* footprint = nullptr;  // packets it rules out are not cast (they cannot hit); nullptr = all
  const LightChains* chains = nullptr;   // first_hit: reflections and re-emission followed on; nullptr = none
  bool thermal = false;                  // some material re-emits: side_emission is looked up per lit side
  RayMethod method = RayMethod::shadow_correction;
  Eigen::Vector3d dir;
  double pixel = 0.0;
  int max_depth = 0;
  bool jitter = true;
  bool basis = false;
  bool parallel = true;
  uint64_t seed = 0;
  // Rate derivatives or body-rate drag at every hit that takes drag (solver/drag_rate.hpp); nullptr = neither,
  // and no extra work per hit.
  const RateLayout* rate = nullptr;
};

RayPassResult ray_pass(const RayPassInput& in);

// Bytes of per-direction pixel arrays a pass with this pixel needs (k accumulator values per pixel), so callers
// can keep a pixel search inside a memory budget.
size_t ray_pass_bytes(double radius, double pixel, int k);

// Worst-case bytes per pixel behind ray_pass_bytes: sig 8 + slot 4 + cast 1 + a footprint byte per 16 pixels,
// plus k doubles of values.
constexpr double ray_pass_bytes_per_pixel(int k) { return 13.0 + 1.0 / 16.0 + 8.0 * k; }

}  // namespace facetray
