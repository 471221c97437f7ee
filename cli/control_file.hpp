#pragma once
// `simulate --control rcd:FILE.toml`: reads the reflectivity-control parameter file (docs/simulate.md,
// "RCD control file").
#include <filesystem>
#include <string>
#include <string_view>

#include "dynamics/rcd_control.hpp"

namespace facetray::cli {

// InputError naming the file, line and key for a syntax error, an unknown key, a missing or out-of-range value,
// an axis that is not +-x/+-y/+-z, coefficients outside [0, 1] or summing above 1, or a repeated material.
dyn::RcdSettings load_rcd_settings(const std::filesystem::path& path);
// The same from text; `file` names it in messages (the fuzz harness's entry point).
dyn::RcdSettings parse_rcd_settings(std::string_view text, const std::string& file);

}  // namespace facetray::cli
