// `facetray sample [NAME]`: writes one of the sample spacecraft (TOML model + OBJ meshes) into a folder.
#include <charconv>
#include <cmath>
#include <iostream>
#include <memory>

#include "cli/command.hpp"
#include "geometry/error.hpp"
#include "samples/attitude_samples.hpp"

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

std::string name_list() {
  std::string list;
  for (const std::string& n : sample_names()) list += (list.empty() ? "" : ", ") + n;
  return list;
}

const Command kSample(
    "sample", "Write a sample spacecraft (TOML model + OBJ meshes) into a folder", [](CLI::App& sub) {
      auto name = std::make_shared<std::string>("sat");
      auto out = std::make_shared<std::string>();
      auto triangles = std::make_shared<std::string>("20000");
      auto force = std::make_shared<bool>(false);
      sub.add_option("NAME", *name, "Which spacecraft: " + name_list())->capture_default_str();
      CLI::Option* out_opt =
          sub.add_option("--out", *out, "Folder to write (created if missing); default sample-NAME (sample-sat)");
      CLI::Option* tri_opt =
          sub.add_option("--triangles", *triangles, "sat only: total triangle count, within +/-10 % (2000 to 20000000)")
              ->capture_default_str();
      sub.add_flag("--force", *force, "Overwrite existing sample files");
      sub.callback([name, out, triangles, force, out_opt, tri_opt] {
        check_sample_name(*name);
        const std::string dir = out_opt->count() ? *out : sample_stem(*name);
        if (*name != "sat") {
          // The attitude samples have fixed meshes: their flat parts are exact at any count (docs).
          if (tri_opt->count())
            throw InputError("--triangles: only the sat sample takes a triangle count; '" + *name +
                             "' has a fixed mesh (docs/sample-spacecraft.md)");
          const AttitudeSample s = build_attitude_sample(*name);
          const std::filesystem::path model = write_named_sample(*name, dir, SampleOptions{}, *force);
          size_t count = 0;
          for (const SamplePart& p : s.parts) count += p.mesh.size();
          std::cout << "wrote " << model.string() << " (" << count << " triangles)\n";
          const std::vector<std::string> files = attitude_sample_files(s);
          for (size_t i = 1; i < files.size(); ++i)
            std::cout << "  " << (std::filesystem::path(dir) / files[i]).string() << "\n";
          return;
        }
        SampleOptions options;
        options.target_triangles = parse_triangles(*triangles);
        const std::filesystem::path model = write_sample(dir, options, *force);
        const SampleResolution res = plan_sample_resolution(options.target_triangles);
        std::cout << "wrote " << model.string() << " (" << res.triangles() << " triangles, requested "
                  << options.target_triangles << ")\n";
        for (const std::string& part : sample_component_names())
          std::cout << "  " << (std::filesystem::path(dir) / (part + ".obj")).string() << "\n";
      });
    });

}  // namespace
}  // namespace facetray::cli
