#pragma once
// Raw Embree over the solver's own ray grid: the speed limit the solver is measured against.
//
// It uses the solver's own frame and phase-1 grid (solver/ray_frame.hpp: launch disc, pixel count, jittered
// origins, 16x16-pixel tiles, 4x4-pixel rtcIntersect16 packets, pixels outside the disc skipped, and with a
// footprint the packets it rules out); bench_rays still checks that it casts exactly as many rays as the solver's
// uniform first-hit pass (max_depth 0).
#include <Eigen/Core>
#include <cstdint>

#include "geometry/scene.hpp"
#include "solver/footprint.hpp"

namespace facetray::bench {

enum class RawMode {
  first_hit,  // plain rtcIntersect16: nearest hit only, no filter
  all_hits,   // the solver's context filter: record every hit (t, primID) and reject it; nothing else
};

struct RawResult {
  uint64_t rays = 0;
  uint64_t hits = 0;  // rays that hit anything (first_hit) or hits recorded (all_hits)
};

// One direction's phase-1 grid; pixel and seed as in RayPassInput. parallel = TBB over the tiles, as the solver.
// footprint: cast only the packets its mask keeps, as the solver does (nullptr: the whole disc).
RawResult raw_pass(const Scene& scene, const Eigen::Vector3d& dir, double pixel, uint64_t seed, bool jitter,
                   RawMode mode, bool parallel, const Footprint* footprint = nullptr);

}  // namespace facetray::bench
