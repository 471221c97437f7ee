#pragma once
// atan2 for the table-query hot path: one division, a degree-19 odd polynomial, no libm call and no branch on the
// data. |fast_atan2(y, x) - std::atan2(y, x)| <= 1e-15 rad (measured maximum 4.4e-16) for all finite (y, x),
// signed zeros and subnormals included (tests/tables/test_table_lookup.cpp checks it against std::atan2, and the
// SIMD version against the scalar one). Infinite or NaN input is not supported: Table queries reject such
// directions before calling it.
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#if defined(__SSE2__) && defined(__GNUC__)
#include <immintrin.h>
#define FACETRAY_SSE2 1  // x86-64 (SSE2 is baseline there) with GCC or Clang: __m128d has arithmetic operators
#if defined(__x86_64__) && !defined(__AVX__)
#define FACETRAY_AVX_DISPATCH 1  // AVX kernels chosen at run time (GridLookup::avx()) when the CPU has AVX
#endif
#endif

// Hot-path helpers must inline into each query; GCC otherwise keeps some out of line.
#if defined(__GNUC__)
#define FACETRAY_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define FACETRAY_ALWAYS_INLINE inline
#endif

namespace facetray {

namespace detail {

// atan(t) = t + t s P(s), s = t^2, for |t| <= tan(pi/8): P's coefficients, a near-minimax fit with error 2.5e-16
// (tables/fast_atan2_fit.py).
inline constexpr double kAtanCoef[9] = {-0.33333333333144527, 0.19999999965715576,  -0.1428571194829739,
                                        0.11111028896347809,  -0.09089214179084616, 0.0767057575258528,
                                        -0.06489693486739345, 0.04976107845890765,  -0.024707780548491223};
inline constexpr double kPi = 3.141592653589793, kPi2 = 1.5707963267948966, kPi4 = 0.7853981633974483;
// Above tan(pi/8) = sqrt(2) - 1, atan(a) = pi/4 + atan((a - 1) / (a + 1)), so |t| <= tan(pi/8) either way.
inline constexpr double kTanPi8 = 0.41421356237309503;
// x = y = 0 gives num = 0 over this instead of 0 / 0; any den > 0 is at least this, so max() leaves it alone.
inline constexpr double kTiny = std::numeric_limits<double>::denorm_min();

// Estrin's scheme: short dependency chains, since every query waits on two of these. T is double, __m128d or
// __m256d; c[k] is coefficient k as a T.
// By reference and out-parameter: with T = __m256d this template is not itself AVX code (it is always inlined into
// AVX code), and passing 32-byte vectors by value outside AVX code would change the call ABI.
template <class T>
FACETRAY_ALWAYS_INLINE void atan_small(const T& t, const T* c, T& out) {
  const T s = t * t, s2 = s * s, s4 = s2 * s2;
  const T p = (c[0] + c[1] * s) + (c[2] + c[3] * s) * s2 + ((c[4] + c[5] * s) + (c[6] + c[7] * s) * s2) * s4 +
              c[8] * (s4 * s4);
  out = t + t * s * p;
}

#if FACETRAY_SSE2
// The SIMD path's constants, both lanes equal, defined in tables/fast_atan2.cpp from the ones above. Read from
// memory they fold into the arithmetic; as literals GCC rebuilds each from a scalar (movsd + unpcklpd) per use.
enum AtanLane { kLaneCoef = 0, kLaneTanPi8 = 9, kLaneTiny, kLanePi4, kLanePi2, kLanePi, kLaneOne, kLaneSign, kLanes };
alignas(16) extern const double kAtanLanes[kLanes][2];
FACETRAY_ALWAYS_INLINE __m128d lane(int k) { return _mm_load_pd(kAtanLanes[k]); }
#endif

}  // namespace detail

// The reference version. With p = atan(t) of the reduced ratio, atan2 = C + S p where the sign S = +-1 and the
// offset C in {0, pi/4, pi/2, 3pi/4, pi} follow from the octant; C is exact or rounded once, so the result is
// rounded once more, and only a sign flip and one addition wait for p. The SIMD version does the same steps.
inline double fast_atan2(double y, double x) {
  using namespace detail;
  const double ax = std::abs(x), ay = std::abs(y);
  const bool steep = ay > ax;  // more than 45 deg from the x axis: atan(a) = pi/2 - atan(1/a)
  const double lo = std::min(ax, ay), hi = std::max(ax, ay);
  const bool upper = lo > kTanPi8 * hi;
  const double num = upper ? lo - hi : lo;
  const double den = std::max(upper ? hi + lo : hi, kTiny);
  double p;
  atan_small(num / den, kAtanCoef, p);
  // x < 0 by its sign bit, so x = -0 counts as negative, as in std::atan2: atan2 = pi - (the angle for |x|).
  const bool west = std::signbit(x);
  const bool flip = steep != west;                                            // S = -1
  const double base = (flip ? -1.0 : 1.0) * (upper ? kPi4 : 0.0) + (west ? -1.0 : 1.0) * (steep ? kPi2 : 0.0);
  const double r = (base + (west ? kPi : 0.0)) + (flip ? -p : p);             // >= +0
  return std::copysign(r, y);
}

#if FACETRAY_SSE2
// fast_atan2 lane by lane; every select is a mask, so random inputs cost no mispredicted branch.
FACETRAY_ALWAYS_INLINE __m128d fast_atan2(__m128d y, __m128d x) {
  using namespace detail;
  const __m128d sign = lane(kLaneSign);
  const __m128d ax = _mm_andnot_pd(sign, x), ay = _mm_andnot_pd(sign, y);
  const __m128d steep = _mm_cmpgt_pd(ay, ax);
  const __m128d lo = _mm_min_pd(ax, ay), hi = _mm_max_pd(ax, ay);
  const __m128d upper = _mm_cmpgt_pd(lo, lane(kLaneTanPi8) * hi);
  const __m128d num = lo - _mm_and_pd(upper, hi);                             // lo - hi or lo - 0
  const __m128d den = _mm_max_pd(hi + _mm_and_pd(upper, lo), lane(kLaneTiny));  // hi + lo or hi + 0
  const __m128d* coef = reinterpret_cast<const __m128d*>(kAtanLanes[kLaneCoef]);
  __m128d p;
  atan_small(num / den, coef, p);
  const __m128d west = _mm_and_pd(x, sign);               // the sign bit of x
  const __m128d flip = _mm_xor_pd(_mm_and_pd(steep, sign), west);
  const __m128d base = _mm_xor_pd(_mm_and_pd(upper, lane(kLanePi4)), flip) +
                       _mm_xor_pd(_mm_and_pd(steep, lane(kLanePi2)), west);
  const __m128d wpi = _mm_and_pd(_mm_cmplt_pd(_mm_or_pd(west, lane(kLaneOne)), _mm_setzero_pd()), lane(kLanePi));
  const __m128d r = (base + wpi) + _mm_xor_pd(p, flip);  // >= +0
  return _mm_or_pd(r, _mm_and_pd(y, sign));  // r >= +0: copysign is an OR
}
#endif

#if FACETRAY_AVX_DISPATCH
namespace detail {
[[gnu::target("avx")]] FACETRAY_ALWAYS_INLINE __m256d lane4(int k) { return _mm256_broadcast_sd(kAtanLanes[k]); }
}  // namespace detail

// The same steps four lanes at a time (for batches, on CPUs with AVX): each lane equals the SSE2 version's.
[[gnu::target("avx")]] FACETRAY_ALWAYS_INLINE __m256d fast_atan2(__m256d y, __m256d x) {
  using namespace detail;
  const __m256d sign = lane4(kLaneSign);
  const __m256d ax = _mm256_andnot_pd(sign, x), ay = _mm256_andnot_pd(sign, y);
  const __m256d steep = _mm256_cmp_pd(ay, ax, _CMP_GT_OS);
  const __m256d lo = _mm256_min_pd(ax, ay), hi = _mm256_max_pd(ax, ay);
  const __m256d upper = _mm256_cmp_pd(lo, lane4(kLaneTanPi8) * hi, _CMP_GT_OS);
  const __m256d num = lo - _mm256_and_pd(upper, hi);
  const __m256d den = _mm256_max_pd(hi + _mm256_and_pd(upper, lo), lane4(kLaneTiny));
  __m256d coef[9];
  for (int k = 0; k < 9; ++k) coef[k] = lane4(kLaneCoef + k);
  __m256d p;
  atan_small(num / den, coef, p);
  const __m256d west = _mm256_and_pd(x, sign);
  const __m256d flip = _mm256_xor_pd(_mm256_and_pd(steep, sign), west);
  const __m256d base = _mm256_xor_pd(_mm256_and_pd(upper, lane4(kLanePi4)), flip) +
                       _mm256_xor_pd(_mm256_and_pd(steep, lane4(kLanePi2)), west);
  const __m256d wpi = _mm256_and_pd(_mm256_cmp_pd(_mm256_or_pd(west, lane4(kLaneOne)), _mm256_setzero_pd(), _CMP_LT_OS),
                                    lane4(kLanePi));
  const __m256d r = (base + wpi) + _mm256_xor_pd(p, flip);
  return _mm256_or_pd(r, _mm256_and_pd(y, sign));
}
#endif

// fast_atan2(y0, x0) and fast_atan2(y1, x1), bit-identical to two scalar calls (one SIMD evaluation on x86-64).
inline void fast_atan2_pair(double y0, double x0, double y1, double x1, double& r0, double& r1) {
#if FACETRAY_SSE2
  const __m128d r = fast_atan2(_mm_set_pd(y1, y0), _mm_set_pd(x1, x0));
  r0 = _mm_cvtsd_f64(r);
  r1 = _mm_cvtsd_f64(_mm_unpackhi_pd(r, r));
#else
  r0 = fast_atan2(y0, x0);
  r1 = fast_atan2(y1, x1);
#endif
}

}  // namespace facetray
