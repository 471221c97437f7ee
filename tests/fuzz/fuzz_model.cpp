// The model TOML reader (geometry/model_file.cpp) with its meshes: the text is the fuzzer's; mesh paths resolve
// next to a model file in a folder that holds two small meshes (box.obj, plate.obj), written once.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "geometry/geometry.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

std::filesystem::path model_path() {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() / ("facetray-fuzz-model-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::ofstream(d / "box.obj") << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                                    "f 1 4 3\nf 1 3 2\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 4 8 7\nf 4 7 3\n"
                                    "f 1 5 8\nf 1 8 4\nf 2 3 7\nf 2 7 6\n";
    std::ofstream(d / "plate.obj") << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nusemtl cells\nf 1 2 3 4\n";
    return d;
  }();
  return dir / "fuzz.toml";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::filesystem::path path = model_path();
  return facetray::fuzz::refusal_ok([&] {
    const facetray::ModelSpec spec = facetray::parse_model_text(facetray::fuzz::bytes_of(data, size), path);
    facetray::build_geometry(spec);
  });
}
