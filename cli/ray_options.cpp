// Shared ray-accuracy options (cli/ray_options.hpp).
#include "cli/ray_options.hpp"

#include <cmath>

#include "tables/text_io.hpp"
#include "tables/input_error.hpp"

namespace facetray::cli {

void add_ray_options(CLI::App& sub, RayOptions& r) {
  sub.add_option("--pixel", r.pixel, "Pixel size in model units (overrides [rays] pixel)");
  sub.add_option("--tolerance", r.tolerance, "Target relative force error (overrides [rays] tolerance)");
  sub.add_option("--max-depth", r.max_depth, "Adaptive refinement levels (overrides [rays] max_depth)");
  sub.add_option("--method", r.method, "Ray method: auto, first-hit or exact-sum (overrides [rays] method)");
  sub.add_option("--bounces", r.bounces, "Secondary rays per chain after the primary hit (overrides [rays] bounces)");
  sub.add_option("--diffuse-samples", r.diffuse_samples,
                 "Cosine-weighted rays per Lambertian reflection or emission (overrides [rays] diffuse_samples)");
}

SolverSettings solver_settings(const ModelSpec& spec, const RayOptions& r) {
  RayOverrides over;
  if (r.pixel) {
    if (!(*r.pixel > 0.0) || !std::isfinite(*r.pixel))
      throw InputError("--pixel " + text::shortest(*r.pixel) + ": expected a positive length in model units");
    over.pixel = *r.pixel * spec.unit_scale;
  }
  if (r.tolerance) {
    if (!(*r.tolerance > 0.0 && *r.tolerance < 1.0))
      throw InputError("--tolerance " + text::shortest(*r.tolerance) + ": expected a relative accuracy in (0, 1)");
    over.tolerance = *r.tolerance;
  }
  if (r.max_depth) {
    if (*r.max_depth < 0 || *r.max_depth > 8)
      throw InputError("--max-depth " + std::to_string(*r.max_depth) + ": expected an integer from 0 to 8");
    over.max_depth = *r.max_depth;
  }
  if (r.method) {
    over.method = solver_method_from_string(*r.method);
    if (!over.method) throw InputError("--method " + *r.method + ": expected auto, first-hit or exact-sum");
  }
  if (r.bounces) {
    if (*r.bounces < 0 || *r.bounces > 16)
      throw InputError("--bounces " + std::to_string(*r.bounces) + ": expected an integer from 0 to 16");
    over.bounces = *r.bounces;
  }
  if (r.diffuse_samples) {
    if (*r.diffuse_samples < 0 || *r.diffuse_samples > 1024)
      throw InputError("--diffuse-samples " + std::to_string(*r.diffuse_samples) +
                       ": expected an integer from 0 to 1024");
    over.diffuse_samples = *r.diffuse_samples;
  }
  return settings_from_model(spec, over);
}

std::string ray_options_text(const RayOptions& r) {
  std::string c;
  if (r.pixel) c += " --pixel " + text::shortest(*r.pixel);
  if (r.tolerance) c += " --tolerance " + text::shortest(*r.tolerance);
  if (r.max_depth) c += " --max-depth " + std::to_string(*r.max_depth);
  if (r.method) c += " --method " + *r.method;
  if (r.bounces) c += " --bounces " + std::to_string(*r.bounces);
  if (r.diffuse_samples) c += " --diffuse-samples " + std::to_string(*r.diffuse_samples);
  return c;
}

}  // namespace facetray::cli
