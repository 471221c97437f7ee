#pragma once
// Per-direction ray-traced SRP and drag: one pass of parallel rays along -dir over the model's projected disc.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/geometry.hpp"
#include "tables/wrench.hpp"

namespace facetray {

class Scene;
class Footprint;
class LightChains;

// Per-material linear terms of the SRP and flat-plate drag laws (docs/physics.md, "basis"):
//   F_srp = absorb + rho_s * specular + rho_d * diffuse,   F_drag = C_D * drag.
struct MaterialBasis {
  Wrench absorb, specular, diffuse, drag;
};

// How the rays are used (docs/solver.md, "Two ray methods"). exact_sum: the exact unshadowed facet sum minus a
// ray-traced shadow correction (all hits along each ray): exact where nothing is shadowed. first_hit: the facet
// laws integrated over the first surface each ray meets, as the classic pixel array does, with the rays stopping
// there: cheaper wherever much lies hidden behind that surface. automatic picks per direction from the first
// pass: exact_sum where the sides facing dir hardly exceed the lit area (little is hidden), else first_hit.
enum class SolverMethod : uint8_t { automatic, exact_sum, first_hit };
const char* to_string(SolverMethod m);  // "auto", "exact-sum", "first-hit"
std::optional<SolverMethod> solver_method_from_string(const std::string& name);  // nullopt if unknown

// The library's own defaults are a fixed pixel (R/128, depth 2); settings_from_model gives a model without a
// [rays] table the default tolerance instead, as `facetray solve` and `build` do.
struct SolverSettings {
  double pixel = 0.0;       // m; 0 = R/128, or R/64 as the start of a tolerance search
  double tolerance = 0.0;   // target relative error of |F|; 0 = pixel size alone decides
  int max_depth = 2;        // adaptive levels: a pixel on an edge is split 2x2 up to this many times
  bool adaptive = true;
  bool jitter = true;       // stratified jitter inside each (sub)pixel, from a fixed per-pixel seed
  uint64_t seed = 0x5eedfaceULL;
  bool basis = false;       // also fill DirectionResult::basis
  bool parallel = true;     // TBB over fixed tiles inside one direction
  double max_pass_bytes = double(size_t(1) << 30);  // pixel arrays of one direction's pass; bounds the pixel
  SolverMethod method = SolverMethod::automatic;
  // automatic: exact_sum when (facing exposed projected area) / (lit area of the probe) <= 1 + this. Measured
  // ratios over 16 directions (bench_accuracy's): sample spacecraft 1.04-1.37, where the exact sum is the faster
  // at equal error; LRO 1.6-2.1 and Aquarius 3.5-4.9, where first-hit is (docs/performance.md).
  double hidden_fraction = 0.5;
  // Reflections and re-emission followed on (docs/physics.md, "Reflections and re-emission"): secondary rays per
  // chain after the primary hit (0 = the classic facet law), and cosine-weighted rays per Lambertian part at the
  // primary hit (0 = Lambertian light is not followed). bounces > 0 needs the first-hit method and no basis.
  int bounces = 0;
  int diffuse_samples = 0;
  // Aerodynamic rate derivatives (docs/physics.md, "Aerodynamic rate derivatives"): also fill
  // DirectionResult::drag_rate, d(F/q)/dOmega and d(T/q)/dOmega at Omega = 0, from the same ray hits.
  bool rate_derivatives = false;
  // A rotating body: Omega = omega / V (1/m, body axes). When set, the drag is solved with the local flow
  // u = dir + Omega x (x - p) at every ray hit and surface point, shadows still from dir (a check of drag_rate).
  std::optional<Eigen::Vector3d> body_rate;
};

// Where the incident power P lit_area went, as fractions of it (docs/physics.md, "Energy bookkeeping"); they add
// up to 1. in_flight: light leaving a surface along a path no ray followed (all reflected and emitted light when
// bounces = 0), counted as escaping by the facet law.
struct EnergyBudget {
  double retained = 0.0;           // absorbed and not re-emitted
  double reflected_escaped = 0.0;  // reflected, then seen to leave the spacecraft
  double emitted_escaped = 0.0;    // re-emitted (thermal = "equilibrium"), then seen to leave
  double in_flight = 0.0;
  double retained_standard_error = 0.0;  // of the diffuse samples' Monte Carlo estimate of `retained`
};

struct DirectionResult {
  Eigen::Vector3d dir = Eigen::Vector3d::Zero();  // unit, body frame, toward the Sun / along v_rel
  Wrench srp;                                     // per unit radiation pressure P
  Wrench drag;                                    // per unit dynamic pressure q (at the local flow with a body rate)
  double lit_area = 0.0;                          // m^2, cross-section perpendicular to dir that the rays hit
  uint64_t rays = 0;                              // every ray cast, secondary_rays included
  uint64_t secondary_rays = 0;                    // of the light chains (bounces > 0)
  uint32_t deepest_stack = 0;                     // most hits one ray collected (all are kept, none dropped)
  SolverMethod method = SolverMethod::exact_sum;  // the method this direction used (never automatic)
  bool tolerance_met = true;                      // false: a tolerance was set and the finest pixel allowed
                                                  // (R/4096 or the memory budget) still estimates more error
  double err_srp_force = 0.0, err_srp_torque = 0.0;    // estimated absolute error (m^2, m^3)
  double err_drag_force = 0.0, err_drag_torque = 0.0;
  double tessellation_area = 0.0;                 // m^2, STEP/IGES: Geometry::tessellation_area, whose force
                                                  // bound is included in the err_* above (docs/step-iges.md)
  EnergyBudget energy;
  // Light in flight could change the SRP force by at most 2 x its power (a full reversal), the torque by that
  // times the farthest lever arm: m^2, m^3. Included in err_srp_* when bounces > 0 (the classic law's own
  // estimate is left as it was for bounces = 0).
  double err_srp_force_in_flight = 0.0, err_srp_torque_in_flight = 0.0;
  // Standard error (1 sigma) of the diffuse samples, m^2 and m^3; kErrorSigmas times it is in err_srp_*.
  double err_srp_force_monte_carlo = 0.0, err_srp_torque_monte_carlo = 0.0;
  std::vector<MaterialBasis> basis;               // per material, when SolverSettings::basis
  DragRate drag_rate;                             // m^3, m^4; when SolverSettings::rate_derivatives (else zero)
};

// The accuracy a model gets when neither it nor the command line sets a pixel or a tolerance: a fixed pixel
// cannot promise any one direction's accuracy on a real CAD mesh (docs/solver.md, "Accuracy settings").
inline constexpr double kDefaultTolerance = 3e-3;

// The reported error is this many standard deviations of the boundary-cell model (ray_pass.cpp). The model sees
// only edges that samples straddle; 4 rather than 3 covers what it misses (sub-pixel features) in >= 99 % of the
// cases bench_accuracy measures against the independent reference (docs/solver.md, "Error estimate").
inline constexpr double kErrorSigmas = 4.0;

// What the command line or a Python call sets over the model's [rays] table (pixel in metres).
struct RayOverrides {
  std::optional<double> pixel, tolerance;
  std::optional<int> max_depth;
  std::optional<SolverMethod> method;
  std::optional<int> bounces, diffuse_samples;
};

// Solver settings from the model's [rays] table and any overrides: a pixel with no tolerance anywhere is a fixed
// pixel; with one it is where the search starts; neither gives kDefaultTolerance from R/64.
SolverSettings settings_from_model(const ModelSpec& spec, const RayOverrides& overrides = {});

class Solver {
 public:
  Solver(const Geometry& geometry, SolverSettings settings);
  ~Solver();
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  // Thread-safe; identical results for any thread count. dir need not be normalised but must be finite, nonzero.
  DirectionResult solve(const Eigen::Vector3d& dir) const;

  // What solve(dir) is expected to cost relative to this model's other directions, for scheduling table shards
  // and MPI ranks (never for results): the exposed area facing dir (m^2), which bounds the hits a pass collects.
  double expected_cost(const Eigen::Vector3d& dir) const;

  const Geometry& geometry() const { return geometry_; }
  const SolverSettings& settings() const { return settings_; }
  const Scene& scene() const { return *scene_; }

 private:
  double finest_pixel(double radius, int k) const;  // the smallest pixel max_pass_bytes allows
  void add_tessellation_error(DirectionResult& r) const;  // STEP/IGES area change (solver.cpp)
  void add_energy(const std::vector<double>& total, double var_retained, DirectionResult& r) const;
  double farthest_arm() const;  // m: no point of the model is farther from the reference point (error bounds)
  const Geometry& geometry_;
  SolverSettings settings_;
  std::unique_ptr<Scene> scene_;
  struct DragTables;
  std::unique_ptr<DragTables> drag_;
  std::unique_ptr<Footprint> footprint_;
  std::unique_ptr<LightChains> chains_;  // bounces > 0
  bool thermal_ = false;                 // some material re-emits (thermal = "equilibrium")
};

}  // namespace facetray
