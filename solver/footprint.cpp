// Conservative per-direction packet mask from cluster boxes (solver/footprint.hpp).
#include "solver/footprint.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace facetray {
namespace {

// 10 bits per axis interleaved: neighbours in space stay neighbours in the order, so a cluster's box is tight.
uint32_t spread_bits(uint32_t v) {
  v = (v | (v << 16)) & 0x030000FF;
  v = (v | (v << 8)) & 0x0300F00F;
  v = (v | (v << 4)) & 0x030C30C3;
  v = (v | (v << 2)) & 0x09249249;
  return v;
}

}  // namespace

Footprint::Footprint(const Geometry& g) {
  const size_t n = g.size();
  if (n == 0) return;
  const Eigen::AlignedBox3d box = g.bbox();
  const Eigen::Vector3d lo = box.min(), ext = (box.max() - box.min()).cwiseMax(1e-300);
  std::vector<uint32_t> code(n);
  for (size_t i = 0; i < n; ++i) {
    const auto& t = g.triangles[i];
    const Eigen::Vector3d c = (g.vertices[t[0]] + g.vertices[t[1]] + g.vertices[t[2]]) / 3.0;
    uint32_t q[3];
    for (int k = 0; k < 3; ++k) q[k] = uint32_t(std::clamp((c[k] - lo[k]) / ext[k] * 1023.0, 0.0, 1023.0));
    code[i] = spread_bits(q[0]) | spread_bits(q[1]) << 1 | spread_bits(q[2]) << 2;
  }
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return code[a] < code[b]; });
  const size_t m = (n + kClusterSize - 1) / kClusterSize;
  lo_.resize(m);
  hi_.resize(m);
  for (size_t c = 0; c < m; ++c) {
    Eigen::AlignedBox3d b;
    for (size_t i = c * kClusterSize; i < std::min(n, (c + 1) * kClusterSize); ++i)
      for (uint32_t v : g.triangles[order[i]]) b.extend(g.vertices[v]);
    lo_[c] = b.min();
    hi_[c] = b.max();
  }
  for (size_t c0 = 0; c0 < m; c0 += kGroupSize) {
    Eigen::AlignedBox3d b;
    for (size_t c = c0; c < std::min(m, c0 + kGroupSize); ++c) b.extend(lo_[c]).extend(hi_[c]);
    glo_.push_back(b.min());
    ghi_.push_back(b.max());
  }
}

void Footprint::mask(const rays::Frame& f, std::vector<uint8_t>& out) const {
  const int m = rays::packets_per_side(f);
  out.assign(size_t(m) * m, 0);
  const double block = 4.0 * f.pixel;
  // A margin of a thousandth of a pixel: float ray origins and Embree's robust test may reach a little outside.
  const double margin = 1e-3 * f.pixel + 1e-9 * f.radius;
  const Eigen::Vector3d c0 = f.origin0;
  const Eigen::Vector3d au = f.u.cwiseAbs(), aw = f.w.cwiseAbs();
  // The packets a box's shadow may touch: its shadow on the launch plane lies inside centre +- (|u| . half,
  // |w| . half). Returns false when it misses the square.
  auto rect = [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int& i0, int& i1, int& j0, int& j1) {
    const Eigen::Vector3d mid = 0.5 * (lo + hi) - c0, half = 0.5 * (hi - lo);
    const double cu = mid.dot(f.u), cw = mid.dot(f.w);
    const double hu = au.dot(half) + margin, hw = aw.dot(half) + margin;
    i0 = std::max(0, int(std::floor((cu - hu + f.half) / block)));
    i1 = std::min(m - 1, int(std::floor((cu + hu + f.half) / block)));
    j0 = std::max(0, int(std::floor((cw - hw + f.half) / block)));
    j1 = std::min(m - 1, int(std::floor((cw + hw + f.half) / block)));
    return i0 <= i1 && j0 <= j1;
  };
  auto fill = [&](int i0, int i1, int j0, int j1) {
    for (int j = j0; j <= j1; ++j) std::fill(out.begin() + size_t(j) * m + i0, out.begin() + size_t(j) * m + i1 + 1, 1);
  };
  for (size_t g = 0; g < glo_.size(); ++g) {
    int i0, i1, j0, j1;
    if (!rect(glo_[g], ghi_[g], i0, i1, j0, j1)) continue;
    // A group whose shadow spans at most 2 x 2 packets, or any group on a coarse grid (at most 16 x 16
    // packets, where a few sky packets cost less than projecting every cluster): the group's box alone.
    if (m <= 16 || (i1 - i0 + 1) * (j1 - j0 + 1) <= 4) {
      fill(i0, i1, j0, j1);
      continue;
    }
    for (size_t c = g * kGroupSize; c < std::min(lo_.size(), (g + 1) * kGroupSize); ++c)
      if (rect(lo_[c], hi_[c], i0, i1, j0, j1)) fill(i0, i1, j0, j1);
  }
}

}  // namespace facetray
