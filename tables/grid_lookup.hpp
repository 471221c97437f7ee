#pragma once
// The query hot path's view of a table (docs/runtime.md, "Speed"): grid constants computed once, the direction to
// grid-coordinate map, and the hot channels of each node interleaved in one 64-byte record.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>

#include "tables/fast_atan2.hpp"
#include "tables/table_data.hpp"

namespace facetray {

// srp.force xyz, srp.torque xyz, drag.force xyz, drag.torque xyz, lit_area of one node, one cache line each:
// a bilinear query reads 4 lines instead of up to 4 per channel.
struct alignas(64) NodeRecord {
  static constexpr int kSrp = 0, kDrag = 6, kLitArea = 12;
  float v[16];
};

// The bilinear cell of a direction: nodes `node`, node + 1 (next azimuth), node + n_az, node + n_az + 1 (next
// elevation), with weights w in that order.
struct BilinearCell {
  size_t node;
  double w[4];
};

class GridLookup {
 public:
  GridLookup() = default;
  explicit GridLookup(const Grid& g)
      : n_az_(g.n_az()),
        n_el_(g.n_el()),
        scale_{kRadToDeg / g.az_step_deg, kRadToDeg / g.el_step_deg},
        offset_{180.0 / g.az_step_deg, 90.0 / g.el_step_deg},
        last_cell_{double(n_az_ - 2), double(n_el_ - 2)} {
#if FACETRAY_AVX_DISPATCH
    __builtin_cpu_init();
    avx_ = __builtin_cpu_supports("avx") && !std::getenv("FACETRAY_NO_AVX");
    avx512_ = avx_ && __builtin_cpu_supports("avx512f") && !std::getenv("FACETRAY_NO_AVX512");
#endif
  }

  // Whether queries sum with the AVX kernels: x86-64 CPUs with AVX, unless the environment variable
  // FACETRAY_NO_AVX was set when the table was made. The numbers are the same to the bit either way.
  bool avx() const { return avx_; }
  // Whether single queries sum eight slots at a time (AVX-512F CPUs, unless FACETRAY_NO_AVX or
  // FACETRAY_NO_AVX512 was set when the table was made); again the same numbers to the bit.
  bool avx512() const { return avx512_; }

  int n_az() const { return n_az_; }
  int n_el() const { return n_el_; }
  size_t index(int i, int j) const { return static_cast<size_t>(j) * static_cast<size_t>(n_az_) + i; }
  // Half a turn in azimuth steps (a row read past a pole is read at azimuth + 180 deg).
  double half_turn() const { return offset_[0]; }

  // Grid coordinates of dir: gx = (az + 180) / az_step, gy = (el + 90) / el_step with az = atan2(y, x),
  // el = atan2(z, hypot(x, y)) (the scale-free asin(z / |dir|)). False for a zero, infinite or NaN dir.
  FACETRAY_ALWAYS_INLINE bool coordinates(const Eigen::Vector3d& dir, double& gx, double& gy) const {
    double x, y, z, h;
    if (!prepare(dir, x, y, z, h)) return false;
    gx = fast_atan2(y, x) * scale_[0] + offset_[0];
    gy = fast_atan2(z, h) * scale_[1] + offset_[1];
    return true;
  }

  // Bilinear cell of dir (the +180 column duplicates -180, so no wrap; pole rows are ordinary rows), in plain C++:
  // the definition bilinear() must equal bit for bit.
  bool bilinear_reference(const Eigen::Vector3d& dir, BilinearCell& c) const {
    double gx, gy;
    if (!coordinates(dir, gx, gy)) return false;
    int i, j;
    double fx, fy;
    locate(gx, n_az_, i, fx);
    locate(gy, n_el_, j, fy);
    c.node = index(i, j);
    c.w[0] = (1 - fx) * (1 - fy);
    c.w[1] = fx * (1 - fy);
    c.w[2] = (1 - fx) * fy;
    c.w[3] = fx * fy;
    return true;
  }

  // The same cell; on x86-64 both axes share SIMD registers from the angles to the weights.
  FACETRAY_ALWAYS_INLINE bool bilinear(const Eigen::Vector3d& dir, BilinearCell& c) const {
#if FACETRAY_SSE2
    double x, y, z, h;
    if (!prepare(dir, x, y, z, h)) return false;
    const __m128d g = fast_atan2(_mm_set_pd(z, y), _mm_set_pd(h, x)) * _mm_loadu_pd(scale_) + _mm_loadu_pd(offset_);
    // locate() on both axes. g > -1, so truncation is floor after the clamp to cell 0; the integer cell (for the
    // loads) and its double twin (for the fractions) are clamped in parallel.
    const __m128i t = _mm_cvttpd_epi32(g);
    const int i = std::min(_mm_cvtsi128_si32(t), n_az_ - 2);
    const int j = std::min(_mm_cvtsi128_si32(_mm_shuffle_epi32(t, 1)), n_el_ - 2);
    c.node = index(i, j);
    const __m128d one = _mm_set1_pd(1.0);
    const __m128d cell = _mm_min_pd(_mm_cvtepi32_pd(t), _mm_loadu_pd(last_cell_));
    const __m128d f = _mm_min_pd(_mm_max_pd(g - cell, _mm_setzero_pd()), one);  // {fx, fy}
    const __m128d u = one - f;                        // {1 - fx, 1 - fy}
    const __m128d a = _mm_unpacklo_pd(u, f);          // {1 - fx, fx}
    const __m128d w01 = a * _mm_unpackhi_pd(u, u);    // times 1 - fy
    const __m128d w23 = a * _mm_unpackhi_pd(f, f);    // times fy
    _mm_storeu_pd(c.w, w01);
    _mm_storeu_pd(c.w + 2, w23);
    return true;
#else
    return bilinear_reference(dir, c);
#endif
  }

#if FACETRAY_AVX_DISPATCH
  // The cells of four directions d[0, 12) (row-major), one per lane, each bit for bit what bilinear() gives:
  // node[k] and the weight w[c][k] of corner c of direction k. False, leaving them unset, if any direction needs
  // prepare()'s slow path (zero, non-finite, or squares out of range): the caller takes bilinear() for those.
  [[gnu::target("avx")]] FACETRAY_ALWAYS_INLINE bool bilinear4(const double* d, int node[4], double w[4][4]) const {
    const __m256d x = _mm256_set_pd(d[9], d[6], d[3], d[0]);
    const __m256d y = _mm256_set_pd(d[10], d[7], d[4], d[1]);
    const __m256d z = _mm256_set_pd(d[11], d[8], d[5], d[2]);
    const __m256d hh = x * x + y * y, rr = hh + z * z;
    const __m256d in_range = _mm256_and_pd(_mm256_cmp_pd(rr, _mm256_set1_pd(0x1p-1000), _CMP_GE_OQ),
                                           _mm256_cmp_pd(rr, _mm256_set1_pd(0x1p1000), _CMP_LE_OQ));
    if (_mm256_movemask_pd(in_range) != 0xF) [[unlikely]] return false;
    const __m256d gx = fast_atan2(y, x) * _mm256_broadcast_sd(scale_) + _mm256_broadcast_sd(offset_);
    const __m256d gy = fast_atan2(z, _mm256_sqrt_pd(hh)) * _mm256_broadcast_sd(scale_ + 1) +
                       _mm256_broadcast_sd(offset_ + 1);
    const __m128i tx = _mm256_cvttpd_epi32(gx), ty = _mm256_cvttpd_epi32(gy);
    const __m128i i = _mm_min_epi32(tx, _mm_set1_epi32(n_az_ - 2)), j = _mm_min_epi32(ty, _mm_set1_epi32(n_el_ - 2));
    // At most 36,001 x 18,001 nodes (kMinGridStepDeg): the flat index fits an int.
    _mm_storeu_si128(reinterpret_cast<__m128i*>(node), _mm_add_epi32(_mm_mullo_epi32(j, _mm_set1_epi32(n_az_)), i));
    const __m256d one = _mm256_set1_pd(1.0), zero = _mm256_setzero_pd();
    const __m256d cx = _mm256_min_pd(_mm256_cvtepi32_pd(tx), _mm256_broadcast_sd(last_cell_));
    const __m256d cy = _mm256_min_pd(_mm256_cvtepi32_pd(ty), _mm256_broadcast_sd(last_cell_ + 1));
    const __m256d fx = _mm256_min_pd(_mm256_max_pd(gx - cx, zero), one);
    const __m256d fy = _mm256_min_pd(_mm256_max_pd(gy - cy, zero), one);
    const __m256d ux = one - fx, uy = one - fy;
    _mm256_storeu_pd(w[0], ux * uy);
    _mm256_storeu_pd(w[1], fx * uy);
    _mm256_storeu_pd(w[2], ux * fy);
    _mm256_storeu_pd(w[3], fx * fy);
    return true;
  }
#endif

  // Cell index and fraction of coordinate x > -1 on nodes 0..n_nodes-1 (n_nodes >= 2), both clamped.
  static void locate(double x, int n_nodes, int& i, double& f) {
    i = std::min(static_cast<int>(x), n_nodes - 2);  // truncation: floor, then clamped to cell 0
    f = std::min(std::max(x - i, 0.0), 1.0);
  }
  // floor for |x| < 2^31 without a libm call (baseline x86-64 has no rounding instruction).
  static int floor_int(double x) {
    const int t = static_cast<int>(x);
    return t - (x < t ? 1 : 0);
  }

 private:
  static constexpr double kRadToDeg = 180.0 / M_PI;

  // The components of dir and hypot(x, y); false for a zero or non-finite dir.
  FACETRAY_ALWAYS_INLINE static bool prepare(const Eigen::Vector3d& dir, double& x, double& y, double& z,
                                             double& h) {
#if FACETRAY_SSE2
    // One 8-byte load per component: a 16-byte load across two of the caller's stores (a Vector3d just built)
    // cannot be store-forwarded and stalls until they retire.
    x = dir.x(), y = dir.y(), z = dir.z();
    __asm__("" : "+x"(x), "+x"(y), "+x"(z));  // no code: keeps GCC from merging the loads of y and z
#else
    x = dir.x(), y = dir.y(), z = dir.z();
#endif
    double hh = x * x + y * y;
    // One predictable test passes every ordinary direction: |dir|^2 is NaN, inf, 0 or out of range for a zero or
    // non-finite dir, or one whose squares would over- or underflow; those go the slow way.
    const double rr = hh + z * z;
    if (!(rr >= 0x1p-1000 && rr <= 0x1p1000)) [[unlikely]] {
      if (!rescale(x, y, z)) return false;
      hh = x * x + y * y;
    }
#if FACETRAY_SSE2
    h = _mm_cvtsd_f64(_mm_sqrt_sd(_mm_setzero_pd(), _mm_set_sd(hh)));  // no errno branch
#else
    h = std::sqrt(hh);
#endif
    return true;
  }

  // Scales a finite nonzero dir to max |component| = 1 (same direction); false for zero or non-finite.
  static bool rescale(double& x, double& y, double& z) {
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return false;
    const double m = std::max({std::abs(x), std::abs(y), std::abs(z)});
    if (!(m > 0.0)) return false;
    x /= m;
    y /= m;
    z /= m;
    return true;
  }

  int n_az_ = 2, n_el_ = 2;
  double scale_[2] = {0, 0};      // per axis: grid coordinate = angle (rad) * scale_ + offset_
  double offset_[2] = {0, 0};
  double last_cell_[2] = {0, 0};  // n_az - 2, n_el - 2
  bool avx_ = false;
  bool avx512_ = false;
};

}  // namespace facetray
