// Solver: per direction, one of two ray methods (docs/solver.md, "Two ray methods"), chosen by what lies hidden.
//
// exact_sum: for a surface nobody shadows, the facet laws summed over whole facets are exact, while any pixel grid
// only approximates its silhouette. So the rays are asked only what they alone can answer: which exposed
// surfaces lie behind the first one each ray meets. That correction vanishes identically for convex bodies.
// first_hit: on a CAD assembly most exposed area is hidden (MLI layers, internal parts, doubled shells), so the
// correction is most of the sum, its error grows with every hidden edge, and the all-hits walk costs twice a
// first-hit one. Integrating the laws over the first surface met, as the classic pixel array does, is then
// cheaper at equal error.
#include "solver/solver.hpp"

#include <algorithm>
#include <cmath>

#include "geometry/scene.hpp"
#include "solver/drag_rate.hpp"
#include "solver/exposed_sides.hpp"
#include "solver/footprint.hpp"
#include "solver/light_chains.hpp"
#include "solver/ray_pass.hpp"
#include "tables/input_error.hpp"

namespace facetray {

struct Solver::DragTables {
  physics::DragEnvironment env;
  std::vector<SideGroup> groups;
  std::unique_ptr<FacingArea> facing;
  RateLayout rate;                        // where the rate terms sit; rate.any() only when asked for
  std::unique_ptr<DragRateSurface> rate_surface;  // their unshadowed sums (rate.any())
};

const char* to_string(SolverMethod m) {
  switch (m) {
    case SolverMethod::automatic: return "auto";
    case SolverMethod::exact_sum: return "exact-sum";
    case SolverMethod::first_hit: return "first-hit";
  }
  return "?";
}

std::optional<SolverMethod> solver_method_from_string(const std::string& name) {
  for (SolverMethod m : {SolverMethod::automatic, SolverMethod::exact_sum, SolverMethod::first_hit})
    if (name == to_string(m)) return m;
  return std::nullopt;
}

SolverSettings settings_from_model(const ModelSpec& spec, const RayOverrides& over) {
  SolverSettings s;
  const std::optional<double> pixel = over.pixel ? over.pixel : spec.rays.pixel;
  const std::optional<double> tolerance = over.tolerance ? over.tolerance : spec.rays.tolerance;
  if (pixel) s.pixel = *pixel;
  // A pixel alone is a fixed pixel; nothing at all is an accuracy target, which each direction meets or reports.
  if (tolerance) s.tolerance = *tolerance;
  else if (!pixel) s.tolerance = kDefaultTolerance;
  const std::optional<int> depth = over.max_depth ? over.max_depth : spec.rays.max_depth;
  if (depth) s.max_depth = *depth;
  if (over.method) s.method = *over.method;
  else if (spec.rays.method) s.method = solver_method_from_string(*spec.rays.method).value_or(SolverMethod::automatic);
  s.bounces = over.bounces.value_or(spec.rays.bounces.value_or(0));
  s.diffuse_samples = over.diffuse_samples.value_or(spec.rays.diffuse_samples.value_or(0));
  return s;
}

Solver::Solver(const Geometry& geometry, SolverSettings settings)
    : geometry_(geometry), settings_(settings), drag_(std::make_unique<DragTables>()) {
  if (geometry.size() == 0) throw InputError(geometry.spec.file.string() + ": the model has no triangles");
  if (!(settings_.pixel >= 0.0) || !std::isfinite(settings_.pixel))
    throw InputError("[rays] pixel: expected a positive length");
  if (!(settings_.tolerance >= 0.0) || !(settings_.tolerance < 1.0))
    throw InputError("[rays] tolerance: expected a relative accuracy in (0, 1)");
  if (settings_.max_depth < 0 || settings_.max_depth > 8)
    throw InputError("[rays] max_depth: expected an integer from 0 to 8");
  if (!settings_.adaptive) settings_.max_depth = 0;
  if (settings_.bounces < 0 || settings_.bounces > 16)
    throw InputError("[rays] bounces: expected an integer from 0 to 16, got " + std::to_string(settings_.bounces));
  if (settings_.diffuse_samples < 0 || settings_.diffuse_samples > 1024)
    throw InputError("[rays] diffuse_samples: expected an integer from 0 to 1024, got " +
                     std::to_string(settings_.diffuse_samples));
  if (settings_.bounces > 0 && settings_.basis)
    throw InputError("--basis: with [rays] bounces > 0 the force is no longer linear in the reflectivities (light "
                     "reflected twice scales as rho^2), so a linear optical basis would be wrong; build the basis "
                     "with bounces = 0, or build one table per reflectivity state");
  if (settings_.bounces > 0 && settings_.method == SolverMethod::exact_sum)
    throw InputError("[rays] method: \"exact-sum\" cannot follow reflections (bounces > 0): the secondary rays "
                     "start where primary rays light a surface; use \"first-hit\" or \"auto\"");
  check_emissivities(geometry);
  for (const Material& m : geometry.spec.materials) thermal_ |= m.thermal == Material::Thermal::equilibrium;
  drag_->env = physics::resolve_drag(geometry.spec.drag, geometry.spec.file.string());
  // The BVH build's temporary arrays peak higher than the groups; build it first so the two peaks never add.
  scene_ = std::make_unique<Scene>(geometry);
  drag_->rate = rate_layout(Accumulator::size(settings_.basis, geometry.spec.materials.size()),
                            settings_.rate_derivatives, settings_.body_rate);
  if (drag_->rate.any()) {
    std::vector<uint32_t> side_group;
    drag_->groups = group_exposed_sides(geometry, &side_group);
    drag_->rate_surface =
        std::make_unique<DragRateSurface>(geometry, drag_->groups, std::move(side_group), drag_->env);
  } else {
    drag_->groups = group_exposed_sides(geometry);
  }
  drag_->facing = std::make_unique<FacingArea>(drag_->groups);
  footprint_ = std::make_unique<Footprint>(geometry);
  if (settings_.bounces > 0)
    chains_ = std::make_unique<LightChains>(*scene_, ChainSettings{settings_.bounces, settings_.diffuse_samples});
  const int k = Accumulator::size(settings_.basis, geometry.spec.materials.size()) + drag_->rate.slots();
  if (settings_.pixel > 0.0 && double(ray_pass_bytes(scene_->radius(), settings_.pixel, k)) > settings_.max_pass_bytes)
    throw InputError("[rays] pixel: " + std::to_string(settings_.pixel) + " m on a model of radius " +
                     std::to_string(scene_->radius()) + " m needs " +
                     std::to_string(ray_pass_bytes(scene_->radius(), settings_.pixel, k) >> 20) +
                     " MiB of pixel arrays per direction, more than the " +
                     std::to_string(size_t(settings_.max_pass_bytes) >> 20) + " MiB allowed: use a larger pixel");
}

Solver::~Solver() = default;

double Solver::finest_pixel(double R, int k) const {
  // n^2 bytes-per-pixel <= budget, with n = 2R / pixel (ray_pass_bytes); a little margin for the ceil.
  const double n = std::sqrt(settings_.max_pass_bytes / ray_pass_bytes_per_pixel(k));
  return 2.0 * (R * (1.0 + 1e-6) + 1e-9) / std::max(1.0, n - 1.0);
}

// STEP/IGES: the triangles' area differs from the B-rep's by up to tessellation_area (m^2). Per unit area no SRP
// facet law exceeds 1 + rho_s + 2 rho_d / 3 and no flat-plate drag law C_D, so the force may be off by that much
// more; the torque by that times the farthest point's lever arm. The pixels cannot shrink it: added after the
// tolerance search, so tolerance_met speaks of the rays alone.
void Solver::add_tessellation_error(DirectionResult& r) const {
  double srp = 0.0, drag = 0.0;
  for (const auto& m : geometry_.spec.materials) {
    srp = std::max(srp, 1.0 + m.specular + 2.0 * m.diffuse / 3.0);
    drag = std::max(drag, m.drag_cd);
  }
  const double area = geometry_.tessellation_area;
  const double arm = farthest_arm();
  r.tessellation_area = area;
  r.err_srp_force += srp * area;
  r.err_srp_torque += srp * area * arm;
  r.err_drag_force += drag * area;
  r.err_drag_torque += drag * area * arm;
}

// Fractions of the incident power; the in-flight light's bound (a full reversal of its momentum) joins the SRP
// error only when bounces > 0, so the classic law's results, error included, stay as they were.
void Solver::add_energy(const std::vector<double>& total, double var_retained, DirectionResult& r) const {
  const double lit = total[Accumulator::kLit];
  EnergyBudget& e = r.energy;
  if (lit > 0.0) {
    e.retained = total[Accumulator::kRetained] / lit;
    e.reflected_escaped = total[Accumulator::kReflectedEscaped] / lit;
    e.emitted_escaped = total[Accumulator::kEmittedEscaped] / lit;
    e.in_flight = total[Accumulator::kInFlight] / lit;
    e.retained_standard_error = std::sqrt(var_retained) / lit;
  }
  r.err_srp_force_in_flight = 2.0 * std::max(0.0, total[Accumulator::kInFlight]);
  r.err_srp_torque_in_flight = r.err_srp_force_in_flight * farthest_arm();
  if (settings_.bounces > 0) {
    r.err_srp_force += r.err_srp_force_in_flight;
    r.err_srp_torque += r.err_srp_torque_in_flight;
  }
}

double Solver::farthest_arm() const {
  return (scene_->centre() - geometry_.spec.reference_point).norm() + scene_->radius();
}

double Solver::expected_cost(const Eigen::Vector3d& dir) const { return (*drag_->facing)(dir.normalized()); }

DirectionResult Solver::solve(const Eigen::Vector3d& dir_in) const {
  const double len = dir_in.norm();
  if (!std::isfinite(len) || len == 0.0) throw InputError("direction must be a finite nonzero vector");
  const Eigen::Vector3d dir = dir_in / len;
  const auto& materials = geometry_.spec.materials;
  RateLayout rate = drag_->rate;  // this direction's: with its groups' J where the law's J is a difference
  std::vector<Eigen::Matrix3d> jacobians;
  if (rate.derivatives >= 0 && jacobian_per_group(drag_->env)) {
    drag_->rate_surface->jacobians(drag_->env, dir, settings_.parallel, jacobians);
    rate.group_jacobians = &jacobians;
    rate.side_group = &drag_->rate_surface->side_group();
  }
  const int k = Accumulator::size(settings_.basis, materials.size()) + rate.slots();

  RayPassInput in;
  in.scene = scene_.get();
  in.env = &drag_->env;
  in.footprint = footprint_.get();
  in.chains = chains_.get();
  in.thermal = thermal_;
  in.dir = dir;
  in.max_depth = settings_.max_depth;
  in.jitter = settings_.jitter;
  in.basis = settings_.basis;
  in.parallel = settings_.parallel;
  in.seed = settings_.seed;
  if (rate.any()) in.rate = &rate;
  const double R = scene_->radius();
  // With a tolerance, `pixel` (or R/64) is where the search starts; without one it is the pixel used.
  const bool by_tolerance = settings_.tolerance > 0.0;
  in.pixel = settings_.pixel > 0.0 ? settings_.pixel : (by_tolerance ? R / 64.0 : R / 128.0);

  RayPassResult pass;
  uint64_t rays = 0, secondary = 0;
  uint32_t deepest = 0;
  // Secondary rays start where primary rays light a surface: only the first-hit method has those.
  SolverMethod method = chains_ ? SolverMethod::first_hit : settings_.method;
  bool have_pass = false;
  if (method == SolverMethod::automatic) {
    // A uniform first-hit probe at R/32 (or the pixel, if coarser) measures the lit area to a per cent or two;
    // the facing sides' projected area says how much lies hidden behind it, which is what makes the correction
    // costly. Cheap next to any pass that follows (about a tenth of an R/64 depth-2 pass on Aquarius).
    RayPassInput probe = in;
    probe.method = RayMethod::first_hit;
    probe.pixel = std::max(in.pixel, R / 32.0);
    probe.max_depth = 0;
    pass = ray_pass(probe);
    rays += pass.rays;
    deepest = std::max(deepest, pass.deepest_stack);
    const double lit = pass.sum[Accumulator::kLit], facing = (*drag_->facing)(dir);
    method = facing <= (1.0 + settings_.hidden_fraction) * lit ? SolverMethod::exact_sum : SolverMethod::first_hit;
    have_pass = method == SolverMethod::first_hit && probe.pixel == in.pixel && in.max_depth == 0;
  }
  in.method = method == SolverMethod::first_hit ? RayMethod::first_hit : RayMethod::shadow_correction;
  const double sign = method == SolverMethod::first_hit ? 1.0 : -1.0;

  // exact_sum: the whole unshadowed sum, from which the pass subtracts. first_hit: only the lee sides a thermal
  // drag model loads, which no ray meets (none for the other laws).
  std::vector<double> base(k, 0.0);
  if (method == SolverMethod::exact_sum || drag_->env.acts_on_lee_side()) {
    sum_groups(drag_->groups, materials, settings_.basis, drag_->env, dir, settings_.parallel, base.data(),
               method == SolverMethod::first_hit);
    if (rate.any()) drag_->rate_surface->sum(rate, drag_->env, dir, method == SolverMethod::first_hit, base.data());
  }

  bool met = true;
  std::vector<double> total(k);
  for (;;) {
    if (!have_pass) {
      pass = ray_pass(in);
      rays += pass.rays;
      secondary += pass.secondary_rays;
      deepest = std::max(deepest, pass.deepest_stack);
    }
    have_pass = false;
    for (int m = 0; m < k; ++m) total[m] = base[m] + sign * pass.sum[m];
    if (!by_tolerance) break;
    // Halve the pixel until the estimated error meets the target on both force sums (or pixels get absurd).
    auto force = [&](int at) { return Eigen::Vector3d(total[at], total[at + 1], total[at + 2]); };
    const double fs = force(Accumulator::kSrpF).norm(), fd = force(Accumulator::kDragF).norm();
    // A zero force has no relative error to meet (0/0 would be NaN and end the search unchecked).
    auto over = [&](double var, double f) { return f > 0.0 ? kErrorSigmas * std::sqrt(var) / (settings_.tolerance * f) : 0.0; };
    const double ratio =
        std::max(over(pass.var_srp_force + pass.sum[Accumulator::kVarSrpF], fs), over(pass.var_drag_force, fd));
    met = !(ratio > 1.0);
    if (met) break;
    // The boundary error falls about as pixel^1.5 (docs/solver.md): jump near the pixel that meets the target,
    // but never below R/4096 nor below what the memory budget allows; stop once there.
    const double next = std::max({in.pixel * std::clamp(0.85 * std::pow(ratio, -1.0 / 1.5), 0.125, 0.5),
                                  R / 4096.0, finest_pixel(R, k)});
    if (!(next < in.pixel * 0.99)) break;
    in.pixel = next;
  }

  DirectionResult r;
  r.dir = dir;
  r.method = method;
  auto vec = [&](int at) { return Eigen::Vector3d(total[at], total[at + 1], total[at + 2]); };
  r.srp = {vec(Accumulator::kSrpF), vec(Accumulator::kSrpT)};
  r.drag = {vec(Accumulator::kDragF), vec(Accumulator::kDragT)};
  r.lit_area = total[Accumulator::kLit];
  r.rays = rays + secondary;
  r.secondary_rays = secondary;
  r.deepest_stack = deepest;
  r.tolerance_met = met;
  // The boundary cells' error and the diffuse samples' are independent: their variances add.
  r.err_srp_force = kErrorSigmas * std::sqrt(pass.var_srp_force + pass.sum[Accumulator::kVarSrpF]);
  r.err_srp_torque = kErrorSigmas * std::sqrt(pass.var_srp_torque + pass.sum[Accumulator::kVarSrpT]);
  r.err_srp_force_monte_carlo = std::sqrt(pass.sum[Accumulator::kVarSrpF]);
  r.err_srp_torque_monte_carlo = std::sqrt(pass.sum[Accumulator::kVarSrpT]);
  add_energy(total, pass.sum[Accumulator::kVarRetained], r);
  r.err_drag_force = kErrorSigmas * std::sqrt(pass.var_drag_force);
  r.err_drag_torque = kErrorSigmas * std::sqrt(pass.var_drag_torque);
  if (geometry_.tessellation_area > 0.0) add_tessellation_error(r);
  if (settings_.basis) {
    r.basis.resize(materials.size());
    for (size_t m = 0; m < materials.size(); ++m) {
      const int b = Accumulator::kBase + Accumulator::kPerMaterial * int(m);
      r.basis[m].absorb = {vec(b + 0), vec(b + 3)};
      r.basis[m].specular = {vec(b + 6), vec(b + 9)};
      r.basis[m].diffuse = {vec(b + 12), vec(b + 15)};
      r.basis[m].drag = {vec(b + 18), vec(b + 21)};
    }
  }
  if (rate.derivatives >= 0) r.drag_rate = read_drag_rate(total.data() + rate.derivatives);
  if (rate.body >= 0) {
    // The body rate's change of the drag; a zero change leaves the bits of the drag at dir (even a -0.0).
    for (int a = 0; a < 3; ++a) {
      if (total[rate.body + a] != 0.0) r.drag.force[a] += total[rate.body + a];
      if (total[rate.body + 3 + a] != 0.0) r.drag.torque[a] += total[rate.body + 3 + a];
    }
  }
  return r;
}

}  // namespace facetray
