#pragma once
// The launch frame every parallel-ray pass over one direction shares: the solver's ray pass, the picture in
// view.cpp and the raw-Embree benchmark. One construction, so the same direction gives the same pixels
// everywhere, and the benchmark's "same rays" are the solver's rays by construction, not by copying.
#include <embree3/rtcore.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "geometry/scene.hpp"

namespace facetray::rays {

constexpr int kTile = 16;     // pixels per tile side: the unit of parallel work and of the fixed reduction order

// A hit this close to a triangle edge (smallest barycentric coordinate) is on the edge: the neighbour across it
// may report the same crossing. Far above float round-off of Embree's u, v (~1e-7), far below any real interior.
constexpr float kEdgeBarycentric = 2e-6f;

struct HitRecord {
  float t;
  uint32_t prim;
  bool edge;  // within kEdgeBarycentric of an edge of its triangle
};

// Every hit along one ray, however deep the stack: a ray through a CAD assembly crosses 40 and more surfaces (MLI
// layers, internal parts, doubled shells), and a dropped hit is shadowed area counted as lit. The vector keeps
// its capacity between packets, so deep stacks allocate once per thread, not once per ray.
struct RayHits {
  std::vector<HitRecord> h;
};

// Embree hands the filter our context back: the first member must be the RTCIntersectContext.
struct CollectContext {
  RTCIntersectContext ctx;
  RayHits* hits;
};

// Context filter: records every hit and rejects it, so traversal goes on to the far end of the ray.
void collect_hits(const RTCFilterFunctionNArguments* args);

// For a first-hit pass: the hits of the first surface layer only. The filter keeps the nearest t seen and accepts
// each hit with tfar moved to that t + layer, which Embree 3 honours ("intersection filters may modify tfar",
// kernels/geometry/intersector_epilog.h), so traversal ends one layer behind the nearest surface, and every face
// of that layer (coincident faces: CAD duplicates) is reported whatever order the BVH visits them in.
struct LayerContext {
  RTCIntersectContext ctx;
  RayHits* hits;
  float layer;
  float nearest[16];
};
void collect_first_layer(const RTCFilterFunctionNArguments* args);

// The rule of every first-layer filter: a candidate at t within `layer` of the nearest seen is recorded (an edge
// hit when its smallest barycentric is under kEdgeBarycentric); returns the far end the ray keeps, nearest + layer.
inline float keep_first_layer(RayHits& hits, float& nearest, float layer, float t, uint32_t prim, float u, float v) {
  if (t <= nearest + layer) {
    hits.h.push_back({t, prim, std::min({u, v, 1.0f - u - v}) < kEdgeBarycentric});
    nearest = std::min(nearest, t);
  }
  return nearest + layer;
}

uint64_t mix(uint64_t x);                  // splitmix64 finaliser: decorrelates per-cell jitter seeds
inline double unit_random(uint64_t h) { return double(h >> 11) * (1.0 / 9007199254740992.0); }

// u, w complete dir to a right-handed orthonormal basis (u x w = dir), the launch plane's axes.
void launch_basis(const Eigen::Vector3d& dir, Eigen::Vector3d& u, Eigen::Vector3d& w);

struct Frame {
  Eigen::Vector3d dir, u, w, origin0;  // origin0: centre of the launch disc, 2R sunward of the scene centre
  double tfar = 0.0, half = 0.0, pixel = 0.0, radius = 0.0;
  double layer_t = 0.0;  // hits closer than this along a ray lie on one surface layer (coincident faces)
  int n = 0;          // pixels per side of the launch square
  int tiles_x = 0;    // tiles per side
  uint64_t seed = 0;  // per-direction jitter seed
};

Frame make_frame(const Scene& scene, const Eigen::Vector3d& dir, double pixel, uint64_t seed);

// Frame::layer_t of any frame of this scene: float t has ~2.4e-7 (R + |centre|) of round-off at the launch
// distance, so coincident faces land within 1e-6 (R + |centre|) of each other (also the secondary rays' layer).
double layer_thickness(const Scene& scene);

// Packets (4x4 pixels) per side of the frame's square: the unit of phase 1 and of the footprint mask.
inline int packets_per_side(const Frame& f) { return (f.n + 3) / 4; }

struct Cell {
  double x, y, size;   // lower-left corner in the launch plane, and side length (m)
  uint64_t key;        // pixel index and quadtree path: seeds the jitter
  bool leaf = false;   // its sample is kept as the estimate; otherwise it only decides whether to split
};

inline Cell pixel_cell(const Frame& f, int i, int j) {
  return Cell{-f.half + i * f.pixel, -f.half + j * f.pixel, f.pixel, (uint64_t(j) * f.n + i) << 20};
}

// A pixel whose square lies wholly outside the disc cannot hit the model.
bool outside_disc(const Frame& f, const Cell& c);

// Ray origin inside a cell: jittered from the cell's key, or its centre.
Eigen::Vector3d cell_origin(const Frame& f, const Cell& c, bool jitter);

// Grids of at most this many pixels per side trace their packets as incoherent rays (Embree's context flag).
constexpr int kCoherentFromPixels = 48;
RTCIntersectContextFlags packet_flags(const Frame& f);

// Lane l of a packet: a ray from origin along -dir up to tfar (inactive lanes still get sane values).
void set_ray(RTCRayHit16& rh, int l, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, float tfar);

// Casts up to 16 cells as one coherent packet with every hit collected: hits[l] is cleared and filled, and
// origin[l] gets lane l's ray origin (jittered from the cell's key, or its centre).
void cast_all_hits(RTCScene scene, const Frame& f, const Cell* cells, int count, bool jitter, RayHits* hits,
                   Eigen::Vector3d* origin);

// As cast_all_hits, but each ray stops one layer behind its first hit: hits[l] holds that first layer (and
// possibly nearer-first candidates met earlier, which the caller drops by t).
void cast_first_layer(RTCScene scene, const Frame& f, const Cell* cells, int count, bool jitter, RayHits* hits,
                      Eigen::Vector3d* origin);

// Phase-1 packets of one tile: 4x4 pixels each, those outside the disc left out, and those whose byte in `mask`
// (Footprint::mask, one per packet; nullptr = none) is 0. fn(cells, idx, count) with idx the pixel index j*n+i
// of each cell.
template <class Fn>
void for_each_packet(const Frame& f, size_t tile, const uint8_t* mask, Fn&& fn) {
  const int n = f.n, ti = int(tile % size_t(f.tiles_x)) * kTile, tj = int(tile / size_t(f.tiles_x)) * kTile;
  Cell cells[16];
  int idx[16];
  for (int bj = tj; bj < std::min(n, tj + kTile); bj += 4)
    for (int bi = ti; bi < std::min(n, ti + kTile); bi += 4) {
      if (mask && !mask[size_t(bj / 4) * size_t(packets_per_side(f)) + size_t(bi / 4)]) continue;
      int count = 0;
      for (int j = bj; j < std::min(n, bj + 4); ++j)
        for (int i = bi; i < std::min(n, bi + 4); ++i) {
          const Cell c = pixel_cell(f, i, j);
          if (outside_disc(f, c)) continue;
          cells[count] = c;
          idx[count++] = j * n + i;
        }
      if (count > 0) fn(cells, idx, count);
    }
}

}  // namespace facetray::rays
