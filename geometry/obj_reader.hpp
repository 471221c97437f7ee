#pragma once
// Private to geometry/: facetray's own streaming Wavefront OBJ reader. assimp's OBJ importer keeps the whole
// file, a heap object per face and unshared vertices (about 1 kB per triangle at its peak); this one keeps
// 24 B per vertex and 16 B per triangle (docs/performance.md, "Memory").
#include <filesystem>
#include <string_view>

#include "geometry/mesh.hpp"

namespace facetray::detail {

// Reads `v` positions (double precision; `v x y z w` is divided by w, vertex colours are ignored) and `f` faces
// (polygons triangulated: quads from their concave corner, larger polygons by ear clipping in their plane),
// with `usemtl` names per triangle ("" before the first `usemtl`). `l` and `p` primitives are counted in a
// warning; texture coordinates, normals, groups and free-form sections are ignored; a missing `mtllib` file is
// a warning. Only vertices that some face uses are kept (in file order). Throws InputError "file:line: ..."
// for non-finite used vertices, unreadable numbers and out-of-range indices.
RawMesh read_obj(const std::filesystem::path& path);
// The same from the file's bytes; `name` labels the messages (and the folder where mtllib files are looked for).
RawMesh read_obj_bytes(std::string_view bytes, const std::filesystem::path& name);

}  // namespace facetray::detail
