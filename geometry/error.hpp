#pragma once
// Errors and warnings for bad user input: every message names the file, and the line or key where one exists.
#include <string>
#include <vector>

#include "tables/input_error.hpp"

namespace facetray {

// Closest candidate by edit distance, or "" when none is near enough to be a plausible typo.
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace facetray
