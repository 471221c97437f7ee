// Orthographic sunlit / shadow picture of the model (solver/view.hpp): primary rays on the solver's frame, one
// shadow ray per sunward point, then shading, hatching and crease lines.
#include "solver/view.hpp"

#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "solver/ray_frame.hpp"
#include "tables/input_error.hpp"

namespace facetray {
namespace {

using Colour = std::array<uint8_t, 3>;

// Okabe & Ito (2008) colour-blind-safe palette, then three more distinct tones.
constexpr Colour kPalette[] = {{230, 159, 0},   {86, 180, 233},  {0, 158, 115},   {240, 228, 66},  {0, 114, 178},
                               {213, 94, 0},    {204, 121, 167}, {190, 190, 190}, {160, 110, 70},  {140, 210, 120}};
constexpr Colour kShadow{44, 54, 92}, kHatch{92, 106, 150}, kFacingAway{58, 58, 64}, kBackground{12, 14, 22};

Colour scaled(const Colour& c, double f) {
  auto s = [f](uint8_t v) { return uint8_t(std::clamp(std::lround(v * f), 0L, 255L)); };
  return {s(c[0]), s(c[1]), s(c[2])};
}

Colour mixed(const Colour& a, const Colour& b, double t) {
  auto m = [t](uint8_t x, uint8_t y) { return uint8_t(std::lround(x + t * (double(y) - x))); };
  return {m(a[0], b[0]), m(a[1], b[1]), m(a[2], b[2])};
}

Eigen::Vector3d checked_unit(const Eigen::Vector3d& v, const char* what) {
  const double m = v.cwiseAbs().maxCoeff();
  if (!v.allFinite() || !(m > 0.0))
    throw InputError(std::string("view: ") + what + " must be a finite nonzero vector");
  return (v / m).normalized();
}

// Per-pixel hit data between the two passes.
struct Sample {
  int32_t tri = -1;
  bool front = true;   // the camera sees the side the winding normal points to
  double t = 0.0;      // along the primary ray
};

}  // namespace

std::array<uint8_t, 3> material_colour(size_t m) { return kPalette[m % (sizeof kPalette / sizeof kPalette[0])]; }
std::array<uint8_t, 3> shadow_colour() { return kShadow; }
std::array<uint8_t, 3> facing_away_colour() { return kFacingAway; }
std::array<uint8_t, 3> background_colour() { return kBackground; }

ViewFrame view_frame(const Scene& scene, const Eigen::Vector3d& dir) {
  // The solver's own launch frame (ray_frame.hpp): the same u, w and launch disc for the same direction.
  const rays::Frame rf = rays::make_frame(scene, dir, 1.0, 0);
  ViewFrame f;
  f.dir = rf.dir;
  f.u = rf.u;
  f.w = rf.w;
  f.centre = scene.centre();
  f.half = rf.radius;
  return f;
}

ViewImage render_view(const Scene& scene, const ViewSettings& settings) {
  if (settings.width < 16 || settings.width > 8000)
    throw InputError("view: width must be 16 .. 8000 pixels, got " + std::to_string(settings.width));
  const Eigen::Vector3d sun = checked_unit(settings.sun, "sun direction");
  const Eigen::Vector3d from = settings.from.isZero(0.0) ? sun : checked_unit(settings.from, "--from direction");
  const Geometry& g = scene.geometry();

  ViewImage img;
  const int n = settings.width;
  img.width = n;
  img.sun = sun;
  img.frame = view_frame(scene, from);
  const ViewFrame& f = img.frame;
  const double R = f.half;
  img.pixel = 2.0 * R / n;
  const size_t count = size_t(n) * n;
  img.rgb.assign(count * 3, 0);
  img.kind.assign(count, ViewPixel::background);
  img.triangle.assign(count, -1);
  img.material.assign(count, -1);
  std::vector<Sample> samples(count);
  std::vector<float> cosine(count, 0.0f);

  const Eigen::Vector3d origin0 = f.centre + f.dir * (2.0 * R);
  auto origin_of = [&](int i, int j) {
    return Eigen::Vector3d(origin0 + (-R + (i + 0.5) * img.pixel) * f.u + (R - (j + 0.5) * img.pixel) * f.w);
  };
  const double offset = 1e-5 * R, tnear = 1e-4 * R;

  // Each row in packets of 16: primary rays, then shadow rays for the points that face the Sun.
  tbb::parallel_for(0, n, [&](int j) {
    for (int i0 = 0; i0 < n; i0 += 16) {
      const int m = std::min(16, n - i0);
      alignas(64) int valid[16];
      alignas(64) RTCRayHit16 rh;
      for (int l = 0; l < 16; ++l) {
        valid[l] = l < m ? -1 : 0;
        rays::set_ray(rh, l, origin_of(i0 + std::min(l, m - 1), j), f.dir, float(4.0 * R));
      }
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);  // no filter: the nearest hit is what the camera sees
      ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      if (!g.triangles.empty()) rtcIntersect16(valid, scene.get(), &ctx, &rh);

      alignas(64) int svalid[16];
      alignas(64) RTCRay16 sr;
      bool any = false;
      for (int l = 0; l < 16; ++l) {
        svalid[l] = 0;
        // Inactive lanes hold a well-formed ray too: with them unset, Embree 3.13.5's AVX2 path failed its
        // ray.valid() assertion on a machine of this workplace (2026-12-21).
        sr.org_x[l] = sr.org_y[l] = sr.org_z[l] = 0.0f;
        sr.dir_x[l] = 1.0f;
        sr.dir_y[l] = sr.dir_z[l] = 0.0f;
        sr.tnear[l] = 0.0f;
        sr.tfar[l] = 0.0f;
        sr.time[l] = 0.0f;
        sr.mask[l] = 0xFFFFFFFFu;
        sr.id[l] = unsigned(l);
        sr.flags[l] = 0;
        if (l >= m || g.triangles.empty() || rh.hit.geomID[l] == RTC_INVALID_GEOMETRY_ID) continue;
        const size_t px = size_t(j) * n + i0 + l;
        Sample& s = samples[px];
        s.tri = int32_t(rh.hit.primID[l]);
        s.t = rh.ray.tfar[l];
        const Eigen::Vector3d nw = g.normal(size_t(s.tri));
        s.front = nw.dot(f.dir) > 0.0;
        const Eigen::Vector3d side = s.front ? nw : Eigen::Vector3d(-nw);
        const double c = side.dot(sun);
        cosine[px] = float(c);
        if (c <= 0.0) continue;
        const Eigen::Vector3d p = origin_of(i0 + l, j) - s.t * f.dir + offset * side;
        sr.org_x[l] = float(p.x());
        sr.org_y[l] = float(p.y());
        sr.org_z[l] = float(p.z());
        sr.dir_x[l] = float(sun.x());
        sr.dir_y[l] = float(sun.y());
        sr.dir_z[l] = float(sun.z());
        sr.tnear[l] = float(tnear);
        sr.tfar[l] = float(4.0 * R);
        sr.time[l] = 0.0f;
        sr.mask[l] = 0xFFFFFFFFu;
        sr.id[l] = unsigned(l);
        sr.flags[l] = 0;
        svalid[l] = -1;
        any = true;
      }
      if (any) {
        RTCIntersectContext sctx;
        rtcInitIntersectContext(&sctx);
        rtcOccluded16(svalid, scene.get(), &sctx, &sr);
      }
      for (int l = 0; l < m; ++l) {
        const size_t px = size_t(j) * n + i0 + l;
        const Sample& s = samples[px];
        if (s.tri < 0) continue;
        img.triangle[px] = s.tri;
        img.material[px] = s.front ? g.front_material[size_t(s.tri)] : g.back_material(size_t(s.tri));
        if (cosine[px] <= 0.0f) img.kind[px] = ViewPixel::facing_away;
        else img.kind[px] = svalid[l] == -1 && sr.tfar[l] < 0.0f ? ViewPixel::shadowed : ViewPixel::lit;
      }
    }
  });

  // Shading; a hatch of 45-degree stripes (period ~ width/100) marks cast shadow even in greyscale prints.
  const int period = std::max(4, n / 100);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const size_t px = size_t(j) * n + i;
      Colour c = kBackground;
      if (img.kind[px] != ViewPixel::background) {
        ++img.model_pixels;
        const Colour base = material_colour(size_t(img.material[px]));
        switch (img.kind[px]) {
          case ViewPixel::lit:
            ++img.lit_pixels;
            c = scaled(base, 0.3 + 0.7 * cosine[px]);
            break;
          case ViewPixel::shadowed:
            ++img.shadowed_pixels;
            c = (i + j) % period < std::max(1, period / 4) ? kHatch : mixed(kShadow, base, 0.15);
            break;
          default:
            ++img.facing_away_pixels;
            c = mixed(kFacingAway, base, 0.12);
            break;
        }
      }
      std::copy(c.begin(), c.end(), img.rgb.begin() + px * 3);
    }

  // Crease and silhouette lines: where the neighbour sees another component, a different plane, or lies much
  // deeper, darken this pixel so adjacent parts stay apart in the picture.
  std::vector<uint8_t> edge(count, 0);
  auto differs = [&](size_t a, size_t b) {
    const int32_t ta = samples[a].tri, tb = samples[b].tri;
    if (ta < 0 || tb < 0) return ta != tb;
    if (g.component(size_t(ta)) != g.component(size_t(tb))) return true;
    if (std::abs(samples[a].t - samples[b].t) > 10.0 * img.pixel) return true;
    return g.normal(size_t(ta)).dot(g.normal(size_t(tb))) < 0.94;  // ~20 degrees: a crease, not tessellation
  };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const size_t px = size_t(j) * n + i;
      if (samples[px].tri < 0) continue;
      if ((i + 1 < n && differs(px, px + 1)) || (j + 1 < n && differs(px, px + n)) ||
          (i > 0 && samples[px - 1].tri < 0) || (j > 0 && samples[px - n].tri < 0))
        edge[px] = 1;
    }
  for (size_t px = 0; px < count; ++px)
    if (edge[px])
      for (int k = 0; k < 3; ++k) img.rgb[px * 3 + k] = uint8_t(img.rgb[px * 3 + k] * 0.55);
  return img;
}

}  // namespace facetray
