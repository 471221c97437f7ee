#pragma once
// A force and the torque it exerts about a reference point, per unit pressure (m^2, m^3): Eigen value type.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace facetray {

struct Wrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  Wrench& operator+=(const Wrench& o) {
    force += o.force;
    torque += o.torque;
    return *this;
  }
  // The same load about another point c, given the point r_ref it is now about: T_c = T_ref + (r_ref - c) x F.
  Wrench about(const Eigen::Vector3d& r_ref, const Eigen::Vector3d& c) const {
    return {force, torque + (r_ref - c).cross(force)};
  }
};

// Aerodynamic rate derivatives per unit q about the reference point p (docs/physics.md, "Aerodynamic rate
// derivatives"): force(i, k) = d(F_i/q)/dOmega_k (m^3), torque(i, k) = d(T_i/q)/dOmega_k (m^4), at Omega = 0,
// where Omega = omega / V (1/m) and omega is the body rate. F(omega) ~ F + q force * omega / V.
struct DragRate {
  Eigen::Matrix3d force = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d torque = Eigen::Matrix3d::Zero();
};

}  // namespace facetray
