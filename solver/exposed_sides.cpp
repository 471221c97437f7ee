// The exact unshadowed facet sum: grouping exposed sides by normal and material, and evaluating the facet laws.
#include "solver/exposed_sides.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

namespace facetray {

std::vector<SideGroup> group_exposed_sides(const Geometry& g) {
  // Coplanar facets of one material share a normal to rounding: quantise so a flat panel becomes one group.
  using Key = std::tuple<long long, long long, long long, uint16_t>;
  std::map<Key, size_t> index;
  std::vector<SideGroup> groups;
  const Eigen::Vector3d ref = g.spec.reference_point;
  auto add = [&](const Eigen::Vector3d& n, uint16_t mat, double area, const Eigen::Vector3d& centroid) {
    const double q = 1e9;
    Key key{std::llround(n.x() * q), std::llround(n.y() * q), std::llround(n.z() * q), mat};
    auto [it, inserted] = index.emplace(key, groups.size());
    if (inserted) groups.push_back({Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0, mat});
    SideGroup& s = groups[it->second];
    s.normal += area * n;
    s.moment += area * (centroid - ref);
    s.area += area;
  };
  for (size_t i = 0; i < g.size(); ++i) {
    const auto& t = g.triangles[i];
    const Eigen::Vector3d centroid = (g.vertices[t[0]] + g.vertices[t[1]] + g.vertices[t[2]]) / 3.0;
    const Eigen::Vector3d n = g.normal(i);
    const double area = g.area(i);
    if (front_exposed(g, i)) add(n, g.front_material[i], area, centroid);
    if (back_exposed(g, i)) add(-n, g.back_material(i), area, centroid);
  }
  for (auto& s : groups) s.normal.normalize();
  return groups;
}

void add_side(double* acc, bool basis, const Eigen::Vector3d& dir, const Eigen::Vector3d& n, double c, double area,
              const Eigen::Vector3d& arm, const Material& mat, uint16_t material_id,
              const physics::DragEnvironment& env, double sign) {
  using A = Accumulator;
  auto put = [&](int at, const Eigen::Vector3d& f) {
    const Eigen::Vector3d t = arm.cross(f);
    for (int k = 0; k < 3; ++k) {
      acc[at + k] += sign * f[k];
      acc[at + 3 + k] += sign * t[k];
    }
  };
  if (c > 0.0) {
    const double a_proj = area * c;
    put(A::kSrpF, physics::srp_facet(dir, n, c, a_proj, mat.specular, mat.diffuse));
    acc[A::kLit] += sign * a_proj;
    if (basis) {
      // The SRP law is linear in rho_s and rho_d, and flat-plate drag in C_D: store each term (docs/physics.md).
      const int base = A::kBase + A::kPerMaterial * material_id;
      const Eigen::Vector3d absorb = physics::srp_facet(dir, n, c, a_proj, 0.0, 0.0);
      put(base + 0, absorb);
      put(base + 6, physics::srp_facet(dir, n, c, a_proj, 1.0, 0.0) - absorb);
      put(base + 12, physics::srp_facet(dir, n, c, a_proj, 0.0, 1.0) - absorb);
      Material unit_cd;
      unit_cd.drag_cd = 1.0;
      put(base + 18, physics::facet_drag(physics::DragEnvironment{}, unit_cd, n, dir, area));
    }
  }
  if (c > 0.0 || env.acts_on_lee_side()) put(A::kDragF, physics::facet_drag(env, mat, n, dir, area));
}

void sum_groups(const std::vector<SideGroup>& groups, const std::vector<Material>& materials, bool basis,
                const physics::DragEnvironment& env, const Eigen::Vector3d& dir, bool parallel, double* out,
                bool lee_only) {
  const int k = Accumulator::size(basis, materials.size());
  constexpr size_t kChunk = 2048;  // fixed chunks, summed in chunk order: same bits for any thread count
  const size_t chunks = (groups.size() + kChunk - 1) / kChunk;
  std::vector<double> partial(chunks * k, 0.0);
  auto run = [&](size_t chunk) {
    double* acc = partial.data() + chunk * k;
    const size_t end = std::min(groups.size(), (chunk + 1) * kChunk);
    for (size_t i = chunk * kChunk; i < end; ++i) {
      const SideGroup& s = groups[i];
      const double c = s.normal.dot(dir);
      if (c <= 0.0 && !env.acts_on_lee_side()) continue;
      if (lee_only && c > 0.0) continue;
      // Torque about the reference: sum_i (r_i - ref) x F_i = (moment / area) x F for a uniform law on the group.
      add_side(acc, basis, dir, s.normal, c, s.area, s.moment / s.area, materials[s.material], s.material, env, 1.0);
    }
  };
  if (parallel && chunks > 1) {
    tbb::parallel_for(size_t(0), chunks, run);
  } else {
    for (size_t c = 0; c < chunks; ++c) run(c);
  }
  for (size_t c = 0; c < chunks; ++c)
    for (int j = 0; j < k; ++j) out[j] += partial[c * k + j];
}

FacingArea::FacingArea(const std::vector<SideGroup>& groups) {
  std::map<uint32_t, Eigen::Vector3d> bins;
  for (const SideGroup& s : groups) {
    if (!(s.normal.cwiseAbs().maxCoeff() > 0.0)) continue;
    auto [it, inserted] = bins.emplace(cube_map_bin(s.normal, 16), Eigen::Vector3d::Zero());
    it->second += s.area * s.normal;
  }
  for (const auto& [key, v] : bins) bins_.push_back(v);
}

double FacingArea::operator()(const Eigen::Vector3d& dir) const {
  double a = 0.0;
  for (const Eigen::Vector3d& v : bins_) a += std::max(0.0, v.dot(dir));
  return a;
}

}  // namespace facetray
