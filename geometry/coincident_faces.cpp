// Coincident faces (geometry/coincident_faces.hpp): plane clusters by hashing, then exact overlap areas in each
// plane by clipping one triangle against the other.
#include "geometry/coincident_faces.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "geometry/mesh_checks.hpp"

namespace facetray {
namespace {

struct Key {
  int64_t a, b, c, d;
  bool operator==(const Key&) const = default;
};
struct KeyHash {
  size_t operator()(const Key& k) const {
    return size_t(uint64_t(k.a) * 73856093ULL ^ uint64_t(k.b) * 19349663ULL ^ uint64_t(k.c) * 83492791ULL ^
                  uint64_t(k.d) * 2654435761ULL);  // unsigned: wraps, never overflows
  }
};

using P2 = Eigen::Vector2d;

double cross2(const P2& a, const P2& b) { return a.x() * b.y() - a.y() * b.x(); }

double polygon_area(const std::vector<P2>& p) {
  double s = 0;
  for (size_t i = 0; i < p.size(); ++i) s += cross2(p[i], p[(i + 1) % p.size()]);
  return 0.5 * std::abs(s);
}

// Area of the intersection of two triangles in the plane: A clipped by B's three edges (Sutherland-Hodgman).
double overlap_area(std::array<P2, 3> a, std::array<P2, 3> b) {
  if (cross2(b[1] - b[0], b[2] - b[0]) < 0) std::swap(b[1], b[2]);
  std::vector<P2> poly(a.begin(), a.end()), next;
  for (int e = 0; e < 3 && !poly.empty(); ++e) {
    const P2 p = b[e], q = b[(e + 1) % 3], dir = q - p;
    next.clear();
    for (size_t i = 0; i < poly.size(); ++i) {
      const P2& u = poly[i];
      const P2& v = poly[(i + 1) % poly.size()];
      const double su = cross2(dir, u - p), sv = cross2(dir, v - p);
      if (su >= 0) next.push_back(u);
      if ((su >= 0) != (sv >= 0)) next.push_back(u + (v - u) * (su / (su - sv)));
    }
    poly.swap(next);
  }
  return poly.size() < 3 ? 0.0 : polygon_area(poly);
}

// Shell index of every triangle, per component, from the same welding the mesh checks use.
std::vector<uint32_t> shells_of(const Geometry& g, std::vector<uint32_t>& shell_count) {
  std::vector<uint32_t> shell(g.size(), 0);
  shell_count.assign(g.components.size(), 0);
  for (size_t ci = 0; ci < g.components.size(); ++ci) {
    const ComponentInfo& c = g.components[ci];
    if (c.triangle_count == 0) continue;
    uint32_t lo = UINT32_MAX, hi = 0;
    for (uint32_t t = c.first_triangle; t < c.first_triangle + c.triangle_count; ++t)
      for (uint32_t v : g.triangles[t]) lo = std::min(lo, v), hi = std::max(hi, v);
    const std::vector<Eigen::Vector3d> verts(g.vertices.begin() + lo, g.vertices.begin() + hi + 1);
    std::vector<std::array<uint32_t, 3>> tris;
    for (uint32_t t = c.first_triangle; t < c.first_triangle + c.triangle_count; ++t)
      tris.push_back({g.triangles[t][0] - lo, g.triangles[t][1] - lo, g.triangles[t][2] - lo});
    Eigen::AlignedBox3d box;
    for (const auto& v : verts) box.extend(v);
    const auto weld = checks::weld_vertices(verts, checks::kWeldRelativeTolerance * box.diagonal().norm());
    const checks::SurfaceCheck k = checks::check_surface(verts, weld, tris);
    shell_count[ci] = k.shells;
    for (uint32_t i = 0; i < c.triangle_count; ++i) shell[c.first_triangle + i] = k.shell[i];
  }
  return shell;
}

}  // namespace

CoincidenceReport find_coincident_faces(const Geometry& g) {
  CoincidenceReport out;
  out.components.resize(g.components.size());
  const size_t n = g.size();
  if (n == 0) return out;
  const double dist_tol = kCoincidentRelativeDistance * g.bbox().diagonal().norm();
  const double cos_tol = std::cos(kCoincidentAngle);
  // A fixed generic direction picks each plane's canonical sign; queries try both signs, so a normal nearly
  // perpendicular to it is still found.
  const Eigen::Vector3d g0 = Eigen::Vector3d(1.0, 1.618034, 2.718282).normalized();
  std::vector<Eigen::Vector3d> cn(n);
  std::vector<double> cd(n);
  auto key_of = [&](const Eigen::Vector3d& nn, double d) {
    return Key{int64_t(std::floor(nn.x() / kCoincidentAngle)), int64_t(std::floor(nn.y() / kCoincidentAngle)),
               int64_t(std::floor(nn.z() / kCoincidentAngle)), int64_t(std::floor(d / dist_tol))};
  };
  std::unordered_map<Key, std::vector<uint32_t>, KeyHash> cells;
  cells.reserve(n);
  for (uint32_t t = 0; t < n; ++t) {
    const Eigen::Vector3d nt = g.normal(t);
    const Eigen::Vector3d nn = nt.dot(g0) < 0 ? Eigen::Vector3d(-nt) : nt;
    cn[t] = nn;
    cd[t] = nn.dot(g.vertices[g.triangles[t][0]]);
    cells[key_of(nn, cd[t])].push_back(t);
  }

  // Union the triangles of neighbouring cells (either sign) into plane clusters.
  std::vector<uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& [k, list] : cells) {
    for (size_t i = 1; i < list.size(); ++i) parent[find(list[i])] = find(list[0]);
    for (int sign : {1, -1}) {
      const uint32_t t = list[0];
      const Key q = key_of(sign * cn[t], sign * cd[t]);
      for (int64_t da = -1; da <= 1; ++da)
        for (int64_t db = -1; db <= 1; ++db)
          for (int64_t dc = -1; dc <= 1; ++dc)
            for (int64_t dd = -1; dd <= 1; ++dd) {
              auto it = cells.find({q.a + da, q.b + db, q.c + dc, q.d + dd});
              if (it != cells.end() && !(it->first == k)) parent[find(it->second[0])] = find(t);
            }
    }
  }
  std::unordered_map<uint32_t, std::vector<uint32_t>> clusters;
  for (uint32_t t = 0; t < n; ++t) clusters[find(t)].push_back(t);

  std::vector<uint32_t> shell_count;
  const std::vector<uint32_t> shell = shells_of(g, shell_count);
  std::vector<double> covered(n, 0.0);
  // Coverage of a triangle by each other shell apart: two copies of one half must not make a whole.
  std::vector<uint64_t> shell_base(g.components.size() + 1, 0);
  for (size_t c = 0; c < g.components.size(); ++c) shell_base[c + 1] = shell_base[c] + shell_count[c];
  std::unordered_map<uint64_t, double> by_shell;  // (triangle << 32 | other shell) -> overlap area

  for (auto& [root, members] : clusters) {
    if (members.size() < 2) continue;
    // In-plane coordinates of the cluster, then a sweep along x over the triangles' 2D bounding boxes.
    Eigen::Vector3d u, w;
    const Eigen::Vector3d& nn = cn[members[0]];
    u = (std::abs(nn.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY()).cross(nn).normalized();
    w = nn.cross(u);
    struct Flat {
      std::array<P2, 3> p;
      double x0, x1, y0, y1;
      Eigen::Vector3d n;  // the triangle's own normal (Geometry computes it), once per triangle, not per pair
      double area;
      uint32_t t;
    };
    std::vector<Flat> flat;
    for (uint32_t t : members) {
      Flat f;
      f.t = t;
      f.n = g.normal(t);
      f.area = g.area(t);
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d& v = g.vertices[g.triangles[t][k]];
        f.p[k] = {v.dot(u), v.dot(w)};
      }
      f.x0 = std::min({f.p[0].x(), f.p[1].x(), f.p[2].x()});
      f.x1 = std::max({f.p[0].x(), f.p[1].x(), f.p[2].x()});
      f.y0 = std::min({f.p[0].y(), f.p[1].y(), f.p[2].y()});
      f.y1 = std::max({f.p[0].y(), f.p[1].y(), f.p[2].y()});
      flat.push_back(f);
    }
    std::sort(flat.begin(), flat.end(), [](const Flat& a, const Flat& b) { return a.x0 < b.x0 || (a.x0 == b.x0 && a.t < b.t); });
    std::vector<size_t> active;
    for (size_t i = 0; i < flat.size(); ++i) {
      const Flat& a = flat[i];
      std::erase_if(active, [&](size_t j) { return flat[j].x1 <= a.x0; });
      for (size_t j : active) {
        const Flat& b = flat[j];
        if (b.y1 <= a.y0 || a.y1 <= b.y0) continue;
        const double cosang = a.n.dot(b.n);
        if (std::abs(cosang) < cos_tol) continue;
        bool in_plane = true;  // b's corners on a's plane: an offset compared at the origin would scale with |x|
        for (uint32_t v : g.triangles[b.t])
          in_plane = in_plane && std::abs(a.n.dot(g.vertices[v] - g.vertices[g.triangles[a.t][0]])) <= dist_tol;
        if (!in_plane) continue;
        const double area = overlap_area(a.p, b.p);
        if (!(area > 1e-6 * std::min(a.area, b.area))) continue;  // sharing an edge is no overlap
        ++out.pairs;
        out.pair_list.push_back({std::min(a.t, b.t), std::max(a.t, b.t)});
        const uint32_t ca = g.component(a.t), cb = g.component(b.t);
        auto count = [&](ComponentCoincidence& r) {
          ++r.coincident_pairs;
          r.cross_component_pairs += ca != cb;
          r.opposed_pairs += cosang < 0;
        };
        count(out.components[ca]);
        if (cb != ca) count(out.components[cb]);  // a pair inside one component counts once there
        for (uint32_t t : {a.t, b.t}) {
          covered[t] += area;
          const uint32_t other = t == a.t ? b.t : a.t;
          const uint64_t other_shell = shell_base[g.component(other)] + shell[other];
          if (other_shell != shell_base[g.component(t)] + shell[t]) by_shell[uint64_t(t) << 32 | other_shell] += area;
        }
      }
      active.push_back(i);
    }
  }

  std::vector<double> covered_by_other_shell(n, 0.0);  // by the one other shell that covers it most
  for (const auto& [key, area] : by_shell) {
    double& c = covered_by_other_shell[key >> 32];
    c = std::max(c, area);
  }
  std::vector<std::unordered_map<uint32_t, std::pair<double, double>>> shell_area(g.components.size());
  for (uint32_t t = 0; t < n; ++t) {
    const uint32_t c = g.component(t);
    const double area = g.area(t);
    out.components[c].coincident_area += std::min(covered[t], area);
    auto& s = shell_area[c][shell[t]];
    s.first += area;
    s.second += std::min(covered_by_other_shell[t], area);
  }
  for (size_t c = 0; c < g.components.size(); ++c) {
    out.components[c].shells = shell_count[c];
    for (const auto& [id, a] : shell_area[c]) out.components[c].duplicated_shells += a.second >= 0.99 * a.first;
  }
  return out;
}

}  // namespace facetray
