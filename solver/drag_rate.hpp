#pragma once
// Aerodynamic rate derivatives and the rate-dependent drag of a rotating body (docs/physics.md, "Aerodynamic rate
// derivatives"): the terms the solver adds, per ray hit and per unshadowed side, to its accumulator.
// A body turning at omega sees at a surface point x the local flow V u, u = dir + Omega x r, r = x - p, Omega =
// omega / V; shadows stay those of dir. Linearised at Omega = 0: dF/dOmega = -sum A J [r x], dT/dOmega =
// -sum A [r x] J [r x], J = dh/du (physics::facet_drag_jacobian), per exposed side.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "geometry/geometry.hpp"
#include "solver/exposed_sides.hpp"
#include "solver/facet_laws.hpp"

namespace facetray {

// Where the rate terms sit in one direction's accumulator, after Accumulator::size(basis, materials); -1: absent.
struct RateLayout {
  static constexpr int kBodySlots = 6;  // body-rate drag minus the drag at dir: force, torque
  int derivatives = -1;  // Accumulator::kRateSlots: d(F/q)/dOmega then d(T/q)/dOmega, each row-major 3x3
  int body = -1;         // kBodySlots (SolverSettings::body_rate)
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();  // Omega = omega / V, 1/m (when body >= 0)
  // One direction's J per group (DragRateSurface::jacobians) and each triangle side's group: set per solve for
  // the laws whose J is a difference quotient, so that a hit looks its J up instead of costing 6 law calls.
  const std::vector<Eigen::Matrix3d>* group_jacobians = nullptr;
  const std::vector<uint32_t>* side_group = nullptr;
  bool any() const { return derivatives >= 0 || body >= 0; }
  // Accumulator values the layout adds.
  int slots() const { return (derivatives >= 0 ? Accumulator::kRateSlots : 0) + (body >= 0 ? kBodySlots : 0); }
};

// The layout for an accumulator of base_size values (InputError for a non-finite body rate).
RateLayout rate_layout(int base_size, bool derivatives, const std::optional<Eigen::Vector3d>& body_rate);

// [r x] as a matrix: [r x] v = r x v.
inline Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& r) {
  Eigen::Matrix3d m;
  m << 0.0, -r.z(), r.y(), r.z(), 0.0, -r.x(), -r.y(), r.x(), 0.0;
  return m;
}

// One exposed side (triangle side 2 tri + (front ? 0 : 1)) of normal n and area `area` (1 / c per unit projected
// area for a ray hit) at arm r from the reference point, its flow from dir: derivatives -area J [r x] and
// -area [r x] J [r x]; body: area (h(n, u) - h(n, dir)) at u = dir + Omega x r, and r x that. Called where
// add_side puts the drag.
void add_rate_point(double* acc, const RateLayout& layout, const physics::DragEnvironment& env, const Material& m,
                    const Eigen::Vector3d& dir, const Eigen::Vector3d& n, double area, const Eigen::Vector3d& arm,
                    size_t side);

// True when the law's J is a difference quotient (sentman, schaaf_chambre, cook): worth one J per group.
bool jacobian_per_group(const physics::DragEnvironment& env);

// The unshadowed sums of the rate terms over the exposed sides, as sum_groups is for the forces. Derivatives per
// group from its area moments (exact for any mesh: J is one matrix per group); the body-rate drag per triangle
// side by the edge-midpoint rule, exact for quadratics in x, so exact in its first derivative at Omega = 0.
class DragRateSurface {
 public:
  // side_group: group_exposed_sides' side mapping for these groups (kept when jacobian_per_group).
  DragRateSurface(const Geometry& g, const std::vector<SideGroup>& groups, std::vector<uint32_t> side_group,
                  const physics::DragEnvironment& env);
  // J of every group sum() takes at dir (NaN for the others), in parallel (each entry on its own: any threads).
  void jacobians(const physics::DragEnvironment& env, const Eigen::Vector3d& dir, bool parallel,
                 std::vector<Eigen::Matrix3d>& out) const;
  const std::vector<uint32_t>& side_group() const { return side_group_; }
  // The sides sum_groups would take: facing dir (unless lee_only), and facing away when the law loads the lee.
  void sum(const RateLayout& layout, const physics::DragEnvironment& env, const Eigen::Vector3d& dir, bool lee_only,
           double* acc) const;

 private:
  const Geometry& g_;
  const std::vector<SideGroup>& groups_;
  std::vector<uint32_t> side_group_;     // empty unless jacobian_per_group
  std::vector<Eigen::Matrix3d> second_;  // per group: sum over its sides of the integral of r r^T dA (m^4)
};

// The 18 derivative values at acc[layout.derivatives] as matrices.
DragRate read_drag_rate(const double* acc);

}  // namespace facetray
