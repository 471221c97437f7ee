// Secondary rays (solver/light_chains.hpp): one ray per specular reflection, cosine-weighted samples per
// Lambertian part, each landing applying the facet law there and leaving again until `bounces` rays deep.
#include "solver/light_chains.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "solver/exposed_sides.hpp"
#include "solver/facet_laws.hpp"
#include "solver/ray_frame.hpp"

namespace facetray {

// A surface a chain has reached: where, which side (normal n toward where the light came from), what the light
// was doing (travelling along d_in with `power` per unit primary projected area), how deep.
struct LightChains::Hop {
  Eigen::Vector3d x, n, d_in;
  double power = 1.0;
  int depth = 0;
  const Material* mat = nullptr;
  Emission emission;
  double cell_area = 0.0;  // of the primary ray's cell: what the sample variance is stored times
};

namespace {

// The first surface layer along one ray, the facet side it shows by the pass's rules (solver/ray_pass.cpp): the
// exposed side facing the ray of the lowest triangle index among coincident faces.
struct Landing {
  enum Kind { escaped, lit, blocked } kind = escaped;
  uint32_t prim = 0;
  bool front = true;
  double t = 0.0;
};

// The first-layer filter of the primary pass (rays::collect_first_layer), less the surface the ray leaves: a hit
// less than one layer above that surface's plane (height t (d . n0)) that is coplanar with it (the face itself,
// its neighbours, coincident twins) or seen from behind (a convex neighbour, reached only by the float error of
// the start). A wall standing on the surface is still met however close to its foot. A start offset instead would
// have to exceed the float error of the hit point, and CAD meshes carry real gaps smaller than that (Aquarius:
// strips 35 um over its deck), and walls that rays would slip into at their foot.
struct LeavingContext {
  RTCIntersectContext ctx;
  rays::RayHits* hits;
  const Geometry* g;
  Eigen::Vector3d n0, d;
  float layer;    // along the ray: hits within it of the nearest lie on one surface layer
  float rise;     // d . n0 > 0: height gained per unit t above the plane left
  float nearest;
};

void collect_leaving(const RTCFilterFunctionNArguments* args) {
  auto* cc = reinterpret_cast<LeavingContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const float t = RTCRayN_tfar(args->ray, args->N, i);
    const uint32_t prim = RTCHitN_primID(args->hit, args->N, i);
    if (t * cc->rise < cc->layer) {
      const Eigen::Vector3d n = cc->g->normal(prim);
      if (n.dot(cc->d) > 0.0 || std::abs(n.dot(cc->n0)) > 1.0 - 1e-9) {
        args->valid[i] = 0;  // the surface being left: traversal goes on
        continue;
      }
    }
    RTCRayN_tfar(args->ray, args->N, i) = rays::keep_first_layer(
        *cc->hits, cc->nearest, cc->layer, t, prim, RTCHitN_u(args->hit, args->N, i), RTCHitN_v(args->hit, args->N, i));
  }
}

Landing first_surface(const Scene& scene, const Eigen::Vector3d& o, const Eigen::Vector3d& n0,
                      const Eigen::Vector3d& d, float tfar, float layer) {
  thread_local rays::RayHits hits;
  hits.h.clear();
  alignas(16) RTCRayHit rh;
  rh.ray.org_x = float(o.x());
  rh.ray.org_y = float(o.y());
  rh.ray.org_z = float(o.z());
  rh.ray.dir_x = float(d.x());
  rh.ray.dir_y = float(d.y());
  rh.ray.dir_z = float(d.z());
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = tfar;
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  LeavingContext cc;
  rtcInitIntersectContext(&cc.ctx);
  cc.ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  cc.ctx.filter = collect_leaving;
  cc.hits = &hits;
  cc.g = &scene.geometry();
  cc.n0 = n0;
  cc.d = d;
  cc.layer = layer * 1.001f;
  cc.rise = float(std::max(d.dot(n0), 1e-9));
  cc.nearest = tfar;
  rtcIntersect1(scene.get(), &cc.ctx, &rh);
  Landing out;
  if (hits.h.empty()) return out;
  float nearest = hits.h[0].t;
  for (const auto& x : hits.h) nearest = std::min(nearest, x.t);
  const Geometry& g = scene.geometry();
  bool found = false;
  for (const auto& x : hits.h) {
    if (!(double(x.t) - double(nearest) < double(layer))) continue;
    if (found && x.prim >= out.prim) continue;
    const double cd = g.normal(x.prim).dot(d);
    const bool front = cd < 0.0;  // the ray runs against the normal: it meets the front side
    if (cd == 0.0 || !(front ? front_exposed(g, x.prim) : back_exposed(g, x.prim))) continue;
    out = {Landing::lit, x.prim, front, double(x.t)};
    found = true;
  }
  if (!found) out = {Landing::blocked, 0, true, double(nearest)};
  return out;
}

uint64_t surface_signature(const Geometry& g, uint32_t prim, const Eigen::Vector3d& n) {
  return (uint64_t(g.component(prim)) << 40) ^ (uint64_t(g.front_material[prim]) << 24) ^ cube_map_bin(n, 8);
}

}  // namespace

LightChains::LightChains(const Scene& scene, ChainSettings settings) : scene_(scene), settings_(settings) {
  layer_ = rays::layer_thickness(scene);
  tfar_ = float(4.0 * (scene.radius() * (1.0 + 1e-6) + 1e-9));  // as rays::make_frame: the whole scene
}

uint64_t LightChains::trace(const Eigen::Vector3d& x, const Eigen::Vector3d& n, const Material& mat, Emission e,
                            const Eigen::Vector3d& S, uint64_t seed, double cell_area, double* vals,
                            uint64_t& rays) const {
  Hop h;
  h.x = x;
  h.n = n;
  h.d_in = -S;
  h.mat = &mat;
  h.emission = e;
  h.cell_area = cell_area;
  uint64_t sig = 0x5ec0dULL;
  Sink out{vals};
  leave(h, seed, out, &sig);
  rays += out.rays;
  return sig | 1;
}

void LightChains::leave(const Hop& hop, uint64_t seed, Sink& out, uint64_t* specular_sig) const {
  double* vals = out.vals;
  if (hop.depth >= settings_.bounces) return;  // what leaves this surface stays in flight
  const Material& m = *hop.mat;
  const double absorbed = (1.0 - m.specular - m.diffuse) * hop.power;
  const double specular = m.specular * hop.power;
  if (specular > 0.0) {
    vals[Accumulator::kInFlight] -= specular;
    arrive(hop.x, hop.n, physics::specular_direction(hop.d_in, hop.n), specular, 0.0, hop.depth + 1,
           rays::mix(seed ^ 0x1), out, specular_sig);
  } else if (specular_sig) {
    *specular_sig = rays::mix(*specular_sig ^ 0xab5);
  }
  if (settings_.diffuse_samples == 0) return;  // the Lambertian light stays in flight
  lambertian(hop, false, m.diffuse * hop.power, absorbed * hop.emission.own, rays::mix(seed ^ 0x2), out);
  if (hop.emission.other > 0.0) lambertian(hop, true, 0.0, absorbed * hop.emission.other, rays::mix(seed ^ 0x3), out);
}

void LightChains::arrive(const Eigen::Vector3d& origin, const Eigen::Vector3d& n0, const Eigen::Vector3d& d,
                         double reflected, double emitted,
                         int depth, uint64_t seed, Sink& out, uint64_t* specular_sig) const {
  const Geometry& g = scene_.geometry();
  double* vals = out.vals;
  const Landing l = first_surface(scene_, origin, n0, d, tfar_, float(layer_));
  ++out.rays;
  const double power = reflected + emitted;
  if (l.kind == Landing::escaped) {
    vals[Accumulator::kReflectedEscaped] += reflected;
    vals[Accumulator::kEmittedEscaped] += emitted;
    if (specular_sig) *specular_sig = rays::mix(*specular_sig ^ 0xe5ca9e);
    return;
  }
  const Eigen::Vector3d x = origin + l.t * d;
  const Eigen::Vector3d arm = x - g.spec.reference_point;
  if (l.kind == Landing::blocked) {
    // The inside of a closed component (reached only through a gap in the mesh): it takes all the momentum.
    add_wrench(vals, Accumulator::kSrpF, arm, power * d, 1.0);
    vals[Accumulator::kRetained] += power;
    if (specular_sig) *specular_sig = rays::mix(*specular_sig ^ 0xb10c);
    return;
  }
  Hop h;
  h.x = x;
  h.n = l.front ? g.normal(l.prim) : Eigen::Vector3d(-g.normal(l.prim));
  h.d_in = d;
  h.power = power;
  h.depth = depth;
  h.mat = &g.spec.materials[l.front ? g.front_material[l.prim] : g.back_material(l.prim)];
  h.emission = side_emission(g, l.prim, l.front);
  const double c = -h.n.dot(d);
  add_light(vals, -d, h.n, c, power, arm, *h.mat, h.emission, 1.0);
  if (specular_sig) *specular_sig = rays::mix(*specular_sig ^ surface_signature(g, l.prim, h.n));
  leave(h, seed, out, specular_sig);
}

void LightChains::lambertian(const Hop& hop, bool back, double reflected, double emitted, uint64_t seed,
                             Sink& out) const {
  double* vals = out.vals;
  if (!(reflected + emitted > 0.0)) return;
  const Eigen::Vector3d n = back ? Eigen::Vector3d(-hop.n) : hop.n;
  Eigen::Vector3d u, w;
  rays::launch_basis(n, u, w);
  // Stratified at the primary hit (a Cranley-Patterson-rotated lattice: cos^2 strata x golden-ratio azimuths);
  // one sample per later hit keeps a chain's cost linear in its depth.
  const int count = hop.depth == 0 ? settings_.diffuse_samples : 1;
  const double shift = rays::unit_random(rays::mix(seed));
  vals[Accumulator::kInFlight] -= reflected + emitted;
  constexpr int kTracked[7] = {Accumulator::kSrpF,     Accumulator::kSrpF + 1, Accumulator::kSrpF + 2,
                               Accumulator::kSrpT,     Accumulator::kSrpT + 1, Accumulator::kSrpT + 2,
                               Accumulator::kRetained};
  double sum[7] = {}, sq_force = 0.0, sq_torque = 0.0, sq_retained = 0.0;
  for (int j = 0; j < count; ++j) {
    const uint64_t sj = rays::mix(seed ^ (uint64_t(j + 1) << 32));
    const double u1 = (j + rays::unit_random(sj)) / count;
    const double u2 = std::fmod((j + 0.5) * 0.6180339887498949 + shift, 1.0);
    const double sin_t = std::sqrt(u1), cos_t = std::sqrt(std::max(0.0, 1.0 - u1));
    const double phi = 2.0 * std::numbers::pi * u2;
    const Eigen::Vector3d d = cos_t * n + sin_t * (std::cos(phi) * u + std::sin(phi) * w);
    double before[7];
    for (int q = 0; q < 7; ++q) before[q] = vals[kTracked[q]];
    arrive(hop.x, n, d, reflected / count, emitted / count, hop.depth + 1, rays::mix(sj), out, nullptr);
    double delta[7];
    for (int q = 0; q < 7; ++q) {
      delta[q] = vals[kTracked[q]] - before[q];
      sum[q] += delta[q];
    }
    sq_force += delta[0] * delta[0] + delta[1] * delta[1] + delta[2] * delta[2];
    sq_torque += delta[3] * delta[3] + delta[4] * delta[4] + delta[5] * delta[5];
    sq_retained += delta[6] * delta[6];
  }
  if (count < 2) return;
  // The samples' total is an M-sample mean of y_j = M delta_j: Var = M / (M - 1) sum |delta_j - mean delta|^2.
  const double M = count, scale = M / (M - 1.0) * hop.cell_area;
  auto var = [&](double sq, int from, int n_) {
    double s2 = 0.0;
    for (int q = from; q < from + n_; ++q) s2 += sum[q] * sum[q];
    return std::max(0.0, sq - s2 / M) * scale;
  };
  vals[Accumulator::kVarSrpF] += var(sq_force, 0, 3);
  vals[Accumulator::kVarSrpT] += var(sq_torque, 3, 3);
  vals[Accumulator::kVarRetained] += var(sq_retained, 6, 1);
}

}  // namespace facetray
