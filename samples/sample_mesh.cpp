// Mesh builders for the sample spacecraft: box, panel, paraboloid dish and cylinder, with shared seam vertices.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

#include "samples/sample.hpp"

namespace facetray {

namespace {

using Eigen::Vector3d;

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("sample mesh: ") + what);
}

// n + 1 points from lo to hi, with both end points exact so that neighbouring parts of a grid meet.
std::vector<double> linspace(double lo, double hi, int n) {
  std::vector<double> out(static_cast<size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) out[i] = lo + (hi - lo) * (static_cast<double>(i) / n);
  out.front() = lo;
  out.back() = hi;
  return out;
}

// cos and sin of 2 pi j / n for j = 0..n-1, exact at the quarter turns so the polygon is symmetric.
void unit_circle(int n, std::vector<double>& c, std::vector<double>& s) {
  c.resize(n);
  s.resize(n);
  for (int j = 0; j < n; ++j) {
    const double t = 2.0 * std::numbers::pi * j / n;
    c[j] = std::cos(t);
    s[j] = std::sin(t);
    if (4 * j % n == 0) {  // 0, 90, 180, 270 degrees
      const int q = 4 * j / n;
      c[j] = q == 0 ? 1.0 : q == 2 ? -1.0 : 0.0;
      s[j] = q == 1 ? 1.0 : q == 3 ? -1.0 : 0.0;
    }
  }
}

uint32_t add_vertex(SampleMesh& m, const Vector3d& v) {
  m.vertices.push_back(v);
  return static_cast<uint32_t>(m.vertices.size() - 1);
}

void add_triangle(SampleMesh& m, uint32_t a, uint32_t b, uint32_t c, uint8_t group = 0) {
  m.triangles.push_back({a, b, c});
  m.group.push_back(group);
}

// Stable reorder so that each group's triangles are contiguous, in group order (one usemtl block each).
void sort_by_group(SampleMesh& m) {
  std::vector<size_t> order(m.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return m.group[a] < m.group[b]; });
  std::vector<std::array<uint32_t, 3>> tris(m.size());
  std::vector<uint8_t> groups(m.size());
  for (size_t i = 0; i < order.size(); ++i) tris[i] = m.triangles[order[i]], groups[i] = m.group[order[i]];
  m.triangles = std::move(tris);
  m.group = std::move(groups);
}

}  // namespace

SampleMesh make_box_mesh(const Vector3d& size, const std::array<int, 3>& n, const std::string& group) {
  return make_box_mesh(size, n, {group}, {0, 0, 0, 0, 0, 0});
}

SampleMesh make_box_mesh(const Vector3d& size, const std::array<int, 3>& n, const std::vector<std::string>& groups,
                         const std::array<uint8_t, 6>& face_group) {
  require(size.minCoeff() > 0.0, "box size must be positive");
  require(n[0] >= 1 && n[1] >= 1 && n[2] >= 1 && std::max({n[0], n[1], n[2]}) < (1 << 20), "bad box grid");
  for (uint8_t g : face_group) require(g < groups.size(), "box face group out of range");
  SampleMesh m;
  m.closed = true;
  m.groups = groups;
  const std::array<std::vector<double>, 3> coord = {linspace(-size[0] / 2, size[0] / 2, n[0]),
                                                    linspace(-size[1] / 2, size[1] / 2, n[1]),
                                                    linspace(-size[2] / 2, size[2] / 2, n[2])};
  // Lattice points on the box's 12 edges belong to two or three faces: one vertex each, found by lattice key.
  std::unordered_map<uint64_t, uint32_t> edge_vertex;
  auto vertex_at = [&](const std::array<int, 3>& p, bool on_edge) {
    const Vector3d pos(coord[0][p[0]], coord[1][p[1]], coord[2][p[2]]);
    if (!on_edge) return add_vertex(m, pos);
    const uint64_t key = (uint64_t(p[0]) << 42) | (uint64_t(p[1]) << 21) | uint64_t(p[2]);
    auto [it, inserted] = edge_vertex.try_emplace(key, 0u);
    if (inserted) it->second = add_vertex(m, pos);
    return it->second;
  };
  // (fixed axis, at its far side?, u axis, v axis) with e_u x e_v = the outward normal.
  struct Face {
    int axis;
    bool far;
    int u, v;
  };
  const Face faces[6] = {{0, true, 1, 2}, {0, false, 2, 1}, {1, true, 2, 0},
                         {1, false, 0, 2}, {2, true, 0, 1}, {2, false, 1, 0}};
  for (int fi = 0; fi < 6; ++fi) {
    const Face& f = faces[fi];
    const int nu = n[f.u], nv = n[f.v];
    std::vector<uint32_t> idx(static_cast<size_t>(nu + 1) * (nv + 1));
    for (int b = 0; b <= nv; ++b)
      for (int a = 0; a <= nu; ++a) {
        std::array<int, 3> p{};
        p[f.axis] = f.far ? n[f.axis] : 0;
        p[f.u] = a;
        p[f.v] = b;
        const bool on_edge = a == 0 || a == nu || b == 0 || b == nv;
        idx[static_cast<size_t>(b) * (nu + 1) + a] = vertex_at(p, on_edge);
      }
    auto at = [&](int a, int b) { return idx[static_cast<size_t>(b) * (nu + 1) + a]; };
    for (int b = 0; b < nv; ++b)
      for (int a = 0; a < nu; ++a) {
        add_triangle(m, at(a, b), at(a + 1, b), at(a + 1, b + 1), face_group[fi]);
        add_triangle(m, at(a, b), at(a + 1, b + 1), at(a, b + 1), face_group[fi]);
      }
  }
  sort_by_group(m);
  return m;
}

SampleMesh make_panel_mesh(double length, double width, double border, double span_sign, const PanelGrid& grid) {
  require(length > 2 * border && width > 2 * border && border > 0.0, "panel border must fit inside the panel");
  require(span_sign == 1.0 || span_sign == -1.0, "span_sign must be +1 or -1");
  const int nb = grid.border_cells;
  require(nb >= 1 && grid.u >= 2 * nb + 1 && grid.v >= 2 * nb + 1, "panel grid too small for its border");
  // Grid lines along the span and the width: border strip, inner cells, border strip.
  auto lines = [&](double lo, double hi, int n) {
    std::vector<double> out = linspace(lo, lo + border, nb);
    const std::vector<double> inner = linspace(lo + border, hi - border, n - 2 * nb);
    const std::vector<double> last = linspace(hi - border, hi, nb);
    out.insert(out.end(), inner.begin() + 1, inner.end());
    out.insert(out.end(), last.begin() + 1, last.end());
    return out;
  };
  const std::vector<double> us = lines(0.0, length, grid.u);
  const std::vector<double> vs = lines(-width / 2, width / 2, grid.v);
  SampleMesh m;
  m.closed = false;
  m.groups = {"cells", "frame"};
  for (double v : vs)
    for (double u : us) add_vertex(m, Vector3d(0.0, span_sign * u, v));
  auto at = [&](int i, int j) { return static_cast<uint32_t>(j * (grid.u + 1) + i); };
  // Cells first, then the frame, so the triangles come out grouped as in the OBJ.
  for (int pass = 0; pass < 2; ++pass)
    for (int j = 0; j < grid.v; ++j)
      for (int i = 0; i < grid.u; ++i) {
        const bool frame = i < nb || i >= grid.u - nb || j < nb || j >= grid.v - nb;
        if (frame != (pass == 1)) continue;
        const uint8_t g = frame ? 1 : 0;
        // e_span x e_z = span_sign * X, so the winding is reversed for +Y to keep the front normal at -X.
        if (span_sign > 0) {
          add_triangle(m, at(i, j), at(i, j + 1), at(i + 1, j + 1), g);
          add_triangle(m, at(i, j), at(i + 1, j + 1), at(i + 1, j), g);
        } else {
          add_triangle(m, at(i, j), at(i + 1, j), at(i + 1, j + 1), g);
          add_triangle(m, at(i, j), at(i + 1, j + 1), at(i, j + 1), g);
        }
      }
  return m;
}

SampleMesh make_dish_mesh(double diameter, double focal_length, int rings, int sectors) {
  require(diameter > 0.0 && focal_length > 0.0, "dish size must be positive");
  require(rings >= 1 && sectors >= 3, "dish needs >= 1 ring and >= 3 sectors");
  SampleMesh m;
  m.closed = false;
  m.groups = {"reflector"};
  std::vector<double> c, s;
  unit_circle(sectors, c, s);
  const std::vector<double> rho = linspace(0.0, diameter / 2, rings);
  add_vertex(m, Vector3d::Zero());  // the vertex of the paraboloid
  for (int k = 1; k <= rings; ++k) {
    const double x = rho[k] * rho[k] / (4.0 * focal_length);  // paraboloid with focus at (f, 0, 0)
    for (int j = 0; j < sectors; ++j) add_vertex(m, Vector3d(x, rho[k] * c[j], rho[k] * s[j]));
  }
  auto at = [&](int k, int j) { return static_cast<uint32_t>(1 + (k - 1) * sectors + (j % sectors)); };
  // e_rho x e_theta = +X: counter-clockwise seen from the concave (+X) side.
  for (int j = 0; j < sectors; ++j) add_triangle(m, 0, at(1, j), at(1, j + 1));
  for (int k = 1; k < rings; ++k)
    for (int j = 0; j < sectors; ++j) {
      add_triangle(m, at(k, j), at(k + 1, j), at(k + 1, j + 1));
      add_triangle(m, at(k, j), at(k + 1, j + 1), at(k, j + 1));
    }
  return m;
}

SampleMesh make_cylinder_mesh(double radius, double length, int rings, int sectors, const std::string& group) {
  require(radius > 0.0 && length > 0.0, "cylinder size must be positive");
  require(rings >= 1 && sectors >= 3, "cylinder needs >= 1 ring and >= 3 sectors");
  SampleMesh m;
  m.closed = true;
  m.groups = {group};
  std::vector<double> c, s;
  unit_circle(sectors, c, s);
  const std::vector<double> xs = linspace(0.0, length, rings);
  for (int i = 0; i <= rings; ++i)
    for (int j = 0; j < sectors; ++j) add_vertex(m, Vector3d(xs[i], radius * c[j], radius * s[j]));
  const uint32_t c0 = add_vertex(m, Vector3d(0.0, 0.0, 0.0));
  const uint32_t c1 = add_vertex(m, Vector3d(length, 0.0, 0.0));
  auto at = [&](int i, int j) { return static_cast<uint32_t>(i * sectors + (j % sectors)); };
  // e_theta x e_x points radially outward, so walk around first, then along the axis.
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < sectors; ++j) {
      add_triangle(m, at(i, j), at(i, j + 1), at(i + 1, j + 1));
      add_triangle(m, at(i, j), at(i + 1, j + 1), at(i + 1, j));
    }
  for (int j = 0; j < sectors; ++j) {
    add_triangle(m, c0, at(0, j + 1), at(0, j));          // cap at x = 0 faces -X
    add_triangle(m, c1, at(rings, j), at(rings, j + 1));  // cap at x = length faces +X
  }
  return m;
}

}  // namespace facetray
