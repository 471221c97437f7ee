// Interpolation on the (azimuth, elevation) sphere grid: bilinear and Catmull-Rom bicubic (docs/runtime.md).
// Allocation-free: a query builds a fixed-size stencil of (node, weight) pairs on the stack. srp / drag /
// lit_area read the interleaved node records (tables/grid_lookup.hpp); other channels read their planes.
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "tables/cell_sums.hpp"
#include "tables/table.hpp"

namespace facetray {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Stencil {
  size_t node[16];
  double weight[16];
  int size = 0;
  void add(size_t n, double w) {
    node[size] = n;
    weight[size] = w;
    ++size;
  }
};

// Catmull-Rom weights for samples at -1, 0, 1, 2 and t in [0, 1] (Catmull & Rom 1974; tension 1/2).
void catmull_rom(double t, double w[4]) {
  const double t2 = t * t, t3 = t2 * t;
  w[0] = 0.5 * (-t3 + 2.0 * t2 - t);
  w[1] = 0.5 * (3.0 * t3 - 5.0 * t2 + 2.0);
  w[2] = 0.5 * (-3.0 * t3 + 4.0 * t2 + t);
  w[3] = 0.5 * (t3 - t2);
}

void bilinear_stencil(const GridLookup& g, const BilinearCell& c, Stencil& s) {
  const size_t up = static_cast<size_t>(g.n_az());
  s.add(c.node, c.w[0]);
  s.add(c.node + 1, c.w[1]);
  s.add(c.node + up, c.w[2]);
  s.add(c.node + up + 1, c.w[3]);
}

// Bicubic at grid coordinates (gx, gy): Catmull-Rom in elevation over rows j-1..j+2; each row is Catmull-Rom in
// azimuth, periodic with n_az - 1 distinct columns. A row past a pole is the row reflected through it, read at
// azimuth + 180 deg (el = -90 - h at az is el = -90 + h at az + 180), so the stencil stays on the sphere.
void bicubic_stencil(const GridLookup& g, double gx, double gy, Stencil& s) {
  const int n_el = g.n_el(), period = std::max(g.n_az() - 1, 1);
  int j;
  double fy;
  GridLookup::locate(gy, n_el, j, fy);
  double wy[4];
  catmull_rom(fy, wy);
  for (int r = 0; r < 4; ++r) {
    int row = j - 1 + r;
    double x = gx;
    if (row < 0 || row > n_el - 1) {
      row = row < 0 ? -row : 2 * (n_el - 1) - row;
      row = std::clamp(row, 0, n_el - 1);
      x = gx < g.half_turn() ? gx + g.half_turn() : gx - g.half_turn();  // az < 0 ? az + 180 : az - 180
    }
    const int c = GridLookup::floor_int(x);  // |x| <= n_az, safe
    const double fx = std::clamp(x - c, 0.0, 1.0);
    double wx[4];
    catmull_rom(fx, wx);
    for (int q = 0; q < 4; ++q) {
      const int col = ((c - 1 + q) % period + period) % period;
      s.add(g.index(col, row), wy[r] * wx[q]);
    }
  }
}

// The stencil of dir in the table's mode; false for a degenerate dir.
bool stencil(const GridLookup& g, Interpolation mode, const Eigen::Vector3d& dir, Stencil& s) {
  if (mode == Interpolation::bicubic) {
    double gx, gy;
    if (!g.coordinates(dir, gx, gy)) return false;
    bicubic_stencil(g, gx, gy, s);
    return true;
  }
  BilinearCell c;
  if (!g.bilinear(dir, c)) return false;
  bilinear_stencil(g, c, s);
  return true;
}

// Record slots [First, First + Count) at dir on the bicubic stencil; NaN for a degenerate dir. Out of line, so
// the bilinear queries keep a small stack frame.
template <int First, int Count>
[[gnu::noinline]] void bicubic_values(const GridLookup& g, const NodeRecord* rec, const Eigen::Vector3d& dir,
                                      double* out) {
  Stencil s;
  if (!stencil(g, Interpolation::bicubic, dir, s)) {
    std::fill(out, out + Count, kNaN);
    return;
  }
  for (int k = 0; k < Count; ++k) out[k] = 0.0;
  for (int n = 0; n < s.size; ++n) {
    const float* r = rec[s.node[n]].v + First;
    for (int k = 0; k < Count; ++k) out[k] += s.weight[n] * r[k];
  }
}

FACETRAY_ALWAYS_INLINE void prefetch_cell(const GridLookup& g, const NodeRecord* rec, const BilinearCell& c) {
#if defined(__GNUC__)
  __builtin_prefetch(rec + c.node);
  __builtin_prefetch(rec + c.node + 1);
  __builtin_prefetch(rec + c.node + g.n_az());
  __builtin_prefetch(rec + c.node + g.n_az() + 1);
#else
  (void)g, (void)rec, (void)c;
#endif
}

// Bilinear slots [First, First + Count) at dir, summed by Sum (cells::Sse2 or cells::Avx); NaN for a degenerate dir.
template <class Sum, int First, int Count>
FACETRAY_ALWAYS_INLINE void bilinear_values(const GridLookup& g, const NodeRecord* rec, const Eigen::Vector3d& dir,
                                            double* out) {
  BilinearCell c;
  if (g.bilinear(dir, c)) [[likely]] Sum::template sum<First, Count>(g, rec, c, out);
  else std::fill(out, out + Count, kNaN);
}

// Bilinear batch: store(k, values) receives the Count slots of direction k. Runs one direction ahead, prefetching
// its four records while the current one is summed.
template <class Sum, int First, int Count, class Store>
FACETRAY_ALWAYS_INLINE void bilinear_batch(const GridLookup& g, const NodeRecord* rec, const double* dirs, size_t n,
                                           Store& store) {
  auto dir = [dirs](size_t k) { return Eigen::Vector3d(dirs[3 * k], dirs[3 * k + 1], dirs[3 * k + 2]); };
  double v[Count];
  BilinearCell next;
  bool next_ok = n > 0 && g.bilinear(dir(0), next);
  for (size_t k = 0; k < n; ++k) {
    const BilinearCell cell = next;
    const bool ok = next_ok;
    if (k + 1 < n && (next_ok = g.bilinear(dir(k + 1), next))) prefetch_cell(g, rec, next);
    if (ok) Sum::template sum<First, Count>(g, rec, cell, v);
    else std::fill(v, v + Count, kNaN);
    store(k, v);
  }
}

#if FACETRAY_AVX_DISPATCH
// The AVX entry points: everything they call is inlined into them (flatten), so all of it is compiled for AVX.
template <int First, int Count>
[[gnu::target("avx"), gnu::flatten, gnu::noinline]] void bilinear_values_avx(const GridLookup& g,
                                                                             const NodeRecord* rec,
                                                                             const Eigen::Vector3d& dir, double* out) {
  bilinear_values<cells::Avx, First, Count>(g, rec, dir, out);
}

// Single queries on AVX-512F CPUs: half the sums' micro-ops of the AVX kernel, which lets more of the next query
// enter the scheduler while this one waits on its chain (docs/performance-findings.md F5).
template <int First, int Count>
[[gnu::target("avx512f"), gnu::flatten, gnu::noinline]] void bilinear_values_avx512(const GridLookup& g,
                                                                                   const NodeRecord* rec,
                                                                                   const Eigen::Vector3d& dir,
                                                                                   double* out) {
  bilinear_values<cells::Avx512, First, Count>(g, rec, dir, out);
}

template <int First, int Count, class Store>
[[gnu::target("avx"), gnu::flatten, gnu::noinline]] void bilinear_batch_avx(const GridLookup& g,
                                                                            const NodeRecord* rec, const double* dirs,
                                                                            size_t n, Store& store) {
  bilinear_batch<cells::Avx, First, Count>(g, rec, dirs, n, store);
}
#endif

// Record slots [First, First + Count) at dir in either mode; NaN for a degenerate dir.
template <int First, int Count>
FACETRAY_ALWAYS_INLINE void record_values(const GridLookup& g, const NodeRecord* rec, Interpolation mode,
                                          const Eigen::Vector3d& dir, double* out) {
  if (mode != Interpolation::bilinear) return bicubic_values<First, Count>(g, rec, dir, out);
#if FACETRAY_AVX_DISPATCH
  if constexpr (Count >= 4) {  // lit_area alone: one slot, nothing for four lanes to do
    if (g.avx512()) return bilinear_values_avx512<First, Count>(g, rec, dir, out);
    if (g.avx()) return bilinear_values_avx<First, Count>(g, rec, dir, out);
  }
#endif
  bilinear_values<cells::Sse2, First, Count>(g, rec, dir, out);
}

// out[0, 3) = v[S, S + 3), loading v by the slot pairs (even first slot) the sums stored it in: a load across two
// of those stores could not be store-forwarded and would stall the next direction.
template <int S>
FACETRAY_ALWAYS_INLINE void put3(const double* v, double* out) {
  constexpr int pair = S % 2 == 0 ? 0 : 1;  // where the whole pair starts, in out
#if FACETRAY_SSE2
  __m128d two = _mm_loadu_pd(v + S + pair), one = _mm_load_sd(v + S + 2 * (1 - pair));
  __asm__("" : "+x"(two), "+x"(one));  // no code: keeps GCC from re-splitting the loads
  _mm_storeu_pd(out + pair, two);
  _mm_store_sd(out + 2 * (1 - pair), one);
#else
  std::copy(v + S, v + S + 3, out);
#endif
}

// Where a batch writes: out[m] receives slots First + 3m .. First + 3m + 2 of each direction, (n,3) row-major;
// lit (if not null, and slot 12 is asked for) receives slot 12.
template <int First, int Count>
struct BatchOut {
  double* out[Count / 3];
  double* lit;
  FACETRAY_ALWAYS_INLINE void put(size_t k, const double* v) const {
    [&]<int... M>(std::integer_sequence<int, M...>) {
      (put3<3 * M>(v, out[M] + 3 * k), ...);
    }(std::make_integer_sequence<int, Count / 3>{});
    if constexpr (Count % 3 == 1)
      if (lit) lit[k] = v[Count - 1];
  }
};

#if FACETRAY_AVX_DISPATCH
// out[0, 3) = slots S, S + 1, S + 2 of the quads q (slot s is lane s % 4 of q[s / 4]), two stores from registers.
template <int S>
[[gnu::target("avx")]] FACETRAY_ALWAYS_INLINE void store3(const __m256d* q, double* out) {
  constexpr int a = S / 4;
  if constexpr (S % 4 == 0) {
    _mm_storeu_pd(out, _mm256_castpd256_pd128(q[a]));
    _mm_store_sd(out + 2, _mm256_extractf128_pd(q[a], 1));
  } else if constexpr (S % 4 == 1) {
    _mm_storeh_pd(out, _mm256_castpd256_pd128(q[a]));
    _mm_storeu_pd(out + 1, _mm256_extractf128_pd(q[a], 1));
  } else if constexpr (S % 4 == 2) {
    _mm_storeu_pd(out, _mm256_extractf128_pd(q[a], 1));
    _mm_store_sd(out + 2, _mm256_castpd256_pd128(q[a + 1]));
  } else {
    _mm_storeh_pd(out, _mm256_extractf128_pd(q[a], 1));
    _mm_storeu_pd(out + 1, _mm256_castpd256_pd128(q[a + 1]));
  }
}

// Slots [First, First + Count) of the cell with node records r and weights w (all lanes equal), summed as
// cells::Avx sums them, stored from registers into direction k of o.
template <int First, int Count>
[[gnu::target("avx")]] FACETRAY_ALWAYS_INLINE void sum_put_avx(const float* const r[4], const __m256d w[4],
                                                              const BatchOut<First, Count>& o, size_t k) {
  constexpr int kQ0 = First / 4, kQ1 = (First + Count - 1) / 4;  // the quads holding the asked-for slots
  __m256d q[4];
  if constexpr (kQ0 <= 0 && 0 <= kQ1) q[0] = cells::quad_sum<0>(r, w);
  if constexpr (kQ0 <= 1 && 1 <= kQ1) q[1] = cells::quad_sum<1>(r, w);
  if constexpr (kQ0 <= 2 && 2 <= kQ1) q[2] = cells::quad_sum<2>(r, w);
  if constexpr (kQ0 <= 3 && 3 <= kQ1) q[3] = cells::quad_sum<3>(r, w);
  [&]<int... M>(std::integer_sequence<int, M...>) __attribute__((target("avx"), always_inline)) {
    (store3<First + 3 * M>(q, o.out[M] + 3 * k), ...);
  }(std::make_integer_sequence<int, Count / 3>{});
  if constexpr (Count % 3 == 1)
    if (o.lit) _mm_store_sd(o.lit + k, _mm256_castpd256_pd128(q[3]));
}

// The bilinear batch with AVX: four directions' cells at a time (GridLookup::bilinear4), their records prefetched
// kAhead blocks before they are summed, and the sums stored from registers straight into the outputs. A block
// with a direction bilinear4 does not take, and the last n % 4 directions, go one by one. Equal to the single
// queries to the bit.
template <int First, int Count>
[[gnu::target("avx"), gnu::flatten, gnu::noinline]] void block_batch_avx(const GridLookup& g, const NodeRecord* rec,
                                                                         const double* dirs, size_t n,
                                                                         const BatchOut<First, Count>& o) {
  constexpr int kAhead = 3;  // 12 directions, over 100 ns of work: covers an L3 or most of a memory latency
  struct Block {
    int node[4];
    double w[4][4];
    bool ok;
  };
  Block ring[kAhead + 1];
  const size_t up = static_cast<size_t>(g.n_az()), blocks = n / 4;
  auto one = [&](size_t k) __attribute__((target("avx"), always_inline)) {
    double v[Count];
    bilinear_values<cells::Avx, First, Count>(g, rec, {dirs[3 * k], dirs[3 * k + 1], dirs[3 * k + 2]}, v);
    o.put(k, v);
  };
  auto cells = [&](size_t b) __attribute__((target("avx"), always_inline)) {
    Block& c = ring[b % (kAhead + 1)];
    c.ok = g.bilinear4(dirs + 12 * b, c.node, c.w);
    if (c.ok)
      for (int l = 0; l < 4; ++l) {
        const NodeRecord* r = rec + c.node[l];
        __builtin_prefetch(r);
        __builtin_prefetch(r + 1);
        __builtin_prefetch(r + up);
        __builtin_prefetch(r + up + 1);
      }
  };
  for (size_t b = 0; b < std::min<size_t>(blocks, kAhead); ++b) cells(b);
  for (size_t b = 0; b < blocks; ++b) {
    if (b + kAhead < blocks) cells(b + kAhead);
    const Block& c = ring[b % (kAhead + 1)];
    if (!c.ok) [[unlikely]] {
      for (size_t k = 4 * b; k < 4 * b + 4; ++k) one(k);
      continue;
    }
    for (int l = 0; l < 4; ++l) {
      const size_t k = 4 * b + l, node = static_cast<size_t>(c.node[l]);
      const float* const r[4] = {rec[node].v, rec[node + 1].v, rec[node + up].v, rec[node + up + 1].v};
      const __m256d w[4] = {_mm256_broadcast_sd(&c.w[0][l]), _mm256_broadcast_sd(&c.w[1][l]),
                            _mm256_broadcast_sd(&c.w[2][l]), _mm256_broadcast_sd(&c.w[3][l])};
      sum_put_avx<First, Count>(r, w, o, k);
    }
  }
  for (size_t k = 4 * blocks; k < n; ++k) one(k);
}
#endif

// n directions of (n,3) row-major dirs in either mode, into o.
template <int First, int Count>
void record_batch(const GridLookup& g, const NodeRecord* rec, Interpolation mode, const double* dirs, size_t n,
                  const BatchOut<First, Count>& o) {
  auto store = [&o](size_t k, const double* v) { o.put(k, v); };
  if (mode != Interpolation::bilinear) {
    double v[Count];
    for (size_t k = 0; k < n; ++k) {
      bicubic_values<First, Count>(g, rec, {dirs[3 * k], dirs[3 * k + 1], dirs[3 * k + 2]}, v);
      store(k, v);
    }
    return;
  }
#if FACETRAY_AVX_DISPATCH
  if (n == 1 && g.avx512()) {  // a single C API query: the single-query kernel
    double v[Count];
    record_values<First, Count>(g, rec, mode, {dirs[0], dirs[1], dirs[2]}, v);
    return o.put(0, v);
  }
  // Below two blocks the four-lane cells have nothing to gain.
  if (g.avx()) {
    if (n >= 8) return block_batch_avx<First, Count>(g, rec, dirs, n, o);
    return bilinear_batch_avx<First, Count>(g, rec, dirs, n, store);
  }
#endif
  bilinear_batch<cells::Sse2, First, Count>(g, rec, dirs, n, store);
}

Wrench wrench_of(const double* v) { return {{v[0], v[1], v[2]}, {v[3], v[4], v[5]}}; }

}  // namespace

Wrench Table::srp(const Eigen::Vector3d& dir) const {
  double v[6];
  record_values<NodeRecord::kSrp, 6>(lookup_, records_.data(), interpolation_, dir, v);
  return wrench_of(v);
}

Wrench Table::drag(const Eigen::Vector3d& dir) const {
  double v[6];
  record_values<NodeRecord::kDrag, 6>(lookup_, records_.data(), interpolation_, dir, v);
  return wrench_of(v);
}

double Table::lit_area(const Eigen::Vector3d& dir) const {
  double v;
  record_values<NodeRecord::kLitArea, 1>(lookup_, records_.data(), interpolation_, dir, &v);
  return v;
}

SrpDrag Table::srp_drag(const Eigen::Vector3d& dir) const {
  double v[13];
  record_values<0, 13>(lookup_, records_.data(), interpolation_, dir, v);
  return {wrench_of(v), wrench_of(v + 6), v[12]};
}

void Table::wrench_batch(bool drag, const double* dirs, size_t n, double* force, double* torque) const {
  const NodeRecord* rec = records_.data();
  if (drag) record_batch<NodeRecord::kDrag, 6>(lookup_, rec, interpolation_, dirs, n, {{force, torque}, nullptr});
  else record_batch<NodeRecord::kSrp, 6>(lookup_, rec, interpolation_, dirs, n, {{force, torque}, nullptr});
}

void Table::srp_drag_batch(const double* dirs, size_t n, double* srp_force, double* srp_torque, double* drag_force,
                           double* drag_torque, double* lit_area) const {
  record_batch<0, 13>(lookup_, records_.data(), interpolation_, dirs, n,
                      {{srp_force, srp_torque, drag_force, drag_torque}, lit_area});
}

void Table::sample(const Eigen::Vector3d& dir, const size_t* planes, int count, double* out) const {
  Stencil s;
  if (!stencil(lookup_, interpolation_, dir, s)) {
    std::fill(out, out + count, kNaN);
    return;
  }
  const float* v = data_.values.data();
  for (int c = 0; c < count; ++c) {
    const float* p = v + planes[c];
    if (s.size == 4) {  // bilinear, summed as cell_values sums the records
      out[c] = (s.weight[0] * p[s.node[0]] + s.weight[1] * p[s.node[1]]) +
               (s.weight[2] * p[s.node[2]] + s.weight[3] * p[s.node[3]]);
      continue;
    }
    double sum = 0.0;
    for (int k = 0; k < s.size; ++k) sum += s.weight[k] * p[s.node[k]];
    out[c] = sum;
  }
}

}  // namespace facetray
