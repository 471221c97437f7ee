#include "bench/reference/first_hit_array.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace facetray::reference {
namespace {

constexpr int kTile = 16;        // pixels per tile side; 4x4 packets of 4x4 rays
constexpr int kLeeBlock = 4096;  // triangles per block of the Sentman lee sum
constexpr uint64_t kMaxRays = uint64_t(1) << 31;

// splitmix64 (Steele, Lea & Flood 2014): a decorrelated per-pixel jitter from the pixel's indices and a seed.
uint64_t splitmix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

struct Acc {
  double silhouette = 0, lit = 0, unexposed = 0;
  Eigen::Vector3d srp_f = Eigen::Vector3d::Zero(), srp_t = Eigen::Vector3d::Zero();
  Eigen::Vector3d drag_f = Eigen::Vector3d::Zero(), drag_t = Eigen::Vector3d::Zero();
  uint64_t rays = 0;
  // Mirror-ray landings by depth (index k - 1), kept apart so that srp_f stays the classic sum bit for bit.
  std::array<Eigen::Vector3d, FirstHitArray::kMaxSpecularBounces> bounce_f, bounce_t;
  double escaped = 0, bounce_unexposed = 0, in_flight = 0;
  uint64_t bounce_rays = 0;
  Acc() {
    for (auto& x : bounce_f) x.setZero();
    for (auto& x : bounce_t) x.setZero();
  }
  void add(const Acc& o) {
    silhouette += o.silhouette, lit += o.lit, unexposed += o.unexposed;
    srp_f += o.srp_f, srp_t += o.srp_t, drag_f += o.drag_f, drag_t += o.drag_t;
    rays += o.rays;
    for (size_t k = 0; k < bounce_f.size(); ++k) bounce_f[k] += o.bounce_f[k], bounce_t[k] += o.bounce_t[k];
    escaped += o.escaped, bounce_unexposed += o.bounce_unexposed, in_flight += o.in_flight;
    bounce_rays += o.bounce_rays;
  }
};

void check_device(RTCDevice device, const char* what) {
  const RTCError e = rtcGetDeviceError(device);
  if (e != RTC_ERROR_NONE)
    throw std::runtime_error(std::string("Embree error ") + std::to_string(int(e)) + " in " + what);
}

// Sentman (1961) flat-plate force per unit facet area and unit q, c_tau t - c_p n, with V_r/V from Moe et al. (2004);
// valid for any c in [-1, 1], so the same function serves the lee side.
Eigen::Vector3d sentman_force(const Eigen::Vector3d& n, double c, const Eigen::Vector3d& dir, double s, double vr) {
  const double sc = s * c, ex = std::exp(-sc * sc), er = 1.0 + std::erf(sc), rpi = std::sqrt(M_PI);
  const double cp = (c * c + 1.0 / (2 * s * s)) * er + c / (rpi * s) * ex + 0.5 * vr * (rpi * c * er + ex / s);
  const double ct = std::sqrt(std::max(0.0, 1.0 - c * c)) * (c * er + ex / (rpi * s));
  Eigen::Vector3d t = -dir + c * n;  // tangential part of the flow direction -dir
  const double tn = t.norm();
  t = tn < 1e-12 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(t / tn);
  return ct * t - cp * n;
}

// Re-emission speed ratio V_r/V = sqrt(2/3 (1 + alpha (T_w/T_i - 1))), T_i = 2/3 s^2 T_inf (Moe et al. 2004).
double vr_over_v(const Material& m, const DragStream& d) {
  const double ti = 2.0 / 3.0 * d.speed_ratio * d.speed_ratio * d.temperature;
  return std::sqrt(2.0 / 3.0 * std::max(0.0, 1.0 + m.accommodation * (m.wall_temperature / ti - 1.0)));
}

// Runs body(i) for i in [0, n); the caller sums per-i results in index order, so the result is thread-count-free.
template <class F>
void for_each_index(int n, bool parallel, const F& body) {
  if (!parallel) {
    for (int i = 0; i < n; ++i) body(i);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 1), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i < r.end(); ++i) body(i);
  });
}

}  // namespace

FirstHitArray::FirstHitArray(const Geometry& g) : materials_(g.spec.materials), reference_(g.spec.reference_point) {
  if (g.triangles.empty() || g.vertices.empty()) throw std::invalid_argument("FirstHitArray: empty geometry");
  if (g.front_material.size() != g.size() || g.two_sided.size() != g.size() || g.components.empty() ||
      g.component_first.size() != g.components.size() || g.component_back.size() != g.components.size())
    throw std::invalid_argument("FirstHitArray: per-triangle or per-component arrays do not match the geometry");
  Eigen::AlignedBox3d box;
  for (const auto& v : g.vertices) box.extend(v);
  centre_ = box.center();
  for (const auto& v : g.vertices) radius_ = std::max(radius_, (v - centre_).norm());
  radius_ *= 1.0 + 1e-6;  // float vertices in Embree may sit a hair outside the double sphere

  tri_.resize(g.size());
  for (size_t i = 0; i < g.size(); ++i) {
    const auto& t = g.triangles[i];
    if (t[0] >= g.vertices.size() || t[1] >= g.vertices.size() || t[2] >= g.vertices.size())
      throw std::invalid_argument("FirstHitArray: vertex index out of range");
    const Eigen::Vector3d &a = g.vertices[t[0]], &b = g.vertices[t[1]], &c = g.vertices[t[2]];
    const Eigen::Vector3d x = (b - a).cross(c - a);
    Side& s = tri_[i];
    s.area = 0.5 * x.norm();
    s.normal = s.area > 0 ? Eigen::Vector3d(x.normalized()) : Eigen::Vector3d::Zero();
    s.centroid = (a + b + c) / 3.0;
    s.front = g.front_material[i], s.back = g.back_material(i);
    s.two_sided = g.two_sided[i] != 0;
    if (s.front >= materials_.size() || s.back >= materials_.size())
      throw std::invalid_argument("FirstHitArray: material index out of range");
  }

  device_ = rtcNewDevice(nullptr);
  if (!device_) throw std::runtime_error("Embree: rtcNewDevice failed");
  scene_ = rtcNewScene(device_);
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);  // rays along shared edges must not slip through
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                         3 * sizeof(float), g.vertices.size()));
  auto* ib = static_cast<uint32_t*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), g.size()));
  check_device(device_, "buffer allocation");
  for (size_t i = 0; i < g.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) vb[3 * i + k] = float(g.vertices[i][k]);
  for (size_t i = 0; i < g.size(); ++i)
    for (int k = 0; k < 3; ++k) ib[3 * i + k] = g.triangles[i][k];
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene_, geom);  // geomID 0, primID = triangle index
  rtcReleaseGeometry(geom);
  rtcCommitScene(scene_);
  check_device(device_, "BVH build");
}

FirstHitArray::~FirstHitArray() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

FirstHitArray::FirstHitArray(FirstHitArray&& o) noexcept
    : device_(std::exchange(o.device_, nullptr)),
      scene_(std::exchange(o.scene_, nullptr)),
      tri_(std::move(o.tri_)),
      materials_(std::move(o.materials_)),
      reference_(o.reference_),
      centre_(o.centre_),
      radius_(o.radius_) {}

FirstHitArray& FirstHitArray::operator=(FirstHitArray&& o) noexcept {
  std::swap(device_, o.device_), std::swap(scene_, o.scene_);
  std::swap(tri_, o.tri_), std::swap(materials_, o.materials_);
  std::swap(reference_, o.reference_), std::swap(centre_, o.centre_), std::swap(radius_, o.radius_);
  return *this;
}

FirstHitResult FirstHitArray::trace(const Eigen::Vector3d& dir_in, double pixel, const DragStream& drag,
                                    bool parallel, uint64_t jitter_seed, int specular_bounces) const {
  if (!dir_in.allFinite() || dir_in.norm() == 0) throw std::invalid_argument("trace: dir must be finite and non-zero");
  if (!std::isfinite(pixel) || !(pixel > 0)) throw std::invalid_argument("trace: pixel must be finite and > 0");
  const bool sentman = drag.law == DragLaw::sentman;
  if (sentman && !(std::isfinite(drag.speed_ratio) && drag.speed_ratio > 0 && std::isfinite(drag.temperature) &&
                   drag.temperature > 0))
    throw std::invalid_argument("trace: Sentman needs a finite speed_ratio > 0 and temperature > 0");
  if (specular_bounces < 0 || specular_bounces > kMaxSpecularBounces)
    throw std::invalid_argument("trace: specular_bounces must be 0 to " + std::to_string(kMaxSpecularBounces));
  if (!scene_) throw std::logic_error("trace: moved-from FirstHitArray");
  const double half = radius_ / pixel;
  if (!(half <= 1e6)) throw std::invalid_argument("trace: pixel too small (more than 2^31 rays)");
  const auto start = std::chrono::steady_clock::now();

  const Eigen::Vector3d d = dir_in.normalized();
  // Image-plane axes: an axis-aligned dir gives axis-aligned pixels, so box edges can fall on pixel edges.
  const Eigen::Vector3d helper = std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = (helper - helper.dot(d) * d).normalized(), v = d.cross(u);
  const Eigen::Vector3d base = centre_ + 2.0 * radius_ * d;

  // Pixel i covers [(i-M) p, (i-M+1) p]; M is a multiple of kTile/2 so that the grid is whole tiles.
  const int64_t m = (int64_t(std::ceil(half)) + kTile / 2 - 1) / (kTile / 2) * (kTile / 2);
  const int width = int(2 * m);
  // Per row, the columns whose pixel square touches the disc: |x| <= w with w the half chord at the row's nearest y.
  std::vector<int> lo(width), hi(width);
  uint64_t total = 0;
  for (int j = 0; j < width; ++j) {
    const double y0 = double(j - m) * pixel, y1 = y0 + pixel;
    const double dy = std::max({0.0, y0, -y1});
    lo[j] = 0, hi[j] = -1;
    if (dy > radius_) continue;
    const int64_t k = int64_t(std::floor(std::sqrt(radius_ * radius_ - dy * dy) / pixel));
    lo[j] = int(std::max<int64_t>(0, m - 1 - k)), hi[j] = int(std::min<int64_t>(width - 1, m + k));
    total += uint64_t(hi[j] - lo[j] + 1);
  }
  if (total > kMaxRays) throw std::invalid_argument("trace: pixel too small (more than 2^31 rays)");

  std::vector<double> vr(materials_.size(), 0.0);
  if (sentman)
    for (size_t i = 0; i < materials_.size(); ++i) vr[i] = vr_over_v(materials_[i], drag);
  const double a = pixel * pixel;
  // Mirror rays start this far off their surface, between two failures measured on Aquarius (R + |centre| =
  // 9.9 m): at 3e-7 float rounding of the hit point lets rays hit their own surface; at 1e-5 (0.1 mm) they start
  // beyond thin layers above lit faces there and skip them. 1e-6 to 4e-6 agree to the pixel error.
  const double lift = 2e-6 * (radius_ + centre_.norm());

  // Follows the mirror ray of a lit side (unit normal n toward the light) at x lit by light travelling along din
  // with `power` (m^2 per unit P), for up to specular_bounces landings.
  auto reflect = [&](Acc& acc, RTCIntersectContext& ctx, Eigen::Vector3d x, Eigen::Vector3d n, Eigen::Vector3d din,
                     double power) {
    for (int k = 0; k < specular_bounces && power > 0; ++k) {
      const Eigen::Vector3d r = din - 2.0 * din.dot(n) * n;
      const Eigen::Vector3d o = x + lift * n;
      alignas(16) RTCRayHit rh;
      rh.ray.org_x = float(o.x()), rh.ray.org_y = float(o.y()), rh.ray.org_z = float(o.z());
      rh.ray.dir_x = float(r.x()), rh.ray.dir_y = float(r.y()), rh.ray.dir_z = float(r.z());
      rh.ray.tnear = 0.0f, rh.ray.tfar = std::numeric_limits<float>::infinity();
      rh.ray.time = 0.0f, rh.ray.mask = 0xFFFFFFFFu, rh.ray.id = 0, rh.ray.flags = 0;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID, rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(scene_, &ctx, &rh);
      ++acc.bounce_rays;
      if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
        acc.escaped += power;
        return;
      }
      const Side& f = tri_[rh.hit.primID];
      const double c0 = -f.normal.dot(r);  // as for a primary: the side whose normal faces where the light came from
      const bool front = c0 > 0;
      if (!front && !f.two_sided) {
        acc.bounce_unexposed += power;
        return;
      }
      n = front ? f.normal : Eigen::Vector3d(-f.normal);
      const double c = front ? c0 : -c0;
      const Material& mat = materials_[front ? f.front : f.back];
      x = o + double(rh.ray.tfar) * r;
      const Eigen::Vector3d fs =
          -power * ((1.0 - mat.specular) * (-r) + (2.0 * mat.specular * c + 2.0 / 3.0 * mat.diffuse) * n);
      acc.bounce_f[k] += fs, acc.bounce_t[k] += (x - reference_).cross(fs);
      power *= mat.specular;
      din = r;
    }
    acc.in_flight += power;
  };

  // Adds one first hit of weight a (projected area) to acc.
  auto shade = [&](Acc& acc, RTCIntersectContext& ctx1, uint32_t prim, const Eigen::Vector3d& hit) {
    const Side& f = tri_[prim];
    const double c0 = f.normal.dot(d);
    const bool front = c0 > 0;  // the ray travels along -d, so it meets the side whose normal faces d
    acc.silhouette += a;
    if (!front && !f.two_sided) {
      acc.unexposed += a;
      return;
    }
    acc.lit += a;
    const Eigen::Vector3d n = front ? f.normal : Eigen::Vector3d(-f.normal);
    const double c = front ? c0 : -c0;
    const uint16_t mid = front ? f.front : f.back;
    const Material& mat = materials_[mid];
    const Eigen::Vector3d arm = hit - reference_;
    // Classic facet law on projected area a (Wertz 1978; Montenbruck & Gill 2000, eq. 3.76).
    const Eigen::Vector3d fs = -a * ((1.0 - mat.specular) * d + (2.0 * mat.specular * c + 2.0 / 3.0 * mat.diffuse) * n);
    acc.srp_f += fs, acc.srp_t += arm.cross(fs);
    if (specular_bounces > 0 && mat.specular > 0) reflect(acc, ctx1, hit, n, -d, a * mat.specular);
    Eigen::Vector3d fd = Eigen::Vector3d::Zero();
    switch (drag.law) {
      case DragLaw::flat_plate: fd = -mat.drag_cd * a * d; break;
      case DragLaw::newton: fd = -2.0 * c * a * n; break;  // c_p = 2 c^2 on the facet area a / c
      case DragLaw::sentman:
        if (c > 0) fd = (a / c) * sentman_force(n, c, d, drag.speed_ratio, vr[mid]);  // c <= 0: in the lee sum
        break;
    }
    acc.drag_f += fd, acc.drag_t += arm.cross(fd);
  };

  const int tiles = width / kTile;
  std::vector<Acc> rows(tiles);
  for_each_index(tiles, parallel, [&](int tr) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    RTCIntersectContext ctx1;  // mirror rays go every way
    rtcInitIntersectContext(&ctx1);
    ctx1.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    double ox[16], oy[16];
    Acc& row = rows[tr];
    for (int tc = 0; tc < tiles; ++tc) {
      Acc tile;
      for (int py = 0; py < kTile; py += 4)
        for (int px = 0; px < kTile; px += 4) {
          int live = 0;
          for (int k = 0; k < 16; ++k) {
            const int i = tc * kTile + px + (k & 3), j = tr * kTile + py + (k >> 2);
            valid[k] = (i >= lo[j] && i <= hi[j]) ? -1 : 0;
            const uint64_t h = jitter_seed ? splitmix(jitter_seed ^ splitmix(uint64_t(j) << 32 | uint32_t(i))) : 0;
            const double jx = jitter_seed ? double(h >> 40) / double(1 << 24) : 0.5;
            const double jy = jitter_seed ? double(h & 0xFFFFFF) / double(1 << 24) : 0.5;
            ox[k] = (double(i - m) + jx) * pixel, oy[k] = (double(j - m) + jy) * pixel;
            const Eigen::Vector3d o = base + ox[k] * u + oy[k] * v;
            rh.ray.org_x[k] = float(o.x()), rh.ray.org_y[k] = float(o.y()), rh.ray.org_z[k] = float(o.z());
            rh.ray.dir_x[k] = float(-d.x()), rh.ray.dir_y[k] = float(-d.y()), rh.ray.dir_z[k] = float(-d.z());
            rh.ray.tnear[k] = 0.0f, rh.ray.tfar[k] = std::numeric_limits<float>::infinity();
            rh.ray.time[k] = 0.0f, rh.ray.mask[k] = 0xFFFFFFFFu, rh.ray.id[k] = unsigned(k), rh.ray.flags[k] = 0;
            rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID, rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
            live += valid[k] != 0;
          }
          if (!live) continue;
          tile.rays += uint64_t(live);
          rtcIntersect16(valid, scene_, &ctx, &rh);
          for (int k = 0; k < 16; ++k) {
            if (!valid[k] || rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
            const Eigen::Vector3d o = base + ox[k] * u + oy[k] * v;
            shade(tile, ctx1, rh.hit.primID[k], o - double(rh.ray.tfar[k]) * d);
          }
        }
      row.add(tile);
    }
  });
  Acc sum;
  for (const Acc& r : rows) sum.add(r);

  if (sentman) {
    // Lee sides (exposed, c <= 0) meet no first-hit ray, so they are a whole-area facet sum; by the model's
    // definition they are never shadowed.
    const int blocks = int((tri_.size() + kLeeBlock - 1) / kLeeBlock);
    std::vector<Acc> lee(blocks);
    for_each_index(blocks, parallel, [&](int b) {
      const size_t end = std::min(tri_.size(), size_t(b + 1) * kLeeBlock);
      for (size_t i = size_t(b) * kLeeBlock; i < end; ++i) {
        const Side& f = tri_[i];
        const double c0 = f.normal.dot(d);
        Eigen::Vector3d fd = Eigen::Vector3d::Zero();
        if (c0 <= 0) fd += f.area * sentman_force(f.normal, c0, d, drag.speed_ratio, vr[f.front]);
        if (f.two_sided && c0 >= 0) fd += f.area * sentman_force(-f.normal, -c0, d, drag.speed_ratio, vr[f.back]);
        lee[b].drag_f += fd, lee[b].drag_t += (f.centroid - reference_).cross(fd);
      }
    });
    for (const Acc& l : lee) sum.add(l);
  }

  FirstHitResult r;
  r.silhouette = sum.silhouette, r.lit = sum.lit, r.unexposed = sum.unexposed;
  r.srp = {sum.srp_f, sum.srp_t};
  r.drag = {sum.drag_f, sum.drag_t};
  r.rays = sum.rays;
  r.pixel = pixel;
  if (specular_bounces > 0) {
    r.srp_bounce.resize(size_t(specular_bounces));
    for (int k = 0; k < specular_bounces; ++k) {
      r.srp_bounce[k] = {sum.bounce_f[k], sum.bounce_t[k]};
      r.srp.force += sum.bounce_f[k], r.srp.torque += sum.bounce_t[k];
    }
    r.bounce_rays = sum.bounce_rays;
    r.bounce_escaped = sum.escaped, r.bounce_unexposed = sum.bounce_unexposed, r.bounce_in_flight = sum.in_flight;
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace facetray::reference
