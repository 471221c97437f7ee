#pragma once
// How one bilinear cell's four node records are summed (internal to tables/interpolate.cpp). Every variant sums
// slot k as (w0 a + w1 b) + (w2 c + w3 d) in double, the float slots converted exactly, so all agree to the bit:
// plain C++; SSE2, two slots per instruction (x86-64 baseline); AVX, four, chosen at run time by GridLookup::avx();
// AVX-512F, eight, for single queries, chosen by GridLookup::avx512(). No FMA anywhere (CMakeLists.txt: no
// contraction either), so the rounding is the same.
#include <algorithm>
#include <utility>

#include "tables/grid_lookup.hpp"

namespace facetray::cells {

// The records of a cell's nodes: (i, j), (i+1, j), (i, j+1), (i+1, j+1).
FACETRAY_ALWAYS_INLINE void node_records(const GridLookup& g, const NodeRecord* rec, const BilinearCell& c,
                                         const float* r[4]) {
  r[0] = rec[c.node].v;
  r[1] = rec[c.node + 1].v;
  r[2] = rec[c.node + g.n_az()].v;
  r[3] = rec[c.node + g.n_az() + 1].v;
}

#if FACETRAY_SSE2
// Slots S, S + 1 (S even) of one node as doubles. A 16-byte-aligned pair folds into cvtps2pd's operand.
template <int S>
FACETRAY_ALWAYS_INLINE __m128d slot_pair(const float* r) {
  if constexpr (S % 4 == 0) return _mm_cvtps_pd(_mm_load_ps(r + S));
  else return _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(r + S))));
}

template <int First, int Count, int P>
FACETRAY_ALWAYS_INLINE void pair_sum(const float* const r[4], const __m128d w[4], double* out) {
  constexpr int S = First + 2 * P;
  const __m128d v = (w[0] * slot_pair<S>(r[0]) + w[1] * slot_pair<S>(r[1])) +
                    (w[2] * slot_pair<S>(r[2]) + w[3] * slot_pair<S>(r[3]));
  if constexpr (2 * P + 1 < Count) _mm_storeu_pd(out + 2 * P, v);
  else _mm_store_sd(out + 2 * P, v);  // odd Count: the pair's second slot is not asked for
}

template <int First, int Count, int... P>
FACETRAY_ALWAYS_INLINE void pair_sums(const float* const r[4], const __m128d w[4], double* out,
                                      std::integer_sequence<int, P...>) {
  (pair_sum<First, Count, P>(r, w, out), ...);
}
#endif

// Slots [First, First + Count) of a cell into out[0, Count), SSE2 or plain C++.
struct Sse2 {
  template <int First, int Count>
  FACETRAY_ALWAYS_INLINE static void sum(const GridLookup& g, const NodeRecord* rec, const BilinearCell& c,
                                         double* out) {
    const float* r[4];
    node_records(g, rec, c, r);
#if FACETRAY_SSE2
    const __m128d w[4] = {_mm_set1_pd(c.w[0]), _mm_set1_pd(c.w[1]), _mm_set1_pd(c.w[2]), _mm_set1_pd(c.w[3])};
    pair_sums<First, Count>(r, w, out, std::make_integer_sequence<int, (Count + 1) / 2>{});
#else
    for (int k = First; k < First + Count; ++k)
      out[k - First] = (c.w[0] * r[0][k] + c.w[1] * r[1][k]) + (c.w[2] * r[2][k] + c.w[3] * r[3][k]);
#endif
  }
};

#if FACETRAY_AVX_DISPATCH
// Slots 4Q..4Q+3 of the four nodes, summed as pair_sum sums them, four lanes at a time.
template <int Q>
[[gnu::target("avx")]] FACETRAY_ALWAYS_INLINE __m256d quad_sum(const float* const r[4], const __m256d w[4]) {
  __m256d p[4];
  for (int n = 0; n < 4; ++n) p[n] = _mm256_mul_pd(w[n], _mm256_cvtps_pd(_mm_load_ps(r[n] + 4 * Q)));
  return _mm256_add_pd(_mm256_add_pd(p[0], p[1]), _mm256_add_pd(p[2], p[3]));
}

// Stores the lanes of quad Q that fall in slots [First, First + Count).
template <int First, int Count, int Q>
[[gnu::target("avx")]] FACETRAY_ALWAYS_INLINE void store_quad(__m256d v, double* out) {
  constexpr int lo = std::max(First, 4 * Q), hi = std::min(First + Count, 4 * Q + 4);
  double* o = out + lo - First;
  if constexpr (lo == 4 * Q && hi == 4 * Q + 4) _mm256_storeu_pd(o, v);
  else if constexpr (lo == 4 * Q && hi == 4 * Q + 2) _mm_storeu_pd(o, _mm256_castpd256_pd128(v));
  else if constexpr (lo == 4 * Q && hi == 4 * Q + 1) _mm_store_sd(o, _mm256_castpd256_pd128(v));
  else if constexpr (lo == 4 * Q + 2 && hi == 4 * Q + 4) _mm_storeu_pd(o, _mm256_extractf128_pd(v, 1));
  else static_assert(lo == 4 * Q + 2 && hi == 4 * Q + 4, "slot range not supported");
}

template <int First, int Count, int... Q>
[[gnu::target("avx")]] FACETRAY_ALWAYS_INLINE void quad_sums(const float* const r[4], const __m256d w[4],
                                                             double* out, std::integer_sequence<int, Q...>) {
  (store_quad<First, Count, First / 4 + Q>(quad_sum<First / 4 + Q>(r, w), out), ...);
}

// The AVX variant of Sse2::sum. Not always_inline: the generic query loops that call it have no AVX target
// themselves; the [[gnu::flatten]] AVX entry points in interpolate.cpp inline it once those loops are inlined.
struct Avx {
  template <int First, int Count>
  [[gnu::target("avx")]] static inline void sum(const GridLookup& g, const NodeRecord* rec, const BilinearCell& c,
                                                double* out) {
    const float* r[4];
    node_records(g, rec, c, r);
    const __m256d w[4] = {_mm256_set1_pd(c.w[0]), _mm256_set1_pd(c.w[1]), _mm256_set1_pd(c.w[2]),
                          _mm256_set1_pd(c.w[3])};
    quad_sums<First, Count>(r, w, out, std::make_integer_sequence<int, (First + Count - 1) / 4 - First / 4 + 1>{});
  }
};

// out[0, Lanes) = the first Lanes lanes of v: one 64-byte store for all eight, else 32-, 16- and 8-byte stores as
// the AVX kernel makes them. Not a masked store: the readers load slot pairs, and a masked store does not forward
// to them (measured: srp() 25 ns with these stores, 37 ns with a masked one).
template <int Lanes>
[[gnu::target("avx512f")]] FACETRAY_ALWAYS_INLINE void store_lanes(__m512d v, double* out) {
  static_assert(Lanes >= 4 && Lanes <= 8, "lane count not supported");
  if constexpr (Lanes == 8) return _mm512_storeu_pd(out, v);
  _mm256_storeu_pd(out, _mm512_castpd512_pd256(v));
  const __m256d hi = _mm512_extractf64x4_pd(v, 1);
  if constexpr (Lanes == 6 || Lanes == 7) _mm_storeu_pd(out + 4, _mm256_castpd256_pd128(hi));
  if constexpr (Lanes == 5) _mm_store_sd(out + 4, _mm256_castpd256_pd128(hi));
  if constexpr (Lanes == 7) _mm_store_sd(out + 6, _mm256_extractf128_pd(hi, 1));
}

// Slots First + 8H .. First + 8H + 7 of the four nodes, summed as pair_sum sums them, eight lanes at a time.
template <int First, int H>
[[gnu::target("avx512f")]] FACETRAY_ALWAYS_INLINE __m512d oct_sum(const float* const r[4], const __m512d w[4]) {
  __m512d p[4];
  for (int n = 0; n < 4; ++n) p[n] = _mm512_mul_pd(w[n], _mm512_cvtps_pd(_mm256_loadu_ps(r[n] + First + 8 * H)));
  return _mm512_add_pd(_mm512_add_pd(p[0], p[1]), _mm512_add_pd(p[2], p[3]));
}

// Slots [First, First + Count) eight at a time (AVX-512F), for 4 <= Count <= 16 with every load inside the record.
struct Avx512 {
  template <int First, int Count>
  [[gnu::target("avx512f")]] static inline void sum(const GridLookup& g, const NodeRecord* rec, const BilinearCell& c,
                                                    double* out) {
    static_assert(Count >= 4 && First + 8 * ((Count + 7) / 8) <= 16, "slot range not supported");
    const float* r[4];
    node_records(g, rec, c, r);
    const __m512d w[4] = {_mm512_set1_pd(c.w[0]), _mm512_set1_pd(c.w[1]), _mm512_set1_pd(c.w[2]),
                          _mm512_set1_pd(c.w[3])};
    if constexpr (Count <= 8) {
      store_lanes<Count>(oct_sum<First, 0>(r, w), out);
    } else {
      store_lanes<8>(oct_sum<First, 0>(r, w), out);
      store_lanes<Count - 8>(oct_sum<First, 1>(r, w), out + 8);
    }
  }
};
#endif

}  // namespace facetray::cells
