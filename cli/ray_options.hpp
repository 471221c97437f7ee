#pragma once
// The --pixel / --tolerance / --max-depth / --method / --bounces / --diffuse-samples options that `solve` and `build` share: one definition, so both
// commands accept, check and apply them the same way.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "geometry/geometry.hpp"
#include "solver/solver.hpp"

namespace facetray::cli {

struct RayOptions {
  std::optional<double> pixel;      // model units
  std::optional<double> tolerance;
  std::optional<int> max_depth;
  std::optional<std::string> method;  // auto | first-hit | exact-sum
  std::optional<int> bounces, diffuse_samples;
};

void add_ray_options(CLI::App& sub, RayOptions& r);

// The model's [rays] settings with the command-line overrides applied; InputError naming the option if bad.
SolverSettings solver_settings(const ModelSpec& spec, const RayOptions& r);

// " --pixel P --tolerance T --max-depth D --method M --bounces N --diffuse-samples S" for the options given (to repeat a command line).
std::string ray_options_text(const RayOptions& r);

}  // namespace facetray::cli
