// Mesh checks: welding, edge counts, per-shell winding orientation and its repair, the units sanity check.
#include "geometry/mesh_checks.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <unordered_map>

namespace facetray::checks {
namespace {

struct Cell {
  int64_t x, y, z;
  bool operator==(const Cell&) const = default;
};
struct CellHash {
  size_t operator()(const Cell& c) const {
    return static_cast<size_t>(c.x * 73856093LL) ^ static_cast<size_t>(c.y * 19349663LL) ^
           static_cast<size_t>(c.z * 83492791LL);
  }
};

// One undirected welded edge: how many triangles use it, and uses a->b minus uses b->a (a < b).
struct Edge {
  uint32_t count = 0;
  int32_t balance = 0;
  uint32_t t0 = 0, t1 = 0;  // the first two triangles using it
};

uint64_t edge_key(uint32_t a, uint32_t b) {
  return a < b ? (uint64_t(a) << 32) | b : (uint64_t(b) << 32) | a;
}
int edge_direction(uint32_t a, uint32_t b) { return a < b ? 1 : -1; }

struct UnionFind {
  std::vector<uint32_t> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(uint32_t a, uint32_t b) { parent[find(a)] = find(b); }
};

}  // namespace

std::vector<uint32_t> weld_vertices(const std::vector<Eigen::Vector3d>& vertices, double tolerance) {
  std::vector<uint32_t> rep(vertices.size());
  if (vertices.empty()) return rep;
  Eigen::Vector3d lo = vertices[0];
  for (const auto& v : vertices) lo = lo.cwiseMin(v);
  const bool exact = !(tolerance > 0.0);
  const double cell = exact ? 1.0 : tolerance;
  // Cells of size `tolerance`: any partner within tolerance lies in one of the 27 cells around a vertex.
  std::unordered_map<Cell, uint32_t, CellHash> head;  // cell -> newest representative in it
  std::vector<uint32_t> next(vertices.size(), UINT32_MAX);
  head.reserve(vertices.size());
  for (uint32_t i = 0; i < vertices.size(); ++i) {
    const Eigen::Vector3d q = (vertices[i] - lo) / cell;
    const Cell c{static_cast<int64_t>(std::floor(q.x())), static_cast<int64_t>(std::floor(q.y())),
                 static_cast<int64_t>(std::floor(q.z()))};
    uint32_t found = UINT32_MAX;
    for (int dx = -1; dx <= 1 && found == UINT32_MAX; ++dx)
      for (int dy = -1; dy <= 1 && found == UINT32_MAX; ++dy)
        for (int dz = -1; dz <= 1 && found == UINT32_MAX; ++dz) {
          if (exact && (dx || dy || dz)) continue;
          auto it = head.find({c.x + dx, c.y + dy, c.z + dz});
          for (uint32_t j = it == head.end() ? UINT32_MAX : it->second; j != UINT32_MAX; j = next[j]) {
            const double d = (vertices[j] - vertices[i]).cwiseAbs().maxCoeff();
            if (exact ? d == 0.0 : d <= tolerance) {
              found = j;
              break;
            }
          }
        }
    if (found != UINT32_MAX) {
      rep[i] = found;
    } else {
      rep[i] = i;
      auto [it, inserted] = head.try_emplace(c, i);
      if (!inserted) {
        next[i] = it->second;
        it->second = i;
      }
    }
  }
  return rep;
}

SurfaceCheck check_surface(const std::vector<Eigen::Vector3d>& vertices, const std::vector<uint32_t>& weld,
                           const std::vector<std::array<uint32_t, 3>>& triangles) {
  const size_t n = triangles.size();
  SurfaceCheck out;
  out.flip.assign(n, 0);
  out.two_sided.assign(n, 0);
  if (n == 0) {
    out.orientation = "open";
    return out;
  }
  auto corner = [&](size_t t, int k) { return weld[triangles[t][k]]; };

  std::unordered_map<uint64_t, Edge> edges;
  edges.reserve(3 * n / 2 + 1);
  UnionFind shells(n);
  for (uint32_t t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = corner(t, k), b = corner(t, (k + 1) % 3);
      Edge& e = edges[edge_key(a, b)];
      if (e.count == 0) e.t0 = t;
      else shells.unite(t, e.t0);
      if (e.count == 1) e.t1 = t;
      ++e.count;
      e.balance += edge_direction(a, b);
    }

  // Per shell: open edges and whether every edge is used equally often in both directions (a closed,
  // consistently wound surface, whose signed volume is then independent of the origin).
  std::vector<uint32_t> shell_of(n);
  std::unordered_map<uint32_t, uint32_t> shell_index;
  for (uint32_t t = 0; t < n; ++t) {
    auto [it, inserted] = shell_index.try_emplace(shells.find(t), static_cast<uint32_t>(shell_index.size()));
    shell_of[t] = it->second;
  }
  const size_t ns = shell_index.size();
  out.shells = static_cast<uint32_t>(ns);
  std::vector<uint64_t> shell_open(ns, 0), shell_unbalanced(ns, 0);
  for (const auto& [key, e] : edges) {
    const uint32_t s = shell_of[e.t0];
    if (e.count == 1) ++out.open_edges, ++shell_open[s];
    if (e.count > 2) ++out.nonmanifold_edges;
    if (e.balance != 0) ++shell_unbalanced[s];
  }

  // Orient every closed shell consistently by walking across its manifold edges; the seed keeps its winding.
  std::vector<uint8_t> state(n, 0), seen(n, 0);
  std::vector<uint32_t> stack;
  for (uint32_t seed = 0; seed < n; ++seed) {
    if (seen[seed] || shell_open[shell_of[seed]] || !shell_unbalanced[shell_of[seed]]) continue;
    seen[seed] = 1;
    stack.push_back(seed);
    while (!stack.empty()) {
      const uint32_t t = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = corner(t, k), b = corner(t, (k + 1) % 3);
        const Edge& e = edges[edge_key(a, b)];
        if (e.count != 2) continue;
        const uint32_t u = e.t0 == t ? e.t1 : e.t0;
        if (seen[u]) continue;
        // u must run the shared edge the other way round than t (after both flips).
        int du = 0;
        for (int m = 0; m < 3; ++m)
          if (edge_key(corner(u, m), corner(u, (m + 1) % 3)) == edge_key(a, b))
            du = edge_direction(corner(u, m), corner(u, (m + 1) % 3));
        state[u] = state[t] ^ static_cast<uint8_t>(du == edge_direction(a, b));
        seen[u] = 1;
        stack.push_back(u);
      }
    }
  }
  // Re-check the balance with those flips: a non-orientable or non-manifold tangle stays unresolved.
  std::vector<uint64_t> still_unbalanced(ns, 0);
  {
    std::unordered_map<uint64_t, int32_t> balance;
    for (uint32_t t = 0; t < n; ++t) {
      if (!shell_unbalanced[shell_of[t]] || shell_open[shell_of[t]]) continue;
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = corner(t, k), b = corner(t, (k + 1) % 3);
        balance[edge_key(a, b)] += (state[t] ? -1 : 1) * edge_direction(a, b);
      }
    }
    for (const auto& [key, b] : balance)
      if (b != 0) ++still_unbalanced[shell_of[edges[key].t0]];
  }

  // Signed volume per shell (divergence theorem), with the repaired winding, about the shell's first vertex.
  std::vector<double> volume(ns, 0.0);
  std::vector<Eigen::AlignedBox3d> box(ns);
  std::vector<Eigen::Vector3d> origin(ns);
  std::vector<uint8_t> has_origin(ns, 0);
  for (uint32_t t = 0; t < n; ++t) {
    const uint32_t s = shell_of[t];
    const Eigen::Vector3d& p0 = vertices[corner(t, 0)];
    if (!has_origin[s]) origin[s] = p0, has_origin[s] = 1;
    const Eigen::Vector3d a = p0 - origin[s], b = vertices[corner(t, 1)] - origin[s],
                          c = vertices[corner(t, 2)] - origin[s];
    volume[s] += (state[t] ? -1.0 : 1.0) * a.dot(b.cross(c)) / 6.0;
    for (int k = 0; k < 3; ++k) box[s].extend(vertices[corner(t, k)]);
  }

  std::vector<std::string> shell_orientation(ns);
  std::vector<uint8_t> shell_flip(ns, 0), shell_two_sided(ns, 0);
  for (size_t s = 0; s < ns; ++s) {
    const double d = box[s].diagonal().norm();
    const bool has_volume = std::abs(volume[s]) > 1e-10 * d * d * d;  // a doubled panel encloses nothing
    if (shell_open[s]) {
      shell_orientation[s] = "open";
      shell_two_sided[s] = 1;
      ++out.open_shells;
    } else if (!shell_unbalanced[s] && has_volume) {
      shell_orientation[s] = volume[s] > 0 ? "outward" : "inward";
      shell_flip[s] = volume[s] < 0;
      out.inward_shells += volume[s] < 0;
    } else {
      shell_orientation[s] = "mixed";
      if (shell_unbalanced[s] && !still_unbalanced[s] && has_volume) {
        shell_flip[s] = volume[s] < 0;
        ++out.reoriented_shells;
      } else {
        shell_two_sided[s] = 1;
        ++out.unresolved_shells;
      }
    }
  }
  for (uint32_t t = 0; t < n; ++t) {
    const uint32_t s = shell_of[t];
    out.two_sided[t] = shell_two_sided[s];
    if (!shell_two_sided[s]) out.flip[t] = state[t] ^ shell_flip[s];
  }
  out.orientation = combine_orientations(shell_orientation);
  out.shell = std::move(shell_of);
  return out;
}

std::string combine_orientations(const std::vector<std::string>& parts) {
  if (parts.empty()) return "open";
  bool all_out = true, all_in = true, any_open = false;
  for (const auto& p : parts) {
    all_out = all_out && p == "outward";
    all_in = all_in && p == "inward";
    any_open = any_open || p == "open";
  }
  if (all_out) return "outward";
  if (all_in) return "inward";
  if (any_open) return "open";
  return "mixed";
}

std::string units_warning(double d) {
  char size[64];
  std::snprintf(size, sizeof size, "%.6g m", d);
  if (d > 200.0)
    return std::string("bounding-box diagonal is ") + size +
           ": looks like millimetres read as metres? check `units`";
  if (d < 0.01)
    return std::string("bounding-box diagonal is ") + size +
           ": too small for a spacecraft (metres read as millimetres?) check `units`";
  return "";
}

}  // namespace facetray::checks
