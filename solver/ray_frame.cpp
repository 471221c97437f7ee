// The shared launch frame (solver/ray_frame.hpp).
#include "solver/ray_frame.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace facetray::rays {

void collect_hits(const RTCFilterFunctionNArguments* args) {
  auto* cc = reinterpret_cast<CollectContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const float u = RTCHitN_u(args->hit, args->N, i), v = RTCHitN_v(args->hit, args->N, i);
    const bool edge = std::min({u, v, 1.0f - u - v}) < kEdgeBarycentric;
    cc->hits[RTCRayN_id(args->ray, args->N, i)].h.push_back(
        {RTCRayN_tfar(args->ray, args->N, i), RTCHitN_primID(args->hit, args->N, i), edge});
    args->valid[i] = 0;  // rejected: traversal goes on to the far end of the ray
  }
}

void collect_first_layer(const RTCFilterFunctionNArguments* args) {
  auto* cc = reinterpret_cast<LayerContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned id = RTCRayN_id(args->ray, args->N, i);
    const float t = RTCRayN_tfar(args->ray, args->N, i);  // the candidate's distance while the filter runs
    // Accepted, with the far end one layer behind the nearest hit: only that layer's faces are still reported.
    RTCRayN_tfar(args->ray, args->N, i) =
        keep_first_layer(cc->hits[id], cc->nearest[id], cc->layer, t, RTCHitN_primID(args->hit, args->N, i),
                         RTCHitN_u(args->hit, args->N, i), RTCHitN_v(args->hit, args->N, i));
  }
}

uint64_t mix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

void launch_basis(const Eigen::Vector3d& dir, Eigen::Vector3d& u, Eigen::Vector3d& w) {
  const Eigen::Vector3d a = std::abs(dir.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  u = a.cross(dir).normalized();
  w = dir.cross(u);
}

Frame make_frame(const Scene& scene, const Eigen::Vector3d& dir, double pixel, uint64_t seed) {
  Frame f;
  f.dir = dir.normalized();
  launch_basis(f.dir, f.u, f.w);
  f.radius = scene.radius() * (1.0 + 1e-6) + 1e-9;
  f.origin0 = scene.centre() + f.dir * (2.0 * f.radius);
  f.tfar = 4.0 * f.radius;
  f.pixel = pixel;
  f.n = std::max(1, int(std::ceil(2.0 * f.radius / pixel)));
  f.tiles_x = (f.n + kTile - 1) / kTile;
  f.half = 0.5 * f.n * pixel;
  f.layer_t = layer_thickness(scene);
  uint64_t dbits[3];
  for (int i = 0; i < 3; ++i) std::memcpy(&dbits[i], &f.dir[i], sizeof(double));
  f.seed = mix(seed ^ mix(dbits[0] ^ mix(dbits[1] ^ mix(dbits[2]))));
  return f;
}

double layer_thickness(const Scene& scene) {
  return 1e-6 * (scene.radius() * (1.0 + 1e-6) + 1e-9 + scene.centre().norm());
}

bool outside_disc(const Frame& f, const Cell& c) {
  const double cx = std::clamp(0.0, c.x, c.x + c.size), cy = std::clamp(0.0, c.y, c.y + c.size);
  return cx * cx + cy * cy > f.radius * f.radius;
}

Eigen::Vector3d cell_origin(const Frame& f, const Cell& c, bool jitter) {
  const uint64_t h = mix(f.seed ^ c.key);
  const double jx = jitter ? unit_random(h) : 0.5, jy = jitter ? unit_random(mix(h)) : 0.5;
  return f.origin0 + (c.x + jx * c.size) * f.u + (c.y + jy * c.size) * f.w;
}

RTCIntersectContextFlags packet_flags(const Frame& f) {
  // Measured on Aquarius (bench_profile, first-hit): at R/16 incoherent traversal takes 0.78x the CPU time of
  // coherent, at R/32 the same, at R/128 1.5x. A packet spans 4 pixels: coarse pixels make it incoherent.
  return f.n <= kCoherentFromPixels ? RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT : RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
}

void set_ray(RTCRayHit16& rh, int l, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, float tfar) {
  rh.ray.org_x[l] = float(origin.x());
  rh.ray.org_y[l] = float(origin.y());
  rh.ray.org_z[l] = float(origin.z());
  rh.ray.dir_x[l] = float(-dir.x());
  rh.ray.dir_y[l] = float(-dir.y());
  rh.ray.dir_z[l] = float(-dir.z());
  rh.ray.tnear[l] = 0.0f;
  rh.ray.tfar[l] = tfar;
  rh.ray.time[l] = 0.0f;
  rh.ray.mask[l] = 0xFFFFFFFFu;
  rh.ray.id[l] = unsigned(l);
  rh.ray.flags[l] = 0;
  rh.hit.geomID[l] = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0][l] = RTC_INVALID_GEOMETRY_ID;
}

namespace {

// The 16 lanes of a packet from up to 16 cells: origins, rays along -dir to tfar, hit lists emptied.
void prepare_packet(const Frame& f, const Cell* cells, int count, bool jitter, RayHits* hits, Eigen::Vector3d* origin,
                    int* valid, RTCRayHit16& rh) {
  for (int l = 0; l < 16; ++l) {
    valid[l] = l < count ? -1 : 0;
    origin[l] = l < count ? cell_origin(f, cells[l], jitter) : f.origin0;
    set_ray(rh, l, origin[l], f.dir, float(f.tfar));
    hits[l].h.clear();
  }
}

}  // namespace

void cast_all_hits(RTCScene scene, const Frame& f, const Cell* cells, int count, bool jitter, RayHits* hits,
                   Eigen::Vector3d* origin) {
  alignas(64) int valid[16];
  alignas(64) RTCRayHit16 rh;
  prepare_packet(f, cells, count, jitter, hits, origin, valid, rh);
  CollectContext cc;
  rtcInitIntersectContext(&cc.ctx);
  cc.ctx.flags = packet_flags(f);
  cc.ctx.filter = collect_hits;
  cc.hits = hits;
  rtcIntersect16(valid, scene, &cc.ctx, &rh);
}

void cast_first_layer(RTCScene scene, const Frame& f, const Cell* cells, int count, bool jitter, RayHits* hits,
                      Eigen::Vector3d* origin) {
  alignas(64) int valid[16];
  alignas(64) RTCRayHit16 rh;
  prepare_packet(f, cells, count, jitter, hits, origin, valid, rh);
  LayerContext cc;
  for (int l = 0; l < 16; ++l) cc.nearest[l] = float(f.tfar);
  rtcInitIntersectContext(&cc.ctx);
  cc.ctx.flags = packet_flags(f);
  cc.ctx.filter = collect_first_layer;
  cc.hits = hits;
  cc.layer = float(f.layer_t) * 1.001f;  // a little over: float rounding never drops a face of the layer
  rtcIntersect16(valid, scene, &cc.ctx, &rh);
}

}  // namespace facetray::rays
