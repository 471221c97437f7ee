// Attitude providers and the attitude-spec parser (environment/attitude.hpp).
#include "environment/attitude.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <sstream>

#include "environment/constants.hpp"
#include "environment/csv_rows.hpp"
#include "environment/frames.hpp"
#include "tables/input_error.hpp"

namespace facetray::env {

namespace {

std::string num(double x) {
  std::ostringstream s;
  s.precision(10);
  s << x;
  return s.str();
}

std::string axis_name(const Eigen::Vector3d& a) {
  const char* names[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k)
    if (std::abs(std::abs(a[k]) - 1.0) < 1e-12) return std::string(a[k] > 0 ? "+" : "-") + names[k];
  return "(" + num(a.x()) + "," + num(a.y()) + "," + num(a.z()) + ")";
}

// Two unit body axes that are not parallel, or InputError.
void check_axes(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::string& who) {
  if (!a.allFinite() || !b.allFinite() || a.norm() < 1e-12 || b.norm() < 1e-12)
    throw InputError(who + ": body axes must be finite and nonzero");
  if (a.normalized().cross(b.normalized()).norm() < 1e-6)
    throw InputError(who + ": the pointing axis " + axis_name(a) + " and the secondary axis " + axis_name(b) +
                     " must not be parallel");
}

double parse_double(const std::string& text, const std::string& where, const std::string& key) {
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(x))
    throw InputError(where + ": '" + key + "' value '" + text + "' is not a finite number");
  return x;
}

// "k1=v1,k2=v2" where a value may itself hold commas (q=w,x,y,z): a token without '=' continues the last value.
std::vector<std::pair<std::string, std::string>> parse_options(const std::string& text, const std::string& where) {
  std::vector<std::pair<std::string, std::string>> out;
  std::stringstream ss(text);
  std::string token;
  while (std::getline(ss, token, ',')) {
    const auto eq = token.find('=');
    if (eq == std::string::npos) {
      if (out.empty()) throw InputError(where + ": option '" + token + "' is not key=value");
      out.back().second += "," + token;
    } else {
      out.emplace_back(token.substr(0, eq), token.substr(eq + 1));
    }
  }
  return out;
}

Eigen::Quaterniond from_dcm(const Eigen::Matrix3d& a_bn) { return quaternion_from_dcm(a_bn); }

}  // namespace

Eigen::Vector3d parse_body_axis(const std::string& text, const std::string& where) {
  std::string s = text;
  double sign = 1.0;
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) {
    sign = s[0] == '-' ? -1.0 : 1.0;
    s = s.substr(1);
  }
  if (s == "x" || s == "X") return sign * Eigen::Vector3d::UnitX();
  if (s == "y" || s == "Y") return sign * Eigen::Vector3d::UnitY();
  if (s == "z" || s == "Z") return sign * Eigen::Vector3d::UnitZ();
  throw InputError(where + ": body axis '" + text + "' (expected one of +x -x +y -y +z -z)");
}

bool two_axis_dcm(const Eigen::Vector3d& p_b, const Eigen::Vector3d& s_b, const Eigen::Vector3d& p_n,
                  const Eigen::Vector3d& s_n, Eigen::Matrix3d& out) {
  // TRIAD: body triad [t1 t2 t3] and reference triad [u1 u2 u3] built the same way; A_BN = T U^T.
  const Eigen::Vector3d u1 = p_n.normalized();
  const Eigen::Vector3d c = u1.cross(s_n.normalized());
  if (!(c.norm() > 1e-9)) return false;
  const Eigen::Vector3d u2 = c.normalized(), u3 = u1.cross(u2);
  const Eigen::Vector3d t1 = p_b.normalized(), t2 = t1.cross(s_b.normalized()).normalized(), t3 = t1.cross(t2);
  Eigen::Matrix3d t, u;
  t << t1, t2, t3;
  u << u1, u2, u3;
  out = t * u.transpose();
  return true;
}

InertialAttitude::InertialAttitude(const Eigen::Quaterniond& q_bn) {
  const double n = q_bn.norm();
  if (!std::isfinite(n) || n < 1e-12) throw InputError("inertial attitude: the quaternion must be finite and nonzero");
  q_ = q_bn.normalized();
  if (q_.w() < 0.0) q_.coeffs() = -q_.coeffs();
}

std::string InertialAttitude::describe() const {
  return "inertial q_BN = [" + num(q_.w()) + ", " + num(q_.x()) + ", " + num(q_.y()) + ", " + num(q_.z()) + "]";
}

NadirAttitude::NadirAttitude(double yaw_rad) : yaw_(yaw_rad) {
  if (!std::isfinite(yaw_rad)) throw InputError("nadir attitude: yaw must be a finite angle");
}

Eigen::Quaterniond NadirAttitude::attitude(const AttitudeInput& in) const {
  Eigen::Matrix3d a_ln;  // LVLH: +Z to -r, +X as close as possible to v, so +Y = -(r x v)
  if (!two_axis_dcm(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), -in.r, in.v, a_ln))
    throw InputError("nadir attitude: position and velocity are parallel (no orbit plane)");
  const double c = std::cos(yaw_), s = std::sin(yaw_);
  Eigen::Matrix3d a_bl;  // frame rotation by +yaw about +Z: body +X turns from LVLH +X towards LVLH +Y
  a_bl << c, s, 0, -s, c, 0, 0, 0, 1;
  return from_dcm(a_bl * a_ln);
}

std::string NadirAttitude::describe() const { return "nadir (LVLH), yaw " + num(yaw_ / kDeg) + " deg"; }

SunPointingAttitude::SunPointingAttitude(const Eigen::Vector3d& axis, const Eigen::Vector3d& secondary)
    : axis_(axis.normalized()), secondary_(secondary.normalized()) {
  check_axes(axis, secondary, "sun attitude");
}

Eigen::Quaterniond SunPointingAttitude::attitude(const AttitudeInput& in) const {
  const Eigen::Vector3d sun = in.r_sun - in.r;  // spacecraft to Sun
  const Eigen::Vector3d normal = in.r.cross(in.v);
  Eigen::Matrix3d a;
  // Secondary target: the orbit normal; ECI +Z, then +X, where the Sun lies along it.
  for (const Eigen::Vector3d& target :
       {normal, Eigen::Vector3d(Eigen::Vector3d::UnitZ()), Eigen::Vector3d(Eigen::Vector3d::UnitX())})
    if (target.norm() > 0.0 && two_axis_dcm(axis_, secondary_, sun, target, a)) return from_dcm(a);
  throw InputError("sun attitude: the Sun direction is not defined");
}

std::string SunPointingAttitude::describe() const {
  return "sun pointing, body " + axis_name(axis_) + " to the Sun, body " + axis_name(secondary_) +
         " towards the orbit normal";
}

VelocityAttitude::VelocityAttitude(const Eigen::Vector3d& axis, const Eigen::Vector3d& secondary)
    : axis_(axis.normalized()), secondary_(secondary.normalized()) {
  check_axes(axis, secondary, "velocity attitude");
}

Eigen::Quaterniond VelocityAttitude::attitude(const AttitudeInput& in) const {
  Eigen::Matrix3d a;
  if (!two_axis_dcm(axis_, secondary_, relative_velocity(in.r, in.v), -in.r, a))
    throw InputError("velocity attitude: v_rel is parallel to nadir");
  return from_dcm(a);
}

std::string VelocityAttitude::describe() const {
  return "velocity aligned, body " + axis_name(axis_) + " along v_rel, body " + axis_name(secondary_) +
         " towards nadir";
}

CsvAttitude::CsvAttitude(const std::filesystem::path& path, double norm_tolerance) : file_(path.string()) {
  const auto rows = read_numeric_csv(path, 5, "time_s, q0, q1, q2, q3");
  for (const auto& row : rows) {
    const double t = row.values[0];
    Eigen::Quaterniond q(row.values[1], row.values[2], row.values[3], row.values[4]);
    const double n = q.norm();
    if (!(std::abs(n - 1.0) <= norm_tolerance))
      throw InputError(located(file_, row.line,
                               "quaternion norm " + num(n) + " differs from 1 by more than " + num(norm_tolerance) +
                                   " (expected a unit q = [w, x, y, z])"));
    if (!times_.empty() && !(t > times_.back()))
      throw InputError(located(file_, row.line,
                               "time " + num(t) + " s does not increase (previous row: " + num(times_.back()) + " s)"));
    times_.push_back(t);
    q_.push_back(q.normalized());
  }
  if (times_.size() < 2) throw InputError(located(file_, 0, "an attitude history needs at least two rows"));
}

Eigen::Quaterniond CsvAttitude::attitude(const AttitudeInput& in) const {
  const double t = in.t;
  if (!(t >= times_.front() && t <= times_.back()))
    throw InputError(file_ + ": time " + num(t) + " s is outside the attitude history's range [" + num(times_.front()) +
                     ", " + num(times_.back()) + "] s");
  const size_t k = std::min(static_cast<size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin()),
                            times_.size() - 1) -
                   1;
  const double f = (t - times_[k]) / (times_[k + 1] - times_[k]);
  // Spherical linear interpolation (Shoemake 1985); Eigen's slerp takes the shorter arc between q and -q.
  Eigen::Quaterniond q = q_[k].slerp(f, q_[k + 1]).normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}

std::string CsvAttitude::describe() const { return "attitude history " + file_; }

std::unique_ptr<AttitudeProvider> make_attitude(const std::string& spec, const std::string& where) {
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : spec.substr(colon + 1);
  if (kind == "file") {
    if (rest.empty()) throw InputError(where + ": 'file:' needs a path (file:PATH)");
    return std::make_unique<CsvAttitude>(rest);
  }
  const auto options = parse_options(rest, where);
  auto unknown = [&](const std::string& key, const std::string& allowed) {
    throw InputError(where + ": unknown option '" + key + "' for attitude '" + kind + "' (allowed: " + allowed + ")");
  };
  if (kind == "nadir") {
    double yaw = 0.0;
    for (const auto& [k, v] : options) {
      if (k != "yaw") unknown(k, "yaw");
      yaw = parse_double(v, where, k);
    }
    return std::make_unique<NadirAttitude>(yaw * kDeg);
  }
  if (kind == "inertial") {
    std::optional<Eigen::Quaterniond> q;
    for (const auto& [k, v] : options) {
      if (k != "q") unknown(k, "q");
      std::stringstream ss(v);
      std::string part;
      std::vector<double> c;
      while (std::getline(ss, part, ',')) c.push_back(parse_double(part, where, k));
      if (c.size() != 4) throw InputError(where + ": 'q' needs four numbers w,x,y,z (scalar first)");
      q = Eigen::Quaterniond(c[0], c[1], c[2], c[3]);
      if (std::abs(q->norm() - 1.0) > 1e-3)
        throw InputError(where + ": 'q' has norm " + num(q->norm()) + "; expected a unit quaternion w,x,y,z");
    }
    if (!q) throw InputError(where + ": 'inertial' needs q=w,x,y,z (scalar-first q_BN)");
    return std::make_unique<InertialAttitude>(*q);
  }
  if (kind == "sun" || kind == "velocity") {
    Eigen::Vector3d axis = kind == "sun" ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
    Eigen::Vector3d secondary = kind == "sun" ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
    for (const auto& [k, v] : options) {
      if (k == "axis")
        axis = parse_body_axis(v, where);
      else if (k == "secondary")
        secondary = parse_body_axis(v, where);
      else
        unknown(k, "axis, secondary");
    }
    check_axes(axis, secondary, where);
    if (kind == "sun") return std::make_unique<SunPointingAttitude>(axis, secondary);
    return std::make_unique<VelocityAttitude>(axis, secondary);
  }
  throw InputError(where + ": unknown attitude '" + spec +
                   "' (expected nadir[:yaw=DEG], inertial:q=W,X,Y,Z, sun[:axis=AX], velocity[:axis=AX] or file:PATH)");
}

}  // namespace facetray::env
