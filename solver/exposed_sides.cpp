// The exact unshadowed facet sum: grouping exposed sides by normal and material, and evaluating the facet laws.
#include "solver/exposed_sides.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "tables/input_error.hpp"

namespace facetray {

Emission side_emission(const Geometry& g, size_t tri, bool front) {
  const auto& mats = g.spec.materials;
  const Material& lit = mats[front ? g.front_material[tri] : g.back_material(tri)];
  if (lit.thermal != Material::Thermal::equilibrium) return {};
  const double own = lit.emissivity.value_or(0.0);
  if (!g.two_sided[tri]) return own > 0.0 ? Emission{1.0, 0.0} : Emission{};
  // A thin plate: both sides at one temperature, each emitting in proportion to its emissivity.
  const double other = mats[front ? g.back_material(tri) : g.front_material[tri]].emissivity.value_or(0.0);
  return own + other > 0.0 ? Emission{own / (own + other), other / (own + other)} : Emission{};
}

void check_emissivities(const Geometry& g) {
  const auto& mats = g.spec.materials;
  for (size_t c = 0; c < g.components.size(); ++c) {
    const ComponentInfo& info = g.components[c];
    for (uint32_t i = info.first_triangle; i < info.first_triangle + info.triangle_count; ++i) {
      if (!g.two_sided[i]) continue;
      const Material& f = mats[g.front_material[i]];
      const Material& b = mats[g.back_material(i)];
      const bool f_emits = f.thermal == Material::Thermal::equilibrium;
      const bool b_emits = b.thermal == Material::Thermal::equilibrium;
      if (f_emits == b_emits || (f.emissivity && b.emissivity)) continue;
      const Material& lit = f_emits ? f : b;
      const Material& missing = f_emits ? b : f;
      const int line = c < g.spec.components.size() ? g.spec.components[c].line : 0;
      throw InputError(g.spec.file.string() + ":" + std::to_string(line) + ": component '" + info.name +
                       "' is a thin plate whose side of material '" + lit.name +
                       "' re-emits (thermal = \"equilibrium\") from both sides, but its other side's material '" +
                       missing.name + "' has no emissivity: add emissivity to [materials." + missing.name + "]");
    }
  }
}

std::vector<SideGroup> group_exposed_sides(const Geometry& g, std::vector<uint32_t>* side_group) {
  // Coplanar facets of one material share a normal to rounding: quantise so a flat panel becomes one group.
  // The last key tells re-emitting sides apart by what their other side is (0 for every side that does not).
  using Key = std::tuple<long long, long long, long long, uint16_t, uint32_t>;
  std::map<Key, size_t> index;
  std::vector<SideGroup> groups;
  const Eigen::Vector3d ref = g.spec.reference_point;
  if (side_group) side_group->assign(2 * g.size(), UINT32_MAX);
  auto add = [&](const Eigen::Vector3d& n, uint16_t mat, double area, const Eigen::Vector3d& centroid, Emission e,
                 uint32_t emission_key, size_t side) {
    const double q = 1e9;
    Key key{std::llround(n.x() * q), std::llround(n.y() * q), std::llround(n.z() * q), mat, emission_key};
    auto [it, inserted] = index.emplace(key, groups.size());
    if (inserted) groups.push_back({Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0, mat, e});
    if (side_group) (*side_group)[side] = uint32_t(it->second);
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
    for (const bool front : {true, false}) {
      if (!(front ? front_exposed(g, i) : back_exposed(g, i))) continue;
      const Emission e = side_emission(g, i, front);
      const uint16_t mat = front ? g.front_material[i] : g.back_material(i);
      const uint32_t other = g.two_sided[i] ? (front ? g.back_material(i) : g.front_material[i]) : 0xFFFFu;
      add(front ? n : Eigen::Vector3d(-n), mat, area, centroid, e, e.any() ? 1u + other : 0u, 2 * i + (front ? 0 : 1));
    }
  }
  for (auto& s : groups) s.normal.normalize();
  return groups;
}

namespace {

// A lit side's SRP force: the facet law, plus the re-emission of what it absorbs. Linear in rho_s and rho_d.
Eigen::Vector3d side_srp(const Eigen::Vector3d& S, const Eigen::Vector3d& n, double c, double power, double rho_s,
                         double rho_d, Emission e) {
  Eigen::Vector3d f = physics::srp_facet(S, n, c, power, rho_s, rho_d);
  if (e.any()) f += physics::thermal_reemission(n, c, power, rho_s, rho_d, e.own, e.other);
  return f;
}

}  // namespace

void add_light(double* acc, const Eigen::Vector3d& S, const Eigen::Vector3d& n, double c, double power,
               const Eigen::Vector3d& arm, const Material& mat, Emission e, double sign) {
  using A = Accumulator;
  add_wrench(acc, A::kSrpF, arm, side_srp(S, n, c, power, mat.specular, mat.diffuse, e), sign);
  const double absorbed = (1.0 - mat.specular - mat.diffuse) * power;
  const double emitted = absorbed * (e.own + e.other);
  acc[A::kRetained] += sign * (absorbed - emitted);
  acc[A::kInFlight] += sign * ((mat.specular + mat.diffuse) * power + emitted);
}

void add_side(double* acc, bool basis, const Eigen::Vector3d& dir, const Eigen::Vector3d& n, double c, double area,
              const Eigen::Vector3d& arm, const Material& mat, uint16_t material_id,
              const physics::DragEnvironment& env, double sign, Emission e) {
  using A = Accumulator;
  auto put = [&](int at, const Eigen::Vector3d& f) { add_wrench(acc, at, arm, f, sign); };
  if (c > 0.0) {
    const double a_proj = area * c;
    add_light(acc, dir, n, c, a_proj, arm, mat, e, sign);
    acc[A::kLit] += sign * a_proj;
    if (basis) {
      // The SRP law is linear in rho_s and rho_d (re-emission of the absorbed 1 - rho_s - rho_d too), and
      // flat-plate drag in C_D: store each term (docs/physics.md).
      auto law = [&](double rs, double rd) { return side_srp(dir, n, c, a_proj, rs, rd, e); };
      const int base = A::kBase + A::kPerMaterial * material_id;
      const Eigen::Vector3d absorb = law(0.0, 0.0);
      put(base + 0, absorb);
      put(base + 6, law(1.0, 0.0) - absorb);
      put(base + 12, law(0.0, 1.0) - absorb);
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
      add_side(acc, basis, dir, s.normal, c, s.area, s.moment / s.area, materials[s.material], s.material, env, 1.0,
               s.emission);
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
