// Aerodynamic rate derivatives and the rate-dependent drag (docs/physics.md, "Aerodynamic rate derivatives").
#include "solver/drag_rate.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "tables/input_error.hpp"

namespace facetray {

RateLayout rate_layout(int base_size, bool derivatives, const std::optional<Eigen::Vector3d>& body_rate) {
  RateLayout l;
  int at = base_size;
  if (derivatives) {
    l.derivatives = at;
    at += Accumulator::kRateSlots;
  }
  if (body_rate) {
    if (!body_rate->allFinite()) throw InputError("body rate: expected finite omega / V components");
    l.body = at;
    l.omega = *body_rate;
  }
  return l;
}

namespace {

// -[r x] J [r x] summed over the side: -sum_ab M2_ab [e_a x] J [e_b x] = -sum_a [e_a x] J [(M2 row a) x].
Eigen::Matrix3d torque_term(const Eigen::Matrix3d& J, const Eigen::Matrix3d& second) {
  Eigen::Matrix3d t = Eigen::Matrix3d::Zero();
  for (int a = 0; a < 3; ++a)
    t -= cross_matrix(Eigen::Vector3d::Unit(a)) * J * cross_matrix(second.row(a).transpose());
  return t;
}

void add_matrices(double* acc, const Eigen::Matrix3d& force, const Eigen::Matrix3d& torque) {
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) {
      acc[3 * i + k] += force(i, k);
      acc[9 + 3 * i + k] += torque(i, k);
    }
}

// Per unit area: the drag at the local flow minus the drag at dir, both through facet_drag_local, so that
// Omega = 0 (u == dir bit for bit) gives exactly zero.
Eigen::Vector3d body_difference(const physics::DragEnvironment& env, const Material& m, const Eigen::Vector3d& n,
                                const Eigen::Vector3d& dir, const Eigen::Vector3d& omega, const Eigen::Vector3d& arm) {
  const Eigen::Vector3d u = dir + omega.cross(arm);
  return physics::facet_drag_local(env, m, n, u, 1.0) - physics::facet_drag_local(env, m, n, dir, 1.0);
}

}  // namespace

bool jacobian_per_group(const physics::DragEnvironment& env) {
  return env.model != physics::DragModel::flat_plate && env.model != physics::DragModel::newton;
}

void add_rate_point(double* acc, const RateLayout& l, const physics::DragEnvironment& env, const Material& m,
                    const Eigen::Vector3d& dir, const Eigen::Vector3d& n, double area, const Eigen::Vector3d& arm,
                    size_t side) {
  if (l.derivatives >= 0) {
    // The group's J where one was computed for this direction (a side grazing dir may have none: NaN).
    Eigen::Matrix3d J;
    const uint32_t group = l.group_jacobians ? (*l.side_group)[side] : UINT32_MAX;
    if (group != UINT32_MAX && !std::isnan((*l.group_jacobians)[group](0, 0))) J = (*l.group_jacobians)[group];
    else J = physics::facet_drag_jacobian(env, m, n, dir);
    J *= area;
    // du/dOmega = -[r x]: dF = J du, dT = [r x] dF.
    const Eigen::Matrix3d R = cross_matrix(arm);
    const Eigen::Matrix3d force = -J * R;
    add_matrices(acc + l.derivatives, force, R * force);
  }
  if (l.body >= 0) add_wrench(acc, l.body, arm, area * body_difference(env, m, n, dir, l.omega, arm), 1.0);
}

DragRateSurface::DragRateSurface(const Geometry& g, const std::vector<SideGroup>& groups,
                                 std::vector<uint32_t> side_group, const physics::DragEnvironment& env)
    : g_(g), groups_(groups), second_(groups.size(), Eigen::Matrix3d::Zero()) {
  const Eigen::Vector3d& ref = g.spec.reference_point;
  for (size_t i = 0; i < g.size(); ++i) {
    const auto& t = g.triangles[i];
    const Eigen::Vector3d a = g.vertices[t[0]] - ref, b = g.vertices[t[1]] - ref, c = g.vertices[t[2]] - ref;
    const Eigen::Vector3d s = a + b + c;
    // Second moment of a triangle: integral of r r^T dA = A/12 (a a^T + b b^T + c c^T + s s^T), s = a + b + c
    // (exact for a linear map of the unit triangle; e.g. Eberly, "Polyhedral Mass Properties", 2002).
    const Eigen::Matrix3d m2 =
        g.area(i) / 12.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
    for (int side = 0; side < 2; ++side) {
      const uint32_t group = side_group[2 * i + size_t(side)];
      if (group != UINT32_MAX) second_[group] += m2;
    }
  }
  if (jacobian_per_group(env)) side_group_ = std::move(side_group);
}

namespace {
// The sides sum_groups takes: facing dir (unless lee_only), and facing away when the law loads the lee.
bool taken(const physics::DragEnvironment& env, double c, bool lee_only) {
  return (c > 0.0 || env.acts_on_lee_side()) && !(lee_only && c > 0.0);
}
}  // namespace

void DragRateSurface::jacobians(const physics::DragEnvironment& env, const Eigen::Vector3d& dir, bool parallel,
                                std::vector<Eigen::Matrix3d>& out) const {
  out.resize(groups_.size());
  auto run = [&](size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k) {
      const SideGroup& s = groups_[k];
      out[k] = taken(env, s.normal.dot(dir), false)
                   ? physics::facet_drag_jacobian(env, g_.spec.materials[s.material], s.normal, dir)
                   : Eigen::Matrix3d::Constant(std::numeric_limits<double>::quiet_NaN());
    }
  };
  constexpr size_t kChunk = 1024;
  if (!parallel || groups_.size() <= kChunk) return run(0, groups_.size());
  tbb::parallel_for(size_t(0), (groups_.size() + kChunk - 1) / kChunk, [&](size_t c) {
    run(c * kChunk, std::min(groups_.size(), (c + 1) * kChunk));
  });
}

void DragRateSurface::sum(const RateLayout& l, const physics::DragEnvironment& env, const Eigen::Vector3d& dir,
                          bool lee_only, double* acc) const {
  const auto& materials = g_.spec.materials;
  if (l.derivatives >= 0) {
    for (size_t k = 0; k < groups_.size(); ++k) {  // fixed order: deterministic
      const SideGroup& s = groups_[k];
      if (!taken(env, s.normal.dot(dir), lee_only)) continue;
      const Eigen::Matrix3d J = l.group_jacobians
                                    ? (*l.group_jacobians)[k]
                                    : physics::facet_drag_jacobian(env, materials[s.material], s.normal, dir);
      add_matrices(acc + l.derivatives, -J * cross_matrix(s.moment), torque_term(J, second_[k]));
    }
  }
  if (l.body < 0) return;
  const Eigen::Vector3d& ref = g_.spec.reference_point;
  for (size_t i = 0; i < g_.size(); ++i) {
    const auto& t = g_.triangles[i];
    const Eigen::Vector3d v[3] = {g_.vertices[t[0]] - ref, g_.vertices[t[1]] - ref, g_.vertices[t[2]] - ref};
    const double w = g_.area(i) / 3.0;
    for (const bool front : {true, false}) {
      if (!(front ? front_exposed(g_, i) : back_exposed(g_, i))) continue;
      const Eigen::Vector3d n = front ? g_.normal(i) : Eigen::Vector3d(-g_.normal(i));
      if (!taken(env, n.dot(dir), lee_only)) continue;
      const Material& m = materials[front ? g_.front_material[i] : g_.back_material(i)];
      for (int e = 0; e < 3; ++e) {  // edge midpoints, weight A/3 each (Strang & Fix, degree 2 on triangles)
        const Eigen::Vector3d mid = 0.5 * (v[e] + v[(e + 1) % 3]);
        add_wrench(acc, l.body, mid, w * body_difference(env, m, n, dir, l.omega, mid), 1.0);
      }
    }
  }
}

DragRate read_drag_rate(const double* acc) {
  DragRate r;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) {
      r.force(i, k) = acc[3 * i + k];
      r.torque(i, k) = acc[9 + 3 * i + k];
    }
  return r;
}

}  // namespace facetray
