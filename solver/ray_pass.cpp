// The pixel-array ray pass: coherent 16-ray packets over a fixed tiling (packets outside the model's footprint
// left out), the hits each method needs collected by a context filter (every hit along the ray, or the first
// surface layer), and adaptive refinement of the pixels where the pattern of what the rays meet changes.
#include "solver/ray_pass.hpp"

#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include <memory>
#include <mutex>

#include "solver/drag_rate.hpp"
#include "solver/exposed_sides.hpp"
#include "solver/footprint.hpp"
#include "solver/light_chains.hpp"
#include "solver/ray_frame.hpp"

namespace facetray {
namespace {

using rays::Cell;
using rays::Frame;
using rays::RayHits;
using rays::mix;

// Coarse normal class (cube-map face x 8 x 8, ~11 deg) so a crease in a shadowed surface counts as an edge.
uint32_t normal_bucket(const Eigen::Vector3d& n) { return cube_map_bin(n, 8); }

// One ray's shadow signature and integrand (per unit projected area) from its hit list. Signature 0 means no
// exposed side lies behind the lit surface: the ray's values are all zero and are not written.
//
// The rules (docs/solver.md, "Stacks, coincident faces and edges"), for hits sorted by distance:
// - Hits within Frame::layer_t of the first hit of their layer lie on one surface layer: coincident faces.
// - In a layer, hits on a triangle edge of one component and one side are one crossing of that surface (the
//   neighbour across the edge reports it too); every other hit is a distinct face.
// - The first layer stops the ray, whichever side it shows. Of its faces, the exposed side facing dir of the
//   lowest triangle index takes the light: the model's order decides between coincident faces, never float
//   noise in t. Every other exposed side facing dir that the ray crosses is in shadow and is subtracted.
// - A side seen edge-on (n . dir = 0) has no projected area: it blocks but has nothing to subtract.
struct Evaluator {
  const Geometry& g;
  const physics::DragEnvironment& env;
  const Frame& f;
  bool basis;
  int k;
  bool thermal;                 // some material re-emits (side_emission is then looked up per side)
  const LightChains* chains;    // first_hit only: follow the lit side's light on; nullptr = the classic law
  const RateLayout* rate;       // rate terms beside the drag (solver/drag_rate.hpp); nullptr = none

  Emission emission(uint32_t prim, bool front) const { return thermal ? side_emission(g, prim, front) : Emission{}; }

  uint64_t operator()(RayHits& r, const Eigen::Vector3d& origin, double* vals) const {
    auto& h = r.h;
    if (h.size() < 2) return 0;
    for (const auto& x : h)  // the vertices behind each hit's normal, fetched while the hits are sorted
      for (uint32_t v : g.triangles[x.prim]) __builtin_prefetch(&g.vertices[v]);
    std::sort(h.begin(), h.end(), [](auto& a, auto& b) { return a.t < b.t || (a.t == b.t && a.prim < b.prim); });
    uint64_t sig = 0;
    bool lit_taken = false;
    for (size_t begin = 0; begin < h.size();) {
      size_t end = begin + 1;
      while (end < h.size() && double(h[end].t) - double(h[begin].t) < f.layer_t) ++end;
      // Model order inside a layer: which face takes the light, and which edge hit stands for its surface.
      if (end - begin > 1)
        std::sort(h.begin() + begin, h.begin() + end, [](auto& a, auto& b) { return a.prim < b.prim; });
      for (size_t i = begin; i < end; ++i) {
        // Embree may report one triangle twice (it can sit in two BVH leaves): one triangle, one crossing.
        if (i > begin && h[i].prim == h[i - 1].prim) continue;
        const uint32_t prim = h[i].prim;
        const Eigen::Vector3d nw = g.normal(prim);
        const double c = nw.dot(f.dir);
        const bool front = c > 0.0;  // the ray (travelling along -dir) hits the side whose normal faces dir
        if (h[i].edge && merged_with_earlier(h, begin, i, front)) continue;
        if (c == 0.0 || !(front ? front_exposed(g, prim) : back_exposed(g, prim))) continue;
        if (begin == 0 && !lit_taken) {
          lit_taken = true;  // the exact sum already has the lit face right
          continue;
        }
        if (sig == 0) std::fill(vals, vals + k, 0.0);
        const Eigen::Vector3d n = front ? nw : Eigen::Vector3d(-nw);
        const uint16_t mat = front ? g.front_material[prim] : g.back_material(prim);
        const double cs = std::max(std::abs(c), 1e-6);  // grazing: cap 1/c so one ray cannot blow up the sum
        const Eigen::Vector3d arm = origin - double(h[i].t) * f.dir - g.spec.reference_point;
        add_side(vals, basis, f.dir, n, cs, 1.0 / cs, arm, g.spec.materials[mat], mat, env, 1.0,
                 emission(prim, front));
        if (rate) add_rate_point(vals, *rate, env, g.spec.materials[mat], f.dir, n, 1.0 / cs, arm, 2 * prim + !front);
        // |1 keeps a shadowed ray's signature nonzero, so 0 always means "nothing behind the lit surface".
        sig = mix(sig ^ (uint64_t(g.component(prim)) << 40) ^ (uint64_t(mat) << 24) ^ normal_bucket(n)) | 1;
      }
      begin = end;
    }
    return sig;
  }

  // The first-hit method's ray: the first layer only (hits farther than a layer behind the nearest were met before
  // it, in traversal order, and are dropped). Its lit face is the one the rules above light; the ray's values are
  // that face's laws per unit projected area. Signature 0: a miss; kBlocked: stopped by a side that takes no light.
  static constexpr uint64_t kBlocked = 2;
  uint64_t first_hit(RayHits& r, const Eigen::Vector3d& origin, double* vals, uint64_t key, double cell_area,
                     uint64_t& secondary) const {
    auto& h = r.h;
    if (h.empty()) return 0;
    float nearest = h[0].t;
    for (const auto& x : h) nearest = std::min(nearest, x.t);
    int lit = -1;
    bool front = true;
    Eigen::Vector3d lit_normal = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < h.size(); ++i) {
      if (!(double(h[i].t) - double(nearest) < f.layer_t)) continue;
      const uint32_t prim = h[i].prim;
      if (lit >= 0 && prim >= h[size_t(lit)].prim) continue;  // model order decides between coincident faces
      const Eigen::Vector3d nw = g.normal(prim);
      const double c = nw.dot(f.dir);
      const bool fr = c > 0.0;
      if (c == 0.0 || !(fr ? front_exposed(g, prim) : back_exposed(g, prim))) continue;
      lit = int(i);
      front = fr;
      lit_normal = nw;
    }
    std::fill(vals, vals + k, 0.0);
    if (lit < 0) return kBlocked;
    const uint32_t prim = h[size_t(lit)].prim;
    const Eigen::Vector3d& nw = lit_normal;
    const Eigen::Vector3d n = front ? nw : Eigen::Vector3d(-nw);
    const uint16_t mat = front ? g.front_material[prim] : g.back_material(prim);
    const double cs = std::max(std::abs(nw.dot(f.dir)), 1e-6);  // grazing: cap 1/c as the correction does
    const Eigen::Vector3d arm = origin - double(h[size_t(lit)].t) * f.dir - g.spec.reference_point;
    const Emission e = emission(prim, front);
    add_side(vals, basis, f.dir, n, cs, 1.0 / cs, arm, g.spec.materials[mat], mat, env, 1.0, e);
    if (rate) add_rate_point(vals, *rate, env, g.spec.materials[mat], f.dir, n, 1.0 / cs, arm, 2 * prim + !front);
    const uint64_t sig = mix((uint64_t(g.component(prim)) << 40) ^ (uint64_t(mat) << 24) ^ normal_bucket(n));
    if (!chains) return sig | 1;
    // Where the reflected image changes (the specular path meets another part) is an edge to refine too.
    const uint64_t chain = chains->trace(arm + g.spec.reference_point, n, g.spec.materials[mat], e, f.dir,
                                         mix(f.seed ^ key ^ 0xc4a1b5ULL), cell_area, vals, secondary);
    return mix(sig ^ chain) | 1;
  }

  // An edge hit whose layer already holds an edge hit of the same component and side: the same crossing.
  bool merged_with_earlier(const std::vector<rays::HitRecord>& h, size_t begin, size_t i, bool front) const {
    for (size_t j = begin; j < i; ++j)
      if (h[j].edge && g.component(h[j].prim) == g.component(h[i].prim) &&
          (g.normal(h[j].prim).dot(f.dir) > 0.0) == front)
        return true;
    return false;
  }
};

// Casts up to 16 cells as one coherent packet; fills one signature per cell, and k values where it is nonzero.
// `deepest` keeps the most hits any one ray had.
void cast_cells(RTCScene scene, const Frame& f, const Evaluator& eval, RayMethod method, bool jitter,
                const Cell* cells, int count, uint64_t* sig, double* vals, uint32_t& deepest, uint64_t& secondary) {
  // Per thread, reused: a hit list keeps its capacity, so deep stacks do not allocate per packet.
  thread_local std::array<RayHits, 16> hits;
  std::array<Eigen::Vector3d, 16> origin;
  if (method == RayMethod::first_hit) {
    rays::cast_first_layer(scene, f, cells, count, jitter, hits.data(), origin.data());
    for (int l = 0; l < count; ++l)  // as below: the normals come from the vertices
      for (const auto& h : hits[l].h) __builtin_prefetch(&eval.g.triangles[h.prim]);
    for (int l = 0; l < count; ++l) {
      deepest = std::max(deepest, uint32_t(hits[l].h.size()));
      sig[l] = eval.first_hit(hits[l], origin[l], vals + size_t(l) * eval.k, cells[l].key,
                              cells[l].size * cells[l].size, secondary);
    }
    return;
  }
  rays::cast_all_hits(scene, f, cells, count, jitter, hits.data(), origin.data());
  // Normals are computed from the vertices (Geometry::normal): start fetching the packet's triangles before the
  // first ray is evaluated, so the loads overlap the evaluation instead of stalling it.
  for (int l = 0; l < count; ++l)
    if (hits[l].h.size() >= 2)
      for (const auto& h : hits[l].h) __builtin_prefetch(&eval.g.triangles[h.prim]);
  for (int l = 0; l < count; ++l) {
    deepest = std::max(deepest, uint32_t(hits[l].h.size()));
    sig[l] = eval(hits[l], origin[l], vals + size_t(l) * eval.k);
  }
}

// Fewer packets to cast than this: the pass runs on the calling thread.
constexpr size_t kParallelPackets = 64;

// Values of a cell for the sums: its stored ones, or zeros where its signature says nothing was written.
const double* values_of(uint64_t sig, const double* stored, const double* zeros) { return sig ? stored : zeros; }

// Error model for a boundary cell: the true split of its area between the two sides of an edge is unknown to
// within half the cell, so its contribution is uncertain by half the cell area times the integrand jump.
void add_boundary_error(RayPassResult& r, double area, const double* a, const double* b) {
  auto jump = [&](int at) {
    return Eigen::Vector3d(a[at] - b[at], a[at + 1] - b[at + 1], a[at + 2] - b[at + 2]).norm() * 0.5 * area;
  };
  auto sq = [](double x) { return x * x; };
  r.var_srp_force += sq(jump(Accumulator::kSrpF));
  r.var_srp_torque += sq(jump(Accumulator::kSrpT));
  r.var_drag_force += sq(jump(Accumulator::kDragF));
  r.var_drag_torque += sq(jump(Accumulator::kDragT));
}

// One tile's results between and after the two phases.
struct TileOut {
  std::vector<double> vals;  // k values of each phase-1 pixel with a nonzero signature, in slot order
  std::vector<double> acc;
  RayPassResult err;
  uint64_t rays = 0;
  uint64_t secondary = 0;  // rays of the light chains (LightChains::trace)
  uint32_t deepest = 0;
};

// Per-direction pixel arrays, reused across directions: allocating and faulting in fresh pages each time costs
// more than the rays at fine pixels (docs/performance-findings.md, F3). Not thread_local: nested TBB may run a second
// ray pass on the same thread.
struct PixelArrays {
  std::vector<uint64_t> sig;
  std::vector<uint32_t> slot;  // where sig != 0: index of the pixel's values in its tile's list (never cleared)
  std::vector<uint8_t> cast;
  std::vector<uint8_t> packets;  // Footprint::mask
  size_t bytes() const { return sig.capacity() * 8 + slot.capacity() * 4 + cast.capacity() + packets.capacity(); }
};

class PixelPool {
 public:
  std::unique_ptr<PixelArrays> take() {
    std::lock_guard<std::mutex> lock(m_);
    if (free_.empty()) return std::make_unique<PixelArrays>();
    auto a = std::move(free_.back());
    free_.pop_back();
    return a;
  }
  void give(std::unique_ptr<PixelArrays> a) {
    if (a->bytes() > kKeepBytes) return;  // a huge one-off (tolerance search at fine pixels) is freed at once
    std::lock_guard<std::mutex> lock(m_);
    if (free_.size() < kKeep) free_.push_back(std::move(a));
  }

 private:
  static constexpr size_t kKeep = 64, kKeepBytes = size_t(256) << 20;
  std::mutex m_;
  std::vector<std::unique_ptr<PixelArrays>> free_;
};

PixelPool& pool() {
  static PixelPool p;
  return p;
}

}  // namespace

size_t ray_pass_bytes(double radius, double pixel, int k) {
  const double n = std::max(1.0, std::ceil(2.0 * (radius * (1.0 + 1e-6) + 1e-9) / pixel));
  return size_t(std::min(n * n * ray_pass_bytes_per_pixel(k), 1e19));  // values of every pixel: the worst case
}

RayPassResult ray_pass(const RayPassInput& in) {
  const Scene& scene = *in.scene;
  const Geometry& g = scene.geometry();
  const int k = Accumulator::size(in.basis, g.spec.materials.size()) + (in.rate ? in.rate->slots() : 0);

  const Frame f = rays::make_frame(scene, in.dir, in.pixel, in.seed);
  const Evaluator eval{g, *in.env, f, in.basis, k, in.thermal,
                       in.method == RayMethod::first_hit ? in.chains : nullptr,
                       in.rate && in.rate->any() ? in.rate : nullptr};
  const int n = f.n;
  const size_t tiles = size_t(f.tiles_x) * f.tiles_x;
  std::unique_ptr<PixelArrays> arrays = pool().take();
  std::vector<uint64_t>& sig = arrays->sig;
  std::vector<uint32_t>& slot = arrays->slot;
  std::vector<uint8_t>& cast = arrays->cast;
  const uint8_t* mask = nullptr;
  if (in.footprint) {
    in.footprint->mask(f, arrays->packets);
    mask = arrays->packets.data();
  }
  sig.assign(size_t(n) * n, 0);
  cast.assign(size_t(n) * n, 0);
  slot.resize(size_t(n) * n);
  const std::vector<double> zeros(k, 0.0);
  const double p = in.pixel;

  // Fresh per pass, not pooled: pooled value lists keep, tile by tile, the largest any pass ever stored, which on
  // a 1M-triangle table build held 8 MB more at the peak than one pass needs (docs/performance.md, section 5).
  std::vector<TileOut> out(tiles);

  // Phase 1: one ray per pixel, in 4x4 pixel packets.
  auto phase1 = [&](size_t t) {
    uint64_t s[16];
    thread_local std::vector<double> v;
    v.resize(16 * size_t(k));
    rays::for_each_packet(f, t, mask, [&](const Cell* cells, const int* idx, int count) {
      cast_cells(scene.get(), f, eval, in.method, in.jitter, cells, count, s, v.data(), out[t].deepest,
                 out[t].secondary);
      out[t].rays += count;
      for (int l = 0; l < count; ++l) {
        sig[idx[l]] = s[l];
        cast[idx[l]] = 1;
        if (s[l] == 0) continue;  // most rays have nothing shadowed: store values only for the rest
        slot[idx[l]] = uint32_t(out[t].vals.size() / size_t(k));
        out[t].vals.insert(out[t].vals.end(), v.data() + size_t(l) * k, v.data() + size_t(l + 1) * k);
      }
    });
  };

  // A phase-1 pixel's values, from the list of the tile that holds it (zeros when nothing was shadowed).
  auto pixel_values = [&](int i, int j) -> const double* {
    const size_t id = size_t(j) * n + i;
    if (sig[id] == 0) return zeros.data();
    const size_t t = size_t(j / rays::kTile) * size_t(f.tiles_x) + size_t(i / rays::kTile);
    return out[t].vals.data() + size_t(slot[id]) * k;
  };

  // Phase 2: a pixel whose 8 neighbours disagree among themselves is split 2x2, recursively where the sub-cells
  // still disagree. The decision never looks at the pixel's own sample: a sample that decided to stop refining
  // would otherwise become the estimate of its own cell, conditioned toward its neighbours (docs/solver.md).
  auto phase2 = [&](size_t t) {
    TileOut& o = out[t];
    o.acc.assign(k, 0.0);
    // Every phase-1 value of the tile, in slot order (contiguous); a pixel that splits takes its own back below.
    for (size_t at = 0; at < o.vals.size(); at += size_t(k))
      for (int m = 0; m < k; ++m) o.acc[m] += o.vals[at + m];
    for (int m = 0; m < k; ++m) o.acc[m] *= p * p;
    // A tile that cast nothing lies outside the disc or the footprint: nothing there can be hit, so its pixels
    // hold exact zeros and no edge (the edge of a neighbour's hit lies inside that neighbour).
    if (o.rays == 0) return;
    const int ti = int(t % size_t(f.tiles_x)) * rays::kTile, tj = int(t / size_t(f.tiles_x)) * rays::kTile;
    const size_t packets_x = size_t(rays::packets_per_side(f));
    std::vector<Cell> level;
    for (int j = tj; j < std::min(n, tj + rays::kTile); ++j)
      for (int i = ti; i < std::min(n, ti + rays::kTile); ++i) {
        const size_t id = size_t(j) * n + i;
        if (mask && !mask[size_t(j / 4) * packets_x + size_t(i / 4)]) continue;  // as an empty tile
        const uint64_t s0 = sig[id];
        if (i > 0 && j > 0 && i + 1 < n && j + 1 < n) {
          // Fast path: inside a surface or empty space all eight neighbours agree, so no split and no edge.
          const uint64_t *up = &sig[id - n], *mid = &sig[id], *dn = &sig[id + n];
          if (up[-1] == s0 && up[0] == s0 && up[1] == s0 && mid[-1] == s0 && mid[1] == s0 && dn[-1] == s0 &&
              dn[0] == s0 && dn[1] == s0) {
            continue;  // its values are in the tile's sum already
          }
        }
        int other_i = -1, other_j = -1, first = -1;
        bool split = false;
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int ii = i + di, jj = j + dj;
            if (ii < 0 || jj < 0 || ii >= n || jj >= n || (di == 0 && dj == 0)) continue;
            const int nb = jj * n + ii;
            if (other_i < 0 && sig[nb] != s0) other_i = ii, other_j = jj;  // for an unsplit pixel's boundary error
            if (first < 0) first = nb;
            else if (sig[nb] != sig[first]) split = true;
          }
        if (split && in.max_depth > 0 && cast[id]) {
          if (s0 != 0) {  // its sample only decided the split: the sub-cells replace it in the sum
            const double* v = pixel_values(i, j);
            for (int m = 0; m < k; ++m) o.acc[m] -= v[m] * p * p;
          }
          const Cell c = rays::pixel_cell(f, i, j);
          for (int q = 0; q < 4; ++q)
            level.push_back({c.x + (q & 1) * p / 2, c.y + (q >> 1) * p / 2, p / 2, c.key | uint64_t(q + 1),
                             in.max_depth == 1});
          continue;
        }
        if (other_i >= 0) add_boundary_error(o.err, p * p, pixel_values(i, j), pixel_values(other_i, other_j));
      }
    std::vector<uint64_t> s;
    std::vector<double> v;
    for (int depth = 1; !level.empty(); ++depth) {
      s.resize(level.size());
      v.resize(level.size() * k);
      for (size_t c0 = 0; c0 < level.size(); c0 += 16) {
        const int count = int(std::min<size_t>(16, level.size() - c0));
        cast_cells(scene.get(), f, eval, in.method, in.jitter, level.data() + c0, count, s.data() + c0,
                   v.data() + c0 * k, o.deepest, o.secondary);
        o.rays += count;
      }
      std::vector<Cell> next;
      for (size_t c0 = 0; c0 < level.size(); c0 += 4) {
        const bool uniform = s[c0] == s[c0 + 1] && s[c0] == s[c0 + 2] && s[c0] == s[c0 + 3];
        if (!level[c0].leaf) {
          // These four samples only decide; the estimate comes from fresh samples, so it is not biased by them.
          const bool last = depth + 1 >= in.max_depth;
          for (int q = 0; q < 4; ++q) {
            const Cell& c = level[c0 + q];
            if (uniform) {
              next.push_back({c.x, c.y, c.size, c.key ^ (uint64_t(0xA5) << 50), true});
              continue;
            }
            const double h = c.size / 2;
            for (int r = 0; r < 4; ++r)
              next.push_back({c.x + (r & 1) * h, c.y + (r >> 1) * h, h,
                              (c.key << 3 | uint64_t(r + 1)) ^ (uint64_t(depth) << 58), last});
          }
          continue;
        }
        const double area = level[c0].size * level[c0].size;
        for (int q = 0; q < 4; ++q) {
          const double* vq = values_of(s[c0 + q], v.data() + (c0 + q) * k, zeros.data());
          if (s[c0 + q] != 0)
            for (int m = 0; m < k; ++m) o.acc[m] += vq[m] * area;
          if (uniform) continue;
          for (int r = 0; r < 4; ++r)
            if (s[c0 + r] != s[c0 + q]) {
              add_boundary_error(o.err, area, vq, values_of(s[c0 + r], v.data() + (c0 + r) * k, zeros.data()));
              break;
            }
        }
      }
      level.swap(next);
    }
  };

  // A pass of a few hundred rays is over before a second thread has woken: threads would only add their wait.
  size_t packets = size_t(rays::packets_per_side(f)) * size_t(rays::packets_per_side(f));
  if (mask) packets = size_t(std::count(arrays->packets.begin(), arrays->packets.end(), uint8_t(1)));
  if (in.parallel && tiles > 1 && packets >= kParallelPackets) {
    tbb::parallel_for(size_t(0), tiles, phase1);
    tbb::parallel_for(size_t(0), tiles, phase2);
  } else {
    for (size_t t = 0; t < tiles; ++t) phase1(t);
    for (size_t t = 0; t < tiles; ++t) phase2(t);
  }
  pool().give(std::move(arrays));

  RayPassResult r;
  r.sum.assign(k, 0.0);
  for (const TileOut& o : out) {  // fixed tile order: identical bits for any thread count
    for (int m = 0; m < k; ++m) r.sum[m] += o.acc[m];
    r.rays += o.rays;
    r.secondary_rays += o.secondary;
    r.deepest_stack = std::max(r.deepest_stack, o.deepest);
    r.var_srp_force += o.err.var_srp_force;
    r.var_srp_torque += o.err.var_srp_torque;
    r.var_drag_force += o.err.var_drag_force;
    r.var_drag_torque += o.err.var_drag_torque;
  }
  return r;
}

}  // namespace facetray
