#pragma once
// The three models every solver and builder feature is checked on: Aquarius (tests/data/aquarius), LRO
// (tests/data/lro, three parts in one material) and the sample spacecraft, as `facetray sample` writes it.
#include <filesystem>
#include <string>

#include "geometry/geometry.hpp"
#include "samples/sample.hpp"
#include "solver_fixtures.hpp"

namespace facetray::fixtures {

inline const char* const kRealModels[] = {"aquarius", "lro", "sample"};

// The model file of `name` (written into a temp folder for LRO and the sample).
inline std::filesystem::path real_model(const std::string& name) {
  const std::filesystem::path data = FACETRAY_TEST_DATA;
  if (name == "aquarius") return data / "aquarius" / "Aquarius_A.glb";
  if (name == "lro") {
    const auto dir = temp_dir("real-lro");
    std::string t = "name = \"lro\"\nunits = \"m\"\n\n[materials.mli]\nspecular = 0.1\ndiffuse = 0.5\n\n";
    for (const char* part : {"bus", "SA", "HGA"})
      t += "[[components]]\nname = \"" + std::string(part) + "\"\nmesh = \"" +
           (data / "lro" / (std::string(part) + ".obj")).string() + "\"\nmaterial = \"mli\"\n\n";
    write_text(dir / "model.toml", t);
    return dir / "model.toml";
  }
  return write_sample(temp_dir("real-sample"), SampleOptions{}, true);
}

inline Geometry real_mesh(const std::string& name) { return load_geometry(real_model(name)); }

}  // namespace facetray::fixtures
