#pragma once
// Which key of a component's `materials` map a mesh material takes: exact names, `#RRGGBB` colours of STEP/IGES
// parts and glob patterns, in one documented order (docs/step-iges.md, "Material matching").
#include <string>
#include <string_view>
#include <vector>

#include "geometry/model.hpp"

namespace facetray {

// `*` matches any run of characters (also none), `?` exactly one; everything else itself. Bytes, case-sensitive.
bool glob_match(std::string_view pattern, std::string_view text);
// A key with `*` or `?` is a glob pattern; any other key is an exact name.
bool is_glob(std::string_view key);
// A key starting with `#` names a colour (`#RRGGBB`); its hex digits compare case-insensitively.
bool is_colour_key(std::string_view key);

// The map keys of a component in file order (ComponentSpec::material_keys, then any other key of material_map).
std::vector<std::string> ordered_material_keys(const ComponentSpec& c);

// The key a mesh material slot takes, or nullptr: (1) a key equal to the name; (2) a non-glob colour key equal to
// the colour; (3) the first glob key in file order matching: a colour glob against the colour, any other glob
// against the name. `colour` is "" for meshes other than STEP/IGES, so colour keys never match them.
const std::string* match_material_key(const std::vector<std::string>& ordered_keys, const std::string& name,
                                      const std::string& colour);

}  // namespace facetray
