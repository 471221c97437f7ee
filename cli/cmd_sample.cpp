// `facetray sample`: writes the embedded sample spacecraft (TOML model + OBJ meshes) into a folder.
#include <charconv>
#include <cmath>
#include <iostream>
#include <memory>

#include "cli/command.hpp"
#include "geometry/error.hpp"
#include "samples/sample.hpp"

namespace facetray::cli {
namespace {

// Accepts "20000", "2e5" or "2.5e6" (a whole number): CLI11's own conversion would exit with its code, not 2.
int64_t parse_triangles(const std::string& text) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, v);
  if (r.ec != std::errc() || r.ptr != end || !std::isfinite(v) || v != std::floor(v))
    throw InputError("--triangles: expected a whole number between " + std::to_string(kSampleMinTriangles) +
                     " and " + std::to_string(kSampleMaxTriangles) + ", got '" + text + "'");
  if (v < kSampleMinTriangles || v > kSampleMaxTriangles)
    throw InputError("--triangles: must be between " + std::to_string(kSampleMinTriangles) + " and " +
                     std::to_string(kSampleMaxTriangles) + ", got " + text);
  return static_cast<int64_t>(v);
}

const Command kSample(
    "sample", "Write the sample spacecraft (TOML model + OBJ meshes) into a folder", [](CLI::App& sub) {
      auto out = std::make_shared<std::string>("sample-sat");
      auto triangles = std::make_shared<std::string>("20000");
      auto force = std::make_shared<bool>(false);
      sub.add_option("--out", *out, "Folder to write (created if missing)")->capture_default_str();
      sub.add_option("--triangles", *triangles, "Total triangle count, within +/-10 % (2000 to 20000000)")
          ->capture_default_str();
      sub.add_flag("--force", *force, "Overwrite existing sample files");
      sub.callback([out, triangles, force] {
        SampleOptions options;
        options.target_triangles = parse_triangles(*triangles);
        const std::filesystem::path model = write_sample(*out, options, *force);
        const SampleResolution res = plan_sample_resolution(options.target_triangles);
        std::cout << "wrote " << model.string() << " (" << res.triangles() << " triangles, requested "
                  << options.target_triangles << ")\n";
        for (const std::string& name : sample_component_names())
          std::cout << "  " << (std::filesystem::path(*out) / (name + ".obj")).string() << "\n";
      });
    });

}  // namespace
}  // namespace facetray::cli
