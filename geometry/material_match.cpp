// Material-map matching (geometry/material_match.hpp): exact names first, then colours, then globs in file order.
#include "geometry/material_match.hpp"

#include <algorithm>
#include <cctype>

namespace facetray {

bool glob_match(std::string_view p, std::string_view t) {
  // Iterative with one backtrack point: linear in practice, never exponential on many `*`.
  size_t pi = 0, ti = 0, star = std::string_view::npos, mark = 0;
  while (ti < t.size()) {
    if (pi < p.size() && (p[pi] == '?' || p[pi] == t[ti])) {
      ++pi, ++ti;
    } else if (pi < p.size() && p[pi] == '*') {
      star = pi++, mark = ti;
    } else if (star != std::string_view::npos) {
      pi = star + 1, ti = ++mark;
    } else {
      return false;
    }
  }
  while (pi < p.size() && p[pi] == '*') ++pi;
  return pi == p.size();
}

bool is_glob(std::string_view key) { return key.find_first_of("*?") != std::string_view::npos; }

bool is_colour_key(std::string_view key) { return !key.empty() && key.front() == '#'; }

namespace {

std::string upper(std::string_view s) {
  std::string out(s);
  for (auto& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

std::vector<std::string> ordered_material_keys(const ComponentSpec& c) {
  std::vector<std::string> keys;
  for (const auto& k : c.material_keys)
    if (c.material_map.count(k) && std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  // A ModelSpec built in code may fill material_map alone: its other keys follow, in map (sorted) order.
  for (const auto& [k, v] : c.material_map)
    if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  return keys;
}

const std::string* match_material_key(const std::vector<std::string>& keys, const std::string& name,
                                      const std::string& colour) {
  for (const auto& k : keys)
    if (k == name) return &k;
  if (!colour.empty())
    for (const auto& k : keys)
      if (is_colour_key(k) && !is_glob(k) && upper(k) == colour) return &k;
  for (const auto& k : keys) {
    if (!is_glob(k)) continue;
    if (is_colour_key(k) ? !colour.empty() && glob_match(upper(k), colour) : glob_match(k, name)) return &k;
  }
  return nullptr;
}

}  // namespace facetray
