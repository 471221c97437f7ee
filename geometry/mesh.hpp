#pragma once
// Raw triangle meshes as read from files (before units, transforms and material binding).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace facetray {

struct RawMesh {
  std::vector<Eigen::Vector3d> vertices;              // file units
  std::vector<std::array<uint32_t, 3>> triangles;     // fan-triangulated
  std::vector<int> triangle_material;                 // index into material_names, per triangle
  std::vector<std::string> material_names;            // mesh material names as in the file ("" if none)
  std::vector<std::string> material_colours;          // STEP/IGES only: per slot "#RRGGBB" or ""; else empty
  std::vector<std::string> warnings;                  // e.g. missing .mtl
};

// Reads any format assimp reads; Draco-compressed glTF/GLB goes through tinygltf + draco (assimp#4789); STEP and
// IGES go through OpenCASCADE (geometry/cad_import.hpp) with the default tessellation, in metres.
// Throws InputError naming the file for unreadable or empty meshes, NaN/Inf vertices and bad indices.
RawMesh read_mesh(const std::filesystem::path& path);
// The same from the file's bytes; the extension of `name` picks the format (a glTF must embed its buffers).
// STEP and IGES are refused here: they are read from files only.
RawMesh read_mesh_bytes(const std::string& bytes, const std::filesystem::path& name);

}  // namespace facetray
