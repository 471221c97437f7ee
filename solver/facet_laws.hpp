#pragma once
// The facet force laws, one place each (docs/physics.md): SRP optics and the drag / gas-surface models.
// Conventions: dir = unit vector toward the Sun / along v_rel; n = unit normal of the facet side considered
// (pointing out of that side); c = cos(delta) = n . dir. Forces are per unit pressure (P or q = rho v^2 / 2).
#include <Eigen/Core>
#include <optional>
#include <string>

#include "geometry/model.hpp"

namespace facetray::physics {

inline constexpr double kBoltzmann = 1.380649e-23;        // J/K, exact since the 2019 SI redefinition
inline constexpr double kAtomicMassUnit = 1.66053906660e-27;  // kg, CODATA 2018; molar mass in g/mol = mass in amu

// Classic SRP facet law per unit P for projected area a_proj = A cos(theta) (Wertz 1978; Montenbruck & Gill 3.76):
// F = -a_proj [(1 - rho_s) S + (2 rho_s cos(theta) + 2/3 rho_d) n],  with cos(theta) = n . S > 0.
Eigen::Vector3d srp_facet(const Eigen::Vector3d& S, const Eigen::Vector3d& n, double cos_theta, double a_proj,
                          double rho_s, double rho_d);

// Recoil of Lambertian emission per unit P: power `power` (per unit P, m^2) leaving a flat surface of outward unit
// normal n as a cosine-law emitter carries momentum (2/3) power along n (Lambert; Milani, Nobili & Farinella
// 1987, "Non-gravitational perturbations and satellite geodesy", sec. 3.2): F = -(2/3) power n.
Eigen::Vector3d lambertian_recoil(const Eigen::Vector3d& n, double power);

// Thermal re-emission of the absorbed sunlight (1 - rho_s - rho_d) a_proj in equilibrium (docs/physics.md):
// the fractions `own` from the lit side (normal n) and `other` from the opposite side of a thin plate (normal -n),
// F = -(2/3) (1 - rho_s - rho_d) a_proj (own - other) n, with cos(theta) = n . S > 0; zero otherwise.
Eigen::Vector3d thermal_reemission(const Eigen::Vector3d& n, double cos_theta, double a_proj, double rho_s,
                                   double rho_d, double own, double other);

// Specular reflection of a ray travelling along d off a surface of unit normal n: d - 2 (d . n) n.
inline Eigen::Vector3d specular_direction(const Eigen::Vector3d& d, const Eigen::Vector3d& n) {
  return d - 2.0 * d.dot(n) * n;
}

// Normal-pressure and shear coefficients of one facet side on the area A (not the projected area):
// F = q A (c_tau t - c_p n), t = unit tangential component of -dir on the facet.
struct PressureShear {
  double cp = 0.0;
  double ctau = 0.0;
};

// Sentman (1961), diffuse re-emission with accommodation alpha; valid for any c in [-1, 1].
PressureShear sentman(double c, double s, double alpha, double T_wall, double T_inf);
// Schaaf & Chambre (1958) with normal / tangential accommodation sigma_n, sigma_t; any c in [-1, 1].
PressureShear schaaf_chambre(double c, double s, double sigma_n, double sigma_t, double T_wall, double T_inf);
// Newtonian impact: c_p = 2 c^2 for c > 0, no shear.
PressureShear newton(double c);
// Cook (1965) hyperthermal diffuse drag coefficient along the flow, on area A: c_d = 2c[1 + 2/3 sqrt(1 + alpha(Tw/Ti - 1)) c]
double cook_cd(double c, double s, double alpha, double T_wall, double T_inf);

// Closed-form sphere drag coefficient on pi R^2 for Schaaf & Chambre / Sentman with full accommodation.
double sphere_cd_diffuse(double s, double T_wall, double T_inf);

// Molecular speed ratio s = V / sqrt(2 k T_inf / m), with the molar mass in g/mol.
double thermal_speed_ratio(double velocity, double T_inf, double molar_mass);
// Incident "kinetic" temperature of the stream, 3/2 k T_i = 1/2 m V^2, i.e. T_i = 2/3 s^2 T_inf (Sentman, Cook).
double incident_temperature(double s, double T_inf);

enum class DragModel { flat_plate, newton, sentman, schaaf_chambre, cook };

// The free stream the drag models need, resolved from the model file's [drag] table.
struct DragEnvironment {
  DragModel model = DragModel::flat_plate;
  double speed_ratio = 0.0;   // s; only for the thermal models
  double temperature = 0.0;   // K, T_inf
  // True when facets facing away from the flow (c <= 0) still feel a force (thermal models).
  bool acts_on_lee_side() const { return model == DragModel::sentman || model == DragModel::schaaf_chambre; }
};

// Validates [drag]: model name, and s from speed_ratio or velocity + temperature + molar_mass (k = 1.380649e-23,
// amu = 1.66053906660e-27 kg). Throws InputError naming `file`, the line and the missing or bad key.
DragEnvironment resolve_drag(const DragSpec& spec, const std::string& file);
std::string to_string(DragModel m);
// The model for a [drag] `model` name (exact, lower case), or nullopt when the name is unknown.
std::optional<DragModel> drag_model_from_string(const std::string& name);

// Drag force per unit q on one facet side of area A with unit outward normal n, for material m.
// For c > 0 this is the full exposed facet; callers scale by the exposed fraction.
Eigen::Vector3d facet_drag(const DragEnvironment& env, const Material& m, const Eigen::Vector3d& n,
                           const Eigen::Vector3d& dir, double area);

// Drag per unit q of the reference point on a facet side that meets the local relative flow V u, u not unit
// (a rotating body: u = dir + Omega x (x - p), docs/physics.md "Aerodynamic rate derivatives"): |u|^2 times
// facet_drag at the local direction u/|u| and, for the thermal models, at the local speed ratio s |u|.
Eigen::Vector3d facet_drag_local(const DragEnvironment& env, const Material& m, const Eigen::Vector3d& n,
                                 const Eigen::Vector3d& u, double area);

// d(facet_drag_local per unit area)/du at u = dir (unit): analytic for flat_plate and newton, a central
// difference of facet_drag_local for the gas-surface laws and Cook (step 1e-4 / max(1, s), docs/physics.md).
Eigen::Matrix3d facet_drag_jacobian(const DragEnvironment& env, const Material& m, const Eigen::Vector3d& n,
                                    const Eigen::Vector3d& dir);

}  // namespace facetray::physics
