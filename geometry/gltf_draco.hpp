#pragma once
// Private to geometry/: the tinygltf + Draco reader for glTF files that assimp 5.2.5 cannot read (assimp#4789).
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "geometry/mesh.hpp"

namespace facetray::detail {

// True when a .glb/.gltf file's JSON lists KHR_draco_mesh_compression in extensionsRequired or extensionsUsed.
// Any other file, or one whose JSON cannot be parsed, gives false (assimp then reports the problem).
bool gltf_uses_draco(const std::filesystem::path& path);
bool gltf_uses_draco_bytes(std::string_view bytes, bool glb);

// InputError unless a GLB header (its first 20 bytes) declares lengths that fit a file of file_size bytes: run
// before any reader allocates what the header claims.
void check_glb(std::string_view head, uint64_t file_size, const std::filesystem::path& path);
void check_glb_file(const std::filesystem::path& path);
// InputError unless a .gltf file's text is a JSON object with an "asset" (glTF 2.0, 5.1): checked before assimp,
// whose fall-back to guessing the format from the content can hang on other importers (its irrMesh reader).
void check_gltf_json(std::string_view bytes, const std::filesystem::path& path);

// Reads every TRIANGLES / TRIANGLE_STRIP / TRIANGLE_FAN primitive of the default scene with node transforms
// applied; material names come from the glTF materials. Validation of the result is left to read_mesh.
RawMesh read_gltf_tinygltf(const std::filesystem::path& path);
// The same from the file's bytes (buffers must be embedded); `path` labels the messages.
RawMesh read_gltf_tinygltf_bytes(const std::string& bytes, bool glb, const std::filesystem::path& path);

}  // namespace facetray::detail
