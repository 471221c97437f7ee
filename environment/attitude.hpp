#pragma once
// Attitude providers: the body attitude q_BN (environment/frames.hpp convention) as a function of time and orbit
// state (docs/environment.md, "Attitude").
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace facetray::env {

// What an attitude law may look at, all in ECI.
struct AttitudeInput {
  double t = 0.0;                                    // s since the orbit epoch
  Eigen::Vector3d r = Eigen::Vector3d::Zero();       // m, spacecraft position
  Eigen::Vector3d v = Eigen::Vector3d::Zero();       // m/s, inertial velocity
  Eigen::Vector3d r_sun = Eigen::Vector3d::UnitX();  // m, Earth-to-Sun vector
};

class AttitudeProvider {
 public:
  virtual ~AttitudeProvider() = default;
  // q_BN, unit, scalar first (Eigen::Quaterniond(w, x, y, z)).
  virtual Eigen::Quaterniond attitude(const AttitudeInput& in) const = 0;
  virtual std::string describe() const = 0;
  // The times (s since the epoch) the law is defined over: all of them, but for a history file.
  virtual std::pair<double, double> span() const { return {-INFINITY, INFINITY}; }
};

// A_BN that maps the ECI target p_n exactly onto body axis p_b and puts s_n in the body (p_b, s_b) half-plane
// (TRIAD, Shuster & Oh 1981). Returns false (and leaves `out`) when p_n and s_n are parallel.
bool two_axis_dcm(const Eigen::Vector3d& p_b, const Eigen::Vector3d& s_b, const Eigen::Vector3d& p_n,
                  const Eigen::Vector3d& s_n, Eigen::Matrix3d& out);

// A constant q_BN (normalised; InputError if zero or not finite).
class InertialAttitude final : public AttitudeProvider {
 public:
  explicit InertialAttitude(const Eigen::Quaterniond& q_bn);
  Eigen::Quaterniond attitude(const AttitudeInput&) const override { return q_; }
  std::string describe() const override;

 private:
  Eigen::Quaterniond q_;
};

// Nadir pointing in LVLH: body +Z to nadir (-r), body +Y along -(r x v) (negative orbit normal), body +X = Y x Z
// (along the velocity for a circular orbit); then a yaw turn by `yaw_rad` about body +Z (+X towards +Y).
class NadirAttitude final : public AttitudeProvider {
 public:
  explicit NadirAttitude(double yaw_rad = 0.0);
  Eigen::Quaterniond attitude(const AttitudeInput& in) const override;
  std::string describe() const override;

 private:
  double yaw_;
};

// Body axis `axis` (unit, body) exactly at the Sun (spacecraft-to-Sun), body axis `secondary` as close as possible
// to the orbit normal r x v (falling back to ECI +Z, then ECI +X, when the Sun lies along it).
class SunPointingAttitude final : public AttitudeProvider {
 public:
  SunPointingAttitude(const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ(),
                      const Eigen::Vector3d& secondary = Eigen::Vector3d::UnitY());
  Eigen::Quaterniond attitude(const AttitudeInput& in) const override;
  std::string describe() const override;

 private:
  Eigen::Vector3d axis_, secondary_;
};

// Body axis `axis` along v_rel = v - omega_E x r, body axis `secondary` as close as possible to nadir.
class VelocityAttitude final : public AttitudeProvider {
 public:
  VelocityAttitude(const Eigen::Vector3d& axis = Eigen::Vector3d::UnitX(),
                   const Eigen::Vector3d& secondary = Eigen::Vector3d::UnitZ());
  Eigen::Quaterniond attitude(const AttitudeInput& in) const override;
  std::string describe() const override;

 private:
  Eigen::Vector3d axis_, secondary_;
};

// A CSV attitude history: time_s (since the orbit epoch), q0 (scalar), q1, q2, q3 per row; spherical linear
// interpolation between rows (shorter arc). InputError (file:line) on bad rows, a norm off 1 by more than
// `norm_tolerance` (rows within it are normalised), times that do not strictly increase, fewer than two rows;
// attitude() throws InputError for a time outside the file's range.
class CsvAttitude final : public AttitudeProvider {
 public:
  explicit CsvAttitude(const std::filesystem::path& path, double norm_tolerance = 1e-3);
  Eigen::Quaterniond attitude(const AttitudeInput& in) const override;
  std::string describe() const override;
  std::pair<double, double> span() const override { return {times_.front(), times_.back()}; }

 private:
  std::string file_;
  std::vector<double> times_;
  std::vector<Eigen::Quaterniond> q_;
};

// The body axis named by "+x" .. "-z" (a bare "x" means "+x"); InputError prefixed by `where` otherwise.
Eigen::Vector3d parse_body_axis(const std::string& text, const std::string& where);

// Parses an attitude spec: nadir[:yaw=DEG] | inertial:q=W,X,Y,Z | sun[:axis=AX][,secondary=AX] |
// velocity[:axis=AX][,secondary=AX] | file:PATH, with AX one of +x -x +y -y +z -z. InputError prefixed by `where`.
std::unique_ptr<AttitudeProvider> make_attitude(const std::string& spec, const std::string& where);

}  // namespace facetray::env
