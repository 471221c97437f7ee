// Mesh helpers of the attitude samples: flat parallelogram panels, z-axis drums and a y-z plate on given grid lines.
#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "samples/attitude_samples.hpp"

namespace facetray {

namespace {

using Eigen::Vector3d;

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("sample mesh: ") + what);
}

// Stable reorder so that each usemtl group's triangles are contiguous, in group order.
void group_triangles(SampleMesh& m) {
  std::vector<size_t> order(m.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return m.group[a] < m.group[b]; });
  SampleMesh out = m;
  for (size_t i = 0; i < order.size(); ++i) out.triangles[i] = m.triangles[order[i]], out.group[i] = m.group[order[i]];
  m = std::move(out);
}

}  // namespace

SampleMesh make_quad_mesh(const Vector3d& origin, const Vector3d& u, const Vector3d& v, int nu, int nv,
                          const std::string& group) {
  require(nu >= 1 && nv >= 1, "quad grid needs >= 1 cell each way");
  require(u.cross(v).norm() > 0.0, "quad edges must not be parallel");
  SampleMesh m;
  m.closed = false;
  m.groups = {group};
  for (int b = 0; b <= nv; ++b)
    for (int a = 0; a <= nu; ++a)
      m.vertices.push_back(origin + u * (static_cast<double>(a) / nu) + v * (static_cast<double>(b) / nv));
  auto at = [&](int a, int b) { return static_cast<uint32_t>(b * (nu + 1) + a); };
  // (U/nu) x (U/nu + V/nv) = U x V / (nu nv): the front is the U x V side.
  for (int b = 0; b < nv; ++b)
    for (int a = 0; a < nu; ++a) {
      m.triangles.push_back({at(a, b), at(a + 1, b), at(a + 1, b + 1)});
      m.triangles.push_back({at(a, b), at(a + 1, b + 1), at(a, b + 1)});
      m.group.insert(m.group.end(), {0, 0});
    }
  return m;
}

SampleMesh make_drum_mesh(double radius, double height, int rings, int sectors, const std::string& side,
                          const std::string& cap) {
  // The x-axis cylinder of sample_mesh.cpp, turned by the cyclic axis permutation (x, y, z) -> (y, z, x): a proper
  // rotation (determinant +1), so the outward winding is kept and every coordinate stays exact.
  SampleMesh m = make_cylinder_mesh(radius, height, rings, sectors, side);
  for (Vector3d& p : m.vertices) p = Vector3d(p.y(), p.z(), p.x() - height / 2);
  m.groups = {side, cap};
  const uint32_t c0 = static_cast<uint32_t>(m.vertices.size() - 2), c1 = c0 + 1;  // the two fan centres
  for (size_t t = 0; t < m.size(); ++t)
    for (uint32_t k : m.triangles[t])
      if (k == c0 || k == c1) m.group[t] = 1;
  group_triangles(m);
  return m;
}

SampleMesh make_yz_grid_mesh(const std::vector<double>& ys, const std::vector<double>& zs,
                             const std::vector<std::string>& groups, uint8_t (*group_of)(double y, double z)) {
  require(ys.size() >= 2 && zs.size() >= 2, "grid needs >= 2 lines each way");
  require(std::is_sorted(ys.begin(), ys.end()) && std::is_sorted(zs.begin(), zs.end()), "grid lines must ascend");
  SampleMesh m;
  m.closed = false;
  m.groups = groups;
  const int ny = static_cast<int>(ys.size()) - 1, nz = static_cast<int>(zs.size()) - 1;
  for (double z : zs)
    for (double y : ys) m.vertices.push_back(Vector3d(0.0, y, z));
  auto at = [&](int i, int j) { return static_cast<uint32_t>(j * (ny + 1) + i); };
  // e_y x e_z = +X: counter-clockwise seen from +X.
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < ny; ++i) {
      const uint8_t g = group_of(0.5 * (ys[i] + ys[i + 1]), 0.5 * (zs[j] + zs[j + 1]));
      require(g < groups.size(), "grid cell group out of range");
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
      m.group.insert(m.group.end(), {g, g});
    }
  group_triangles(m);
  return m;
}

}  // namespace facetray
