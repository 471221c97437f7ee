// Raw Embree over the solver's phase-1 ray grid, built by the solver's own solver/ray_frame.hpp.
#include "bench/ray_grid.hpp"

#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>

#include "solver/ray_frame.hpp"

namespace facetray::bench {
namespace {

// One tile of phase 1: the solver's own packets (rays::for_each_packet) and origins, traced and nothing more.
RawResult tile(RTCScene scene, const rays::Frame& f, bool jitter, RawMode mode, size_t t, const uint8_t* mask) {
  RawResult out;
  alignas(64) int valid[16];
  alignas(64) RTCRayHit16 rh;
  thread_local std::array<rays::RayHits, 16> hits;  // as the solver: hit lists keep their capacity
  std::array<Eigen::Vector3d, 16> origin;
  rays::for_each_packet(f, t, mask, [&](const rays::Cell* cells, const int*, int count) {
    out.rays += count;
    if (mode == RawMode::all_hits) {  // the solver's own packet caster: same rays, same filter, nothing after
      rays::cast_all_hits(scene, f, cells, count, jitter, hits.data(), origin.data());
      for (int l = 0; l < count; ++l) out.hits += hits[l].h.size();
      return;
    }
    for (int l = 0; l < 16; ++l) {
      valid[l] = l < count ? -1 : 0;
      rays::set_ray(rh, l, l < count ? rays::cell_origin(f, cells[l], jitter) : f.origin0, f.dir, float(f.tfar));
    }
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = rays::packet_flags(f);
    rtcIntersect16(valid, scene, &ctx, &rh);
    for (int l = 0; l < count; ++l) out.hits += rh.hit.geomID[l] != RTC_INVALID_GEOMETRY_ID;
  });
  return out;
}

}  // namespace

RawResult raw_pass(const Scene& scene, const Eigen::Vector3d& dir, double pixel, uint64_t seed, bool jitter,
                   RawMode mode, bool parallel, const Footprint* footprint) {
  // Solver::solve normalises, ray_pass normalises again: do the same for bit-identical origins.
  const rays::Frame f = rays::make_frame(scene, dir / dir.norm(), pixel, seed);
  std::vector<uint8_t> packets;
  if (footprint) footprint->mask(f, packets);
  const uint8_t* mask = footprint ? packets.data() : nullptr;
  const size_t tiles = size_t(f.tiles_x) * f.tiles_x;
  if (!parallel || tiles == 1) {
    RawResult r;
    for (size_t t = 0; t < tiles; ++t) {
      const RawResult o = tile(scene.get(), f, jitter, mode, t, mask);
      r.rays += o.rays;
      r.hits += o.hits;
    }
    return r;
  }
  std::atomic<uint64_t> rays{0}, hits{0};
  tbb::parallel_for(size_t(0), tiles, [&](size_t t) {
    const RawResult o = tile(scene.get(), f, jitter, mode, t, mask);
    rays.fetch_add(o.rays, std::memory_order_relaxed);
    hits.fetch_add(o.hits, std::memory_order_relaxed);
  });
  return {rays.load(), hits.load()};
}

}  // namespace facetray::bench
