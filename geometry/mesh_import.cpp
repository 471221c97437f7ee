// read_mesh: OBJ through facetray's own reader, Draco glTF through tinygltf, any other format through assimp;
// then one validation pass for every format.
#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "geometry/cad_import.hpp"
#include "geometry/error.hpp"
#include "geometry/gltf_draco.hpp"
#include "geometry/mesh.hpp"
#include "geometry/obj_reader.hpp"

namespace facetray {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& message) {
  throw InputError(located(path.string(), 0, message));
}

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// No aiProcess_FixInfacingNormals, FindDegenerates or FindInvalidData: winding and degenerates are counted by
// facetray's own checks (docs/geometry.md), so assimp must pass them through untouched.
constexpr unsigned kAssimpFlags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices;

RawMesh from_assimp(const aiScene* scene, const std::filesystem::path& path);

// Between assimp's import and its post-processing: every face must have vertices that exist, and each mesh's
// primitive-type flags are recomputed from its faces. assimp 5.2.5's importers can leave flags that disagree
// with the faces (a fuzzed PLY), and its triangulation step then aborts the process on an ai_assert.
const aiScene* checked_post_processing(Assimp::Importer& importer, const aiScene* scene,
                                       const std::filesystem::path& path) {
  if (scene == nullptr) fail(path, std::string("cannot read mesh (assimp): ") + importer.GetErrorString());
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    aiMesh* am = scene->mMeshes[m];  // the importer's own scene, not yet post-processed
    if (am == nullptr || (am->mNumFaces > 0 && am->mFaces == nullptr) || (am->mNumVertices > 0 && !am->mVertices))
      fail(path, "cannot read mesh (assimp): mesh " + std::to_string(m) + " is incomplete");
    unsigned types = 0;
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices == 0 || face.mIndices == nullptr)
        fail(path, "mesh " + std::to_string(m) + " face " + std::to_string(f) + " has no vertices");
      for (unsigned k = 0; k < face.mNumIndices; ++k)
        if (face.mIndices[k] >= am->mNumVertices)
          fail(path, "mesh " + std::to_string(m) + " face " + std::to_string(f) + " uses vertex index " +
                         std::to_string(face.mIndices[k]) + ", but the mesh has only " +
                         std::to_string(am->mNumVertices) + " vertices");
      types |= face.mNumIndices == 1   ? aiPrimitiveType_POINT
               : face.mNumIndices == 2 ? aiPrimitiveType_LINE
               : face.mNumIndices == 3 ? aiPrimitiveType_TRIANGLE
                                       : aiPrimitiveType_POLYGON;
    }
    am->mPrimitiveTypes = types;
  }
  scene = importer.ApplyPostProcessing(kAssimpFlags);
  if (scene == nullptr) fail(path, std::string("cannot read mesh (assimp): ") + importer.GetErrorString());
  return scene;
}

RawMesh read_with_assimp(const std::filesystem::path& path) {
  Assimp::Importer importer;
  const aiScene* scene = checked_post_processing(importer, importer.ReadFile(path.string(), 0), path);
  return from_assimp(scene, path);
}

RawMesh read_with_assimp_bytes(const std::string& bytes, const std::filesystem::path& path) {
  Assimp::Importer importer;
  const std::string hint = lower_extension(path).empty() ? "" : lower_extension(path).substr(1);
  const aiScene* raw = importer.ReadFileFromMemory(bytes.data(), bytes.size(), 0, hint.c_str());
  return from_assimp(checked_post_processing(importer, raw, path), path);
}

RawMesh from_assimp(const aiScene* scene, const std::filesystem::path& path) {
  RawMesh mesh;
  std::map<std::string, int> slots;
  auto slot_of = [&](unsigned material) {
    std::string name;
    if (material < scene->mNumMaterials) name = scene->mMaterials[material]->GetName().C_Str();
    if (name == AI_DEFAULT_MATERIAL_NAME) name.clear();  // assimp's placeholder for "no material"
    auto [it, inserted] = slots.try_emplace(name, static_cast<int>(mesh.material_names.size()));
    if (inserted) mesh.material_names.push_back(name);
    return it->second;
  };
  size_t vertices = 0, faces = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m)
    vertices += scene->mMeshes[m]->mNumVertices, faces += scene->mMeshes[m]->mNumFaces;
  mesh.vertices.reserve(vertices);
  mesh.triangles.reserve(faces);
  mesh.triangle_material.reserve(faces);
  size_t skipped = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    const size_t base = mesh.vertices.size();
    for (unsigned v = 0; v < am->mNumVertices; ++v)
      mesh.vertices.emplace_back(am->mVertices[v].x, am->mVertices[v].y, am->mVertices[v].z);
    const int slot = slot_of(am->mMaterialIndex);
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) {  // points and lines carry no surface
        ++skipped;
        continue;
      }
      for (unsigned k = 0; k < 3; ++k)
        if (face.mIndices[k] >= am->mNumVertices)
          fail(path, "triangle " + std::to_string(mesh.triangles.size()) + " uses vertex index " +
                         std::to_string(face.mIndices[k]) + ", but its mesh has only " +
                         std::to_string(am->mNumVertices) + " vertices");
      mesh.triangles.push_back({uint32_t(base + face.mIndices[0]), uint32_t(base + face.mIndices[1]),
                                uint32_t(base + face.mIndices[2])});
      mesh.triangle_material.push_back(slot);
    }
  }
  if (skipped > 0)
    mesh.warnings.push_back(located(path.string(), 0, std::to_string(skipped) +
                                                          " point/line primitive(s) ignored (no surface)"));
  return mesh;
}

// A PLY header (PLY format, Turk 1994) before assimp reads it: "ply", then lines up to "end_header", with every
// declared element count no larger than the bytes that follow (each element takes at least one). assimp 5.2.5
// loops for minutes on a header without end_header, and allocates what the counts declare.
void check_ply_header(std::string_view head, uint64_t file_size, const std::filesystem::path& path) {
  if (head.substr(0, 3) != "ply") fail(path, "not a PLY file (no 'ply' on the first line)");
  size_t at = 0;
  uint64_t elements = 0;
  bool elements_seen = false;
  while (at < head.size()) {
    const size_t nl = head.find('\n', at);
    if (nl == std::string_view::npos) break;
    std::string_view line = head.substr(at, nl - at);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    at = nl + 1;
    if (line == "end_header") {
      if (elements > file_size - at)
        fail(path, "PLY header declares " + std::to_string(elements) + " elements; the file has " +
                       std::to_string(file_size - at) + " bytes after the header");
      return;
    }
    // Every header line is one of the PLY statements, properties with known types: assimp 5.2.5 reads a
    // malformed property line ("prorp etyfloat y") into a runaway allocation.
    std::vector<std::string_view> tok;
    for (size_t b = 0; b < line.size();) {
      const size_t e = std::min(line.find_first_of(" \t", b), line.size());
      if (e > b) tok.push_back(line.substr(b, e - b));
      b = e + 1;
    }
    static const std::set<std::string_view> kTypes = {"char", "uchar", "short", "ushort", "int", "uint", "float",
                                                      "double", "int8", "uint8", "int16", "uint16", "int32",
                                                      "uint32", "float32", "float64"};
    const std::string_view key = tok.empty() ? std::string_view() : tok[0];
    const bool ok = key == "ply" || key == "format" || key == "comment" || key == "obj_info" ||
                    (key == "element" && tok.size() == 3) ||
                    (key == "property" && elements_seen && tok.size() == 3 && kTypes.count(tok[1])) ||
                    (key == "property" && elements_seen && tok.size() == 5 && tok[1] == "list" &&
                     kTypes.count(tok[2]) && kTypes.count(tok[3]));
    if (!ok) fail(path, "PLY header line '" + std::string(line.substr(0, 80)) + "' is not a PLY header statement");
    if (key == "element") elements_seen = true;
    if (line.substr(0, 8) == "element ") {
      const size_t sp = line.rfind(' ');
      uint64_t n = 0;
      for (char c : line.substr(sp + 1)) {
        if (c < '0' || c > '9' || n > (uint64_t(1) << 40)) fail(path, "PLY header: bad element count in '" + std::string(line) + "'");
        n = 10 * n + uint64_t(c - '0');
      }
      elements += n;
    }
  }
  fail(path, "PLY header has no 'end_header' line within its first " + std::to_string(head.size()) + " bytes");
}

constexpr size_t kPlyHeaderMax = 1 << 16;

// The checks every reader's output must pass, so bad data never reaches the solver.
void validate(const std::filesystem::path& path, const RawMesh& mesh) {
  if (mesh.triangles.empty()) fail(path, "empty mesh: no triangles");
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    if (!v.allFinite()) {  // the OBJ reader has already named the line of a non-finite OBJ vertex
      std::ostringstream s;
      s << "vertex " << i << " is not finite (" << v.x() << ", " << v.y() << ", " << v.z() << ")";
      fail(path, s.str());
    }
  }
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (uint32_t k : mesh.triangles[t])
      if (k >= mesh.vertices.size())
        fail(path, "triangle " + std::to_string(t) + " uses vertex index " + std::to_string(k) +
                       ", but there are only " + std::to_string(mesh.vertices.size()) + " vertices");
  if (mesh.triangle_material.size() != mesh.triangles.size())
    fail(path, "internal: per-triangle material list has the wrong length");
  for (int m : mesh.triangle_material)
    if (m < 0 || m >= static_cast<int>(mesh.material_names.size())) fail(path, "internal: bad material slot");
}

}  // namespace

RawMesh read_mesh(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail(path, "mesh file not found");
  if (std::filesystem::is_directory(path, ec)) fail(path, "is a folder, not a mesh file");
  if (std::filesystem::file_size(path, ec) == 0 && !ec) fail(path, "empty mesh: the file is empty");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) fail(path, "mesh file cannot be opened (permissions?)");
  }
  // The GLB header's lengths are checked against the file before assimp or tinygltf allocate them.
  if (lower_extension(path) == ".glb") detail::check_glb_file(path);
  if (lower_extension(path) == ".gltf") {
    std::ifstream in(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    detail::check_gltf_json(text, path);
  }
  if (lower_extension(path) == ".ply") {
    std::ifstream in(path, std::ios::binary);
    std::string head(kPlyHeaderMax, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<size_t>(in.gcount()));
    check_ply_header(head, std::filesystem::file_size(path, ec), path);
  }
  // STEP and IGES are B-reps: OpenCASCADE reads and tessellates them (default deflections, metres).
  if (is_cad_mesh(path)) {
    RawMesh cad = read_cad(path, CadTessellation{}, 1.0, "m", nullptr);
    validate(path, cad);
    return cad;
  }
  // OBJ, the common case for large meshes, bypasses assimp: its importer peaks near 1 kB per triangle.
  RawMesh mesh = lower_extension(path) == ".obj"    ? detail::read_obj(path)
                 : detail::gltf_uses_draco(path) ? detail::read_gltf_tinygltf(path)
                                                 : read_with_assimp(path);
  validate(path, mesh);
  return mesh;
}

RawMesh read_mesh_bytes(const std::string& bytes, const std::filesystem::path& name) {
  if (bytes.empty()) fail(name, "empty mesh: the file is empty");
  if (is_cad_mesh(name)) fail(name, "STEP and IGES files are read from a file path only, not from memory");
  const std::string ext = lower_extension(name);
  const bool glb = ext == ".glb";
  if (glb) detail::check_glb(bytes, bytes.size(), name);
  if (ext == ".ply") check_ply_header(std::string_view(bytes).substr(0, kPlyHeaderMax), bytes.size(), name);
  if (ext == ".gltf") detail::check_gltf_json(bytes, name);
  RawMesh mesh = ext == ".obj" ? detail::read_obj_bytes(bytes, name)
                 : (glb || ext == ".gltf") && detail::gltf_uses_draco_bytes(bytes, glb)
                     ? detail::read_gltf_tinygltf_bytes(bytes, glb, name)
                     : read_with_assimp_bytes(bytes, name);
  validate(name, mesh);
  return mesh;
}

}  // namespace facetray
