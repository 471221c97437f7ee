#pragma once
// `simulate --control rcd:FILE.toml`: reads the reflectivity-control parameter file (docs/simulate.md,
// "RCD control file").
#include <filesystem>

#include "dynamics/rcd_control.hpp"

namespace facetray::cli {

// InputError naming the file, line and key for a syntax error, an unknown key, a missing or out-of-range value,
// an axis that is not +-x/+-y/+-z, coefficients outside [0, 1] or summing above 1, or a repeated material.
dyn::RcdSettings load_rcd_settings(const std::filesystem::path& path);

}  // namespace facetray::cli
