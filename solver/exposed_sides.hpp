#pragma once
// Exposed facet sides grouped by (normal, material): the exact unshadowed sum that rays then correct for shadows.
#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <vector>

#include "geometry/geometry.hpp"
#include "solver/facet_laws.hpp"
#include "solver/solver.hpp"

namespace facetray {

// Which sides of a triangle can ever see the Sun or the flow: the outward side of a closed component, both sides
// of an open one (thin panels, dishes). Winding never decides a force: rays decide which side is hit.
inline bool front_exposed(const Geometry&, size_t) { return true; }
inline bool back_exposed(const Geometry& g, size_t tri) { return g.two_sided[tri] != 0; }

// Values accumulated per direction, laid out flat so ray samples and group sums share one code path.
struct Accumulator {
  static constexpr int kSrpF = 0, kSrpT = 3, kDragF = 6, kDragT = 9, kLit = 12;
  // Where the incident power P lit_area goes (docs/physics.md, "Energy bookkeeping"): absorbed and kept, reflected
  // or emitted and seen to escape, or leaving a surface on a path no ray followed.
  static constexpr int kRetained = 13, kReflectedEscaped = 14, kEmittedEscaped = 15, kInFlight = 16;
  // Monte Carlo variance of the diffuse samples, stored per ray times its cell's area, so that the pass's area
  // weighting sums variance x area^2 (solver/light_chains.cpp).
  static constexpr int kVarSrpF = 17, kVarSrpT = 18, kVarRetained = 19;
  static constexpr int kBase = 20;
  static constexpr int kPerMaterial = 24;  // absorb, specular, diffuse, drag: force + torque each
  static int size(bool basis, size_t materials) { return kBase + (basis ? kPerMaterial * int(materials) : 0); }
  // With SolverSettings::rate_derivatives, 18 more after those: d(F/q)/dOmega then d(T/q)/dOmega, row-major 3x3;
  // they start at size(basis, materials), and a body rate's 6 follow them (RateLayout, solver/drag_rate.hpp).
  static constexpr int kRateSlots = 18;
};

// What a lit facet side re-emits of the power it absorbs (thermal = "equilibrium"): the fraction `own` from the
// lit side and `other` from the opposite side of a thin plate. Both 0 for thermal = "none" (docs/physics.md).
struct Emission {
  double own = 0.0, other = 0.0;
  bool any() const { return own + other > 0.0; }
};

// The emission of triangle tri's front (or back) side when lit: a thin plate (two-sided: an open surface or a
// component with back_material) splits by the two sides' emissivities, a closed body's facet emits from its front.
Emission side_emission(const Geometry& g, size_t tri, bool front);

// Every lit side that re-emits needs the emissivity of its other side too: throws InputError naming the model
// file, the component's line and its back_material when that material has none.
void check_emissivities(const Geometry& g);

// One exposed side that has a normal n, material m and area A: per direction it contributes the facet law on A,
// and its torque arm is the area-weighted centroid (exact for a uniform traction on a triangle).
struct SideGroup {
  Eigen::Vector3d normal;
  Eigen::Vector3d moment;   // sum A_i (centroid_i - reference point)
  double area = 0.0;
  uint16_t material = 0;
  Emission emission;
};

// side_group (optional): for each triangle side, 2 tri + (front ? 0 : 1), the index of its group, or UINT32_MAX
// for a side that is not exposed (solver/drag_rate.cpp needs it to find a ray hit's group).
std::vector<SideGroup> group_exposed_sides(const Geometry& g, std::vector<uint32_t>* side_group = nullptr);

// Adds, for one exposed side of normal n (c = n.dir) with projected area a_proj, the SRP and drag force and
// torque about the reference point with lever `arm` (x sign). Used for group sums (sign = +1, arm = centroid)
// and for shadow corrections of rays (sign = -1, arm = hit point).
void add_side(double* acc, bool basis, const Eigen::Vector3d& dir, const Eigen::Vector3d& n, double c, double area,
              const Eigen::Vector3d& arm, const Material& mat, uint16_t material_id,
              const physics::DragEnvironment& env, double sign, Emission emission = {});

// The SRP part of add_side for light of power `power` (per unit P, m^2) arriving from S on a side of normal n
// (c = n . S > 0): force, torque and where the power goes (absorbed, or leaving again as kInFlight). No lit
// area, drag or basis: also what a secondary ray deposits where it lands (solver/light_chains.cpp).
void add_light(double* acc, const Eigen::Vector3d& S, const Eigen::Vector3d& n, double c, double power,
               const Eigen::Vector3d& arm, const Material& mat, Emission emission, double sign);

// Adds force f at lever arm into acc[at..at+2] and its torque into acc[at+3..at+5], times sign.
inline void add_wrench(double* acc, int at, const Eigen::Vector3d& arm, const Eigen::Vector3d& f, double sign) {
  const Eigen::Vector3d t = arm.cross(f);
  for (int k = 0; k < 3; ++k) {
    acc[at + k] += sign * f[k];
    acc[at + 3 + k] += sign * t[k];
  }
}

// Exact unshadowed sum over all groups for one direction, in a fixed order (deterministic for any threads).
// lee_only: only the sides facing away from dir (c <= 0), which a thermal drag model loads and no ray meets.
void sum_groups(const std::vector<SideGroup>& groups, const std::vector<Material>& materials, bool basis,
                const physics::DragEnvironment& env, const Eigen::Vector3d& dir, bool parallel, double* out,
                bool lee_only = false);

// Cube-map bin of a unit normal: face (6) x per_side x per_side cells of the face's square, row-major. Used for
// the ray signatures' ~11 deg normal classes (per_side 8) and for FacingArea's bins (16).
inline uint32_t cube_map_bin(const Eigen::Vector3d& n, int per_side) {
  int axis;
  const double m = n.cwiseAbs().maxCoeff(&axis);
  const int face = axis * 2 + (n[axis] < 0 ? 1 : 0);
  const int a = (axis + 1) % 3, b = (axis + 2) % 3;
  const double half = 0.5 * per_side;
  const int qa = std::clamp(int((n[a] / m + 1.0) * half), 0, per_side - 1);
  const int qb = std::clamp(int((n[b] / m + 1.0) * half), 0, per_side - 1);
  return uint32_t((face * per_side + qa) * per_side + qb);
}

// The projected area of every exposed side facing dir, sum A max(n . dir, 0), to within a few per cent: area
// vectors binned by normal (cube map, 16 x 16 per face), so a direction costs 1,536 dot products, not one per
// group. Only for choosing a ray method; never part of a result.
class FacingArea {
 public:
  explicit FacingArea(const std::vector<SideGroup>& groups);
  double operator()(const Eigen::Vector3d& dir) const;

 private:
  std::vector<Eigen::Vector3d> bins_;  // sum of A n over the groups in each non-empty bin
};

}  // namespace facetray
