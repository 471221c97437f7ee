#pragma once
// Mass budgets of the attitude samples (docs/sample-spacecraft.md): each item is a mass, a centroid and its
// centroidal second moment S = integral (r - c)(r - c)^T dm; the sum about the centre of mass gives I = tr(J) 1 - J.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace facetray {

struct MassItem {
  std::string what;  // the budget line in the docs
  double m = 0.0;    // kg
  Eigen::Vector3d c = Eigen::Vector3d::Zero();  // centroid, metres, body frame
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();  // kg m^2, centroidal second moment (not the inertia)
};

// Centroidal second moments of the standard shapes (Meriam & Kraige, Dynamics, App. B; I = tr(S) 1 - S).
inline MassItem solid_box_item(std::string what, double m, const Eigen::Vector3d& c, const Eigen::Vector3d& size) {
  return {std::move(what), m, c, Eigen::Vector3d(size.cwiseProduct(size) * (m / 12.0)).asDiagonal()};
}
// Thin rectangular plate: length a along unit u, b along unit v (u . v = 0).
inline MassItem thin_plate_item(std::string what, double m, const Eigen::Vector3d& c, const Eigen::Vector3d& u,
                                double a, const Eigen::Vector3d& v, double b) {
  return {std::move(what), m, c, (a * a * u * u.transpose() + b * b * v * v.transpose()) * (m / 12.0)};
}
// Slender rod of length l along unit e.
inline MassItem thin_rod_item(std::string what, double m, const Eigen::Vector3d& c, const Eigen::Vector3d& e,
                              double l) {
  return {std::move(what), m, c, e * e.transpose() * (m * l * l / 12.0)};
}
// Solid circular cylinder, axis body z: S = diag(m r^2/4, m r^2/4, m h^2/12), so I_z = m r^2/2.
inline MassItem solid_cylinder_z_item(std::string what, double m, const Eigen::Vector3d& c, double r, double h) {
  return {std::move(what), m, c, Eigen::Vector3d(m * r * r / 4, m * r * r / 4, m * h * h / 12).asDiagonal()};
}
// Thin-walled open tube, axis body z: the wall at radius r gives S = diag(m r^2/2, m r^2/2, m h^2/12).
inline MassItem thin_tube_z_item(std::string what, double m, const Eigen::Vector3d& c, double r, double h) {
  return {std::move(what), m, c, Eigen::Vector3d(m * r * r / 2, m * r * r / 2, m * h * h / 12).asDiagonal()};
}

struct MassSummary {
  double mass = 0.0;
  Eigen::Vector3d centre_of_mass = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // kg m^2 about the centre of mass, body axes
};

// Parallel-axis (Huygens-Steiner) sum of the items about their common centre of mass.
inline MassSummary sum_mass_items(const std::vector<MassItem>& items) {
  MassSummary out;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // integral r r^T dm about the body origin
  for (const MassItem& it : items) {
    out.mass += it.m;
    first += it.m * it.c;
    second += it.S + it.m * it.c * it.c.transpose();
  }
  out.centre_of_mass = first / out.mass;
  const Eigen::Matrix3d j = second - out.mass * out.centre_of_mass * out.centre_of_mass.transpose();
  out.inertia = j.trace() * Eigen::Matrix3d::Identity() - j;
  return out;
}

}  // namespace facetray
