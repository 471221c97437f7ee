// The facet force laws (solver/facet_laws.hpp, docs/physics.md): SRP optics and the drag / gas-surface models.
// Each formula lives here once, with its literature reference; the solver only sums these per facet.
#include "solver/facet_laws.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <vector>

#include "geometry/error.hpp"

namespace facetray::physics {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInvSqrtPi = std::numbers::inv_sqrtpi;
const double kSqrtPi = std::sqrt(kPi);

// The two Maxwellian flux integrals every thermal model shares, at x = s c.
struct Flux {
  double e;    // exp(-s^2 c^2)
  double E;    // 1 + erf(s c), as erfc(-s c) so lee-side values (s c << 0) keep full relative precision
  double sin;  // sin(delta) >= 0
};

Flux flux(double c, double s) {
  const double x = s * c;
  return {std::exp(-x * x), std::erfc(-x), std::sqrt(std::max(0.0, 1.0 - c * c))};
}

// 1 + alpha (T_w / T_i - 1), the energy-accommodation factor of Sentman and Cook; >= 0 for alpha in [0, 1].
double accommodation_factor(double alpha, double T_wall, double T_i) {
  return std::max(0.0, 1.0 + alpha * (T_wall / T_i - 1.0));
}

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

}  // namespace

Eigen::Vector3d srp_facet(const Eigen::Vector3d& S, const Eigen::Vector3d& n, double cos_theta, double a_proj,
                          double rho_s, double rho_d) {
  if (!(cos_theta > 0.0)) return Eigen::Vector3d::Zero();  // unlit side: no photons arrive
  // Wertz (1978) / Montenbruck & Gill (2000) eq. 3.76: absorbed + specular + Lambertian-diffuse momentum.
  return -a_proj * ((1.0 - rho_s) * S + (2.0 * rho_s * cos_theta + (2.0 / 3.0) * rho_d) * n);
}

Eigen::Vector3d lambertian_recoil(const Eigen::Vector3d& n, double power) { return -(2.0 / 3.0) * power * n; }

Eigen::Vector3d thermal_reemission(const Eigen::Vector3d& n, double cos_theta, double a_proj, double rho_s,
                                   double rho_d, double own, double other) {
  if (!(cos_theta > 0.0)) return Eigen::Vector3d::Zero();
  // What the lit side absorbs leaves both sides as Lambertian emission: recoil -2/3 P_i n_i per side.
  return lambertian_recoil(n, (1.0 - rho_s - rho_d) * a_proj * (own - other));
}

PressureShear sentman(double c, double s, double alpha, double T_wall, double T_inf) {
  const Flux f = flux(c, s);
  // Sentman (1961) with Schamberg's accommodation and Moe et al. (2004)'s sqrt(2/3) form (ADBSat coeff_sentman.m):
  // V_r/V = sqrt(2/3 [1 + alpha (T_w/T_i - 1)]), T_i = 2/3 s^2 T_inf.
  const double vr = std::sqrt((2.0 / 3.0) * accommodation_factor(alpha, T_wall, incident_temperature(s, T_inf)));
  PressureShear out;
  // Sentman (1961): incident normal momentum + 1/2 (V_r/V) x diffuse re-emission.
  out.cp = (c * c + 0.5 / (s * s)) * f.E + c * kInvSqrtPi / s * f.e +
           0.5 * vr * (kSqrtPi * c * f.E + f.e / s);
  // Sentman (1961): incident tangential momentum only (diffuse re-emission carries none).
  out.ctau = f.sin * (c * f.E + f.e * kInvSqrtPi / s);
  return out;
}

PressureShear schaaf_chambre(double c, double s, double sigma_n, double sigma_t, double T_wall, double T_inf) {
  const Flux f = flux(c, s);
  const double rw = std::sqrt(T_wall / T_inf);
  const double sc = s * c;
  PressureShear out;
  // Schaaf & Chambre (1958), flat plate with normal / tangential momentum accommodation (ADBSat coeff_schaaf.m).
  out.cp = (((2.0 - sigma_n) * sc * kInvSqrtPi + 0.5 * sigma_n * rw) * f.e +
            ((2.0 - sigma_n) * (0.5 + sc * sc) + 0.5 * sigma_n * rw * kSqrtPi * sc) * f.E) /
           (s * s);
  // Schaaf & Chambre (1958): c_tau = sigma_t sin(delta)/(sqrt(pi) s) [e^(-s^2c^2) + sqrt(pi) s c (1 + erf(sc))].
  out.ctau = sigma_t * f.sin * kInvSqrtPi / s * (f.e + kSqrtPi * sc * f.E);
  return out;
}

PressureShear newton(double c) {
  // Newtonian impact (Newton's sine-squared law; ADBSat coeff_newton.m): normal momentum lost, none on the lee.
  if (!(c > 0.0)) return {};
  return {2.0 * c * c, 0.0};
}

double cook_cd(double c, double s, double alpha, double T_wall, double T_inf) {
  if (!(c > 0.0)) return 0.0;  // hyperthermal: no molecule reaches a facet facing away
  const double T_i = incident_temperature(s, T_inf);
  // Cook (1965), hyperthermal diffuse flat plate on its own area: c_d = 2c[1 + 2/3 sqrt(1 + alpha(T_w/T_i - 1)) c].
  return 2.0 * c * (1.0 + (2.0 / 3.0) * std::sqrt(accommodation_factor(alpha, T_wall, T_i)) * c);
}

double sphere_cd_diffuse(double s, double T_wall, double T_inf) {
  const double s2 = s * s;
  // Schaaf & Chambre (1958) sphere, diffuse re-emission at T_w (cf. Bird 1994, free-molecule sphere), on pi R^2.
  return std::exp(-s2) * (2.0 * s2 + 1.0) / (kSqrtPi * s2 * s) +
         std::erf(s) * (4.0 * s2 * s2 + 4.0 * s2 - 1.0) / (2.0 * s2 * s2) +
         (2.0 * kSqrtPi / (3.0 * s)) * std::sqrt(T_wall / T_inf);
}

double thermal_speed_ratio(double velocity, double T_inf, double molar_mass) {
  // s = V / c_mp with the most probable thermal speed c_mp = sqrt(2 k T / m) (Schaaf & Chambre 1958).
  return velocity / std::sqrt(2.0 * kBoltzmann * T_inf / (molar_mass * kAtomicMassUnit));
}

double incident_temperature(double s, double T_inf) {
  // 3/2 k T_i = 1/2 m V^2 and s^2 = m V^2 / (2 k T_inf) give T_i = 2/3 s^2 T_inf (Sentman 1961; Cook 1965).
  return (2.0 / 3.0) * s * s * T_inf;
}

std::string to_string(DragModel m) {
  switch (m) {
    case DragModel::flat_plate: return "flat_plate";
    case DragModel::newton: return "newton";
    case DragModel::sentman: return "sentman";
    case DragModel::schaaf_chambre: return "schaaf_chambre";
    case DragModel::cook: return "cook";
  }
  return "unknown";
}

std::optional<DragModel> drag_model_from_string(const std::string& name) {
  for (DragModel m : {DragModel::flat_plate, DragModel::newton, DragModel::sentman, DragModel::schaaf_chambre,
                      DragModel::cook})
    if (to_string(m) == name) return m;
  return std::nullopt;
}

DragEnvironment resolve_drag(const DragSpec& spec, const std::string& file) {
  const std::string where = located(file, spec.line, "");
  const auto model = drag_model_from_string(spec.model);
  if (!model)
    throw InputError(where + "[drag] key 'model': unknown model '" + spec.model +
                     "' (expected flat_plate, newton, sentman, schaaf_chambre or cook)");

  // Any value that is given must be usable, whichever model reads it.
  const std::pair<const char*, const std::optional<double>*> given[] = {
      {"speed_ratio", &spec.speed_ratio}, {"velocity", &spec.velocity},
      {"temperature", &spec.temperature}, {"molar_mass", &spec.molar_mass}};
  for (const auto& [key, value] : given)
    if (value->has_value() && !(std::isfinite(**value) && **value > 0.0))
      throw InputError(where + "[drag] key '" + key + "': expected a positive number, got " + fmt(**value));

  DragEnvironment env;
  env.model = *model;
  if (env.model == DragModel::flat_plate || env.model == DragModel::newton) return env;  // no free stream needed

  // Thermal models: T_inf, and s either given or from velocity + molar mass (+ T_inf).
  const std::string needs = "[drag] model '" + spec.model + "' needs ";
  std::vector<std::string> missing;
  if (!spec.temperature) missing.push_back("'temperature' (free-stream temperature, K)");
  if (!spec.speed_ratio) {
    if (spec.velocity && !spec.molar_mass) missing.push_back("'molar_mass' (with 'velocity'; or give 'speed_ratio')");
    else if (!spec.velocity && spec.molar_mass) missing.push_back("'velocity' (with 'molar_mass'; or give 'speed_ratio')");
    else if (!spec.velocity) missing.push_back("'speed_ratio' (or 'velocity' + 'molar_mass')");
  }
  if (!missing.empty()) {
    std::string list = missing[0];
    for (size_t i = 1; i < missing.size(); ++i) list += " and " + missing[i];
    throw InputError(where + needs + list);
  }

  env.temperature = *spec.temperature;
  if (spec.velocity && spec.molar_mass) {
    const double s = thermal_speed_ratio(*spec.velocity, env.temperature, *spec.molar_mass);
    // Both ways of giving s: they must describe the same stream (1e-3 relative allows rounded input).
    if (spec.speed_ratio && std::abs(*spec.speed_ratio - s) > 1e-3 * s)
      throw InputError(where + "[drag] key 'speed_ratio': " + fmt(*spec.speed_ratio) +
                       " disagrees with s = " + fmt(s) + " from 'velocity', 'temperature' and 'molar_mass'");
    env.speed_ratio = spec.speed_ratio ? *spec.speed_ratio : s;
  } else {
    env.speed_ratio = *spec.speed_ratio;
  }
  return env;
}

Eigen::Vector3d facet_drag(const DragEnvironment& env, const Material& m, const Eigen::Vector3d& n,
                           const Eigen::Vector3d& dir, double area) {
  const double c = n.dot(dir);
  switch (env.model) {
    case DragModel::flat_plate:
      // Flat-plate law: F = -q C_D A (n.dir) dir on the windward side only.
      return c > 0.0 ? Eigen::Vector3d(-m.drag_cd * area * c * dir) : Eigen::Vector3d::Zero();
    case DragModel::cook:
      // Cook (1965) is a drag coefficient: the force is along the flow, -dir.
      return -area * cook_cd(c, env.speed_ratio, m.accommodation, m.wall_temperature, env.temperature) * dir;
    case DragModel::newton:
    case DragModel::sentman:
    case DragModel::schaaf_chambre: break;
  }
  PressureShear ps;
  if (env.model == DragModel::newton) ps = newton(c);
  else if (env.model == DragModel::sentman)
    ps = sentman(c, env.speed_ratio, m.accommodation, m.wall_temperature, env.temperature);
  else
    ps = schaaf_chambre(c, env.speed_ratio, m.sigma_n, m.sigma_t, m.wall_temperature, env.temperature);
  // t = unit tangential part of the stream direction -dir: the shear pushes the facet downstream.
  const Eigen::Vector3d tangential = -dir + c * n;
  const double sin_delta = tangential.norm();
  const Eigen::Vector3d t = sin_delta > 1e-12 ? Eigen::Vector3d(tangential / sin_delta) : Eigen::Vector3d::Zero();
  return area * (ps.ctau * t - ps.cp * n);
}

Eigen::Vector3d facet_drag_local(const DragEnvironment& env, const Material& m, const Eigen::Vector3d& n,
                                 const Eigen::Vector3d& u, double area) {
  const double speed = u.norm();  // local speed / V
  if (!(speed > 0.0)) return Eigen::Vector3d::Zero();
  DragEnvironment local = env;
  local.speed_ratio = env.speed_ratio * speed;  // s = V |u| / c_mp: T_i follows inside the laws
  // Per unit q of the reference point: the local dynamic pressure is |u|^2 q.
  return speed * speed * facet_drag(local, m, n, u / speed, area);
}

Eigen::Matrix3d facet_drag_jacobian(const DragEnvironment& env, const Material& m, const Eigen::Vector3d& n,
                                    const Eigen::Vector3d& dir) {
  const double c = n.dot(dir);
  switch (env.model) {
    case DragModel::flat_plate:
      // h(u) = -C_D (n.u) u for n.u > 0: dh/du = -C_D (u n^T + (n.u) I).
      if (!(c > 0.0)) return Eigen::Matrix3d::Zero();
      return -m.drag_cd * (dir * n.transpose() + c * Eigen::Matrix3d::Identity());
    case DragModel::newton:
      // h(u) = -2 (n.u)^2 n for n.u > 0: dh/du = -4 (n.u) n n^T.
      if (!(c > 0.0)) return Eigen::Matrix3d::Zero();
      return -4.0 * c * n * n.transpose();
    case DragModel::sentman:
    case DragModel::schaaf_chambre:
    case DragModel::cook: break;
  }
  // Central difference: truncation ~ eps^2 |h'''| / 6 with |h'''| ~ s^3 (erf / exp of s c), rounding ~ 1e-16 / eps,
  // and sin(delta) = sqrt(1 - c^2) loses ~1e-16 / eps^2 relative at normal incidence: eps = 1e-4 / max(1, s) keeps
  // all three near or below 1e-6 relative for s up to ~20.
  const double eps = 1e-4 / std::max(1.0, env.speed_ratio);
  Eigen::Matrix3d J;
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d e = eps * Eigen::Vector3d::Unit(j);
    J.col(j) = (facet_drag_local(env, m, n, dir + e, 1.0) - facet_drag_local(env, m, n, dir - e, 1.0)) / (2.0 * eps);
  }
  return J;
}

}  // namespace facetray::physics
