// The mesh loader's front end for the formats facetray hands on (geometry/mesh_import.cpp): STL and PLY through
// assimp, glTF and GLB through tinygltf + Draco or assimp. The first byte picks the format; the rest is the file.
// facetray's own checks before the hand-off (GLB lengths, index types) are what this target is for.
#include "geometry/mesh.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* const kExt[] = {".stl", ".ply", ".glb", ".gltf"};
  const std::string name = std::string("fuzz") + kExt[data[0] % 4];
  return facetray::fuzz::refusal_ok(
      [&] { facetray::read_mesh_bytes(facetray::fuzz::bytes_of(data + 1, size - 1), name); });
}
