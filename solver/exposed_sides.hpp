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
  static constexpr int kSrpF = 0, kSrpT = 3, kDragF = 6, kDragT = 9, kLit = 12, kBase = 13;
  static constexpr int kPerMaterial = 24;  // absorb, specular, diffuse, drag: force + torque each
  static int size(bool basis, size_t materials) { return kBase + (basis ? kPerMaterial * int(materials) : 0); }
};

// One exposed side that has a normal n, material m and area A: per direction it contributes the facet law on A,
// and its torque arm is the area-weighted centroid (exact for a uniform traction on a triangle).
struct SideGroup {
  Eigen::Vector3d normal;
  Eigen::Vector3d moment;   // sum A_i (centroid_i - reference point)
  double area = 0.0;
  uint16_t material = 0;
};

std::vector<SideGroup> group_exposed_sides(const Geometry& g);

// Adds, for one exposed side of normal n (c = n.dir) with projected area a_proj, the SRP and drag force and
// torque about the reference point with lever `arm` (x sign). Used for group sums (sign = +1, arm = centroid)
// and for shadow corrections of rays (sign = -1, arm = hit point).
void add_side(double* acc, bool basis, const Eigen::Vector3d& dir, const Eigen::Vector3d& n, double c, double area,
              const Eigen::Vector3d& arm, const Material& mat, uint16_t material_id,
              const physics::DragEnvironment& env, double sign);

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
