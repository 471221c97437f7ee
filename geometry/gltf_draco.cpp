// glTF 2.0 (.gltf/.glb) reader through tinygltf with Draco decoding: Debian's assimp 5.2.5 fails on Draco files
// with several primitives (assimp#4789), e.g. NASA's Aquarius model (69 Draco primitives in one mesh).
#define TINYGLTF_ENABLE_DRACO
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>

#include "geometry/error.hpp"
#include "geometry/gltf_draco.hpp"

namespace facetray::detail {
namespace {

using nlohmann::json;

bool lists_draco(const json& j) {
  for (const char* key : {"extensionsRequired", "extensionsUsed"}) {
    auto it = j.find(key);
    if (it == j.end() || !it->is_array()) continue;
    for (const auto& e : *it)
      if (e.is_string() && e.get<std::string>() == "KHR_draco_mesh_compression") return true;
  }
  return false;
}

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& message) {
  throw InputError(located(path.string(), 0, message));
}

// Images are irrelevant to geometry: accept them without decoding (STB is compiled out).
bool ignore_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                  void*) {
  return true;
}

// Bounds-checked view of one accessor's elements; tinygltf has already replaced Draco accessors by decoded ones.
struct AccessorView {
  const unsigned char* base = nullptr;
  size_t stride = 0;
  size_t count = 0;
  int component_type = 0;
  int components = 0;
  bool normalized = false;

  double get(size_t element, int component) const {
    const unsigned char* p = base + element * stride;
    switch (component_type) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: { float v; std::memcpy(&v, p + 4 * component, 4); return v; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t v; std::memcpy(&v, p + 4 * component, 4); return v; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t v; std::memcpy(&v, p + 2 * component, 2); return normalized ? v / 65535.0 : v; }
      case TINYGLTF_COMPONENT_TYPE_SHORT: {
        int16_t v; std::memcpy(&v, p + 2 * component, 2); return normalized ? std::max(v / 32767.0, -1.0) : v; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: { uint8_t v = p[component]; return normalized ? v / 255.0 : v; }
      case TINYGLTF_COMPONENT_TYPE_BYTE: {
        int8_t v; std::memcpy(&v, p + component, 1); return normalized ? std::max(v / 127.0, -1.0) : v; }
      default: return 0.0;
    }
  }
};

AccessorView view_of(const tinygltf::Model& model, int index, const std::filesystem::path& path,
                     const std::string& what) {
  if (index < 0 || index >= static_cast<int>(model.accessors.size()))
    fail(path, what + ": accessor " + std::to_string(index) + " does not exist");
  const tinygltf::Accessor& a = model.accessors[index];
  if (a.sparse.isSparse) fail(path, what + ": sparse accessors are not supported");
  if (a.bufferView < 0 || a.bufferView >= static_cast<int>(model.bufferViews.size()))
    fail(path, what + ": accessor " + std::to_string(index) + " has no buffer view");
  const tinygltf::BufferView& bv = model.bufferViews[a.bufferView];
  if (bv.buffer < 0 || bv.buffer >= static_cast<int>(model.buffers.size()))
    fail(path, what + ": buffer view " + std::to_string(a.bufferView) + " has no buffer");
  const auto& data = model.buffers[bv.buffer].data;
  AccessorView v;
  v.component_type = a.componentType;
  v.components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
  const int csize = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType));
  if (v.components <= 0 || csize <= 0) fail(path, what + ": unsupported accessor type");
  const int stride = a.ByteStride(bv);
  if (stride <= 0) fail(path, what + ": invalid byte stride");
  v.stride = static_cast<size_t>(stride);
  v.count = a.count;
  v.normalized = a.normalized;
  const size_t start = bv.byteOffset + a.byteOffset;
  const size_t needed = a.count == 0 ? 0 : start + v.stride * (a.count - 1) + size_t(v.components) * csize;
  if (needed > data.size() || needed > bv.byteOffset + bv.byteLength)
    fail(path, what + ": accessor " + std::to_string(index) + " reads past the end of its buffer");
  v.base = data.data() + start;
  return v;
}

Eigen::Matrix4d local_transform(const tinygltf::Node& node) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (node.matrix.size() == 16) {
    for (int i = 0; i < 16; ++i) m(i % 4, i / 4) = node.matrix[i];  // glTF matrices are column-major
    return m;
  }
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  if (node.translation.size() == 3) t.translate(Eigen::Vector3d(node.translation[0], node.translation[1],
                                                                node.translation[2]));
  if (node.rotation.size() == 4)  // glTF stores (x, y, z, w)
    t.rotate(Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2])
                 .normalized());
  if (node.scale.size() == 3) t.scale(Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]));
  return t.matrix();  // T * R * S, as the glTF spec composes them
}

class Collector {
 public:
  Collector(const tinygltf::Model& model, const std::filesystem::path& path) : model_(model), path_(path) {}

  void node(int index, const Eigen::Matrix4d& parent, int depth) {
    if (index < 0 || index >= static_cast<int>(model_.nodes.size()))
      fail(path_, "node " + std::to_string(index) + " does not exist");
    if (depth > 256) fail(path_, "node hierarchy deeper than 256 levels (a cycle?)");
    const tinygltf::Node& n = model_.nodes[index];
    const Eigen::Matrix4d world = parent * local_transform(n);
    if (n.mesh >= 0) mesh(n.mesh, world);
    for (int child : n.children) node(child, world, depth + 1);
  }

  void mesh(int index, const Eigen::Matrix4d& world) {
    if (index >= static_cast<int>(model_.meshes.size()))
      fail(path_, "mesh " + std::to_string(index) + " does not exist");
    const tinygltf::Mesh& m = model_.meshes[index];
    for (size_t p = 0; p < m.primitives.size(); ++p) primitive(m.primitives[p], world,
                                                            "mesh " + std::to_string(index) + " primitive " +
                                                                std::to_string(p));
  }

  RawMesh take() {
    if (skipped_ > 0)
      out_.warnings.push_back(located(path_.string(), 0, std::to_string(skipped_) +
                                                             " point/line primitive(s) ignored (no surface)"));
    return std::move(out_);
  }

 private:
  int material_slot(int gltf_material) {
    std::string name;
    if (gltf_material >= 0 && gltf_material < static_cast<int>(model_.materials.size()))
      name = model_.materials[gltf_material].name;
    auto [it, inserted] = slots_.try_emplace(name, static_cast<int>(out_.material_names.size()));
    if (inserted) out_.material_names.push_back(name);
    return it->second;
  }

  void primitive(const tinygltf::Primitive& prim, const Eigen::Matrix4d& world, const std::string& what) {
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      ++skipped_;
      return;
    }
    auto pos = prim.attributes.find("POSITION");
    if (pos == prim.attributes.end()) fail(path_, what + ": no POSITION attribute");
    const AccessorView v = view_of(model_, pos->second, path_, what + " POSITION");
    if (v.components != 3) fail(path_, what + ": POSITION is not a VEC3");

    std::vector<uint32_t> idx;
    if (prim.indices >= 0) {
      const AccessorView iv = view_of(model_, prim.indices, path_, what + " indices");
      // glTF 2.0 (3.7.2.1): indices are unsigned byte, short or int scalars; anything else (a float) is refused,
      // never cast.
      if (iv.components != 1 || (iv.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                                 iv.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                                 iv.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
        fail(path_, what + ": indices accessor " + std::to_string(prim.indices) + " has component type " +
                        std::to_string(iv.component_type) + "; glTF indices must be unsigned byte, short or int");
      idx.resize(iv.count);
      for (size_t i = 0; i < iv.count; ++i) idx[i] = static_cast<uint32_t>(iv.get(i, 0));
    } else {
      idx.resize(v.count);
      for (size_t i = 0; i < v.count; ++i) idx[i] = static_cast<uint32_t>(i);
    }

    const size_t base = out_.vertices.size();
    for (size_t i = 0; i < v.count; ++i) {
      const Eigen::Vector4d p(v.get(i, 0), v.get(i, 1), v.get(i, 2), 1.0);
      out_.vertices.push_back((world * p).head<3>());
    }
    // A mirroring transform reverses the winding (glTF spec, "Transformations"); undo it so outward stays outward.
    const bool mirror = world.topLeftCorner<3, 3>().determinant() < 0.0;
    const int slot = material_slot(prim.material);
    auto emit = [&](uint32_t a, uint32_t b, uint32_t c, size_t t) {
      for (uint32_t k : {a, b, c})
        if (k >= v.count)
          fail(path_, what + ": triangle " + std::to_string(t) + " uses vertex " + std::to_string(k) +
                          ", but there are only " + std::to_string(v.count));
      if (mirror) std::swap(b, c);
      out_.triangles.push_back({uint32_t(base + a), uint32_t(base + b), uint32_t(base + c)});
      out_.triangle_material.push_back(slot);
    };
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      for (size_t t = 0; 3 * t + 2 < idx.size(); ++t)
        emit(idx[3 * t], idx[3 * t + 1], idx[3 * t + 2], t);
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      // glTF spec: triangle i = {v_i, v_{i+1+i%2}, v_{i+2-i%2}} keeps a consistent winding along the strip.
      for (size_t t = 0; t + 2 < idx.size(); ++t)
        emit(idx[t], idx[t + 1 + t % 2], idx[t + 2 - t % 2], t);
    } else {
      // glTF spec: triangle i = {v_{i+1}, v_{i+2}, v_0}.
      for (size_t t = 0; t + 2 < idx.size(); ++t) emit(idx[t + 1], idx[t + 2], idx[0], t);
    }
  }

  const tinygltf::Model& model_;
  const std::filesystem::path& path_;
  RawMesh out_;
  std::map<std::string, int> slots_;
  int skipped_ = 0;
};

}  // namespace

void check_glb(std::string_view head, uint64_t file_size, const std::filesystem::path& path) {
  // GLB (glTF 2.0, "Binary glTF Layout"): magic "glTF", version, total length; then chunk 0 = length, "JSON".
  if (head.size() < 20 || std::memcmp(head.data(), "glTF", 4) != 0)
    fail(path, "not a binary glTF file (no 'glTF' magic in a 20-byte header)");
  uint32_t total, chunk_length, chunk_type;
  std::memcpy(&total, head.data() + 8, 4);
  std::memcpy(&chunk_length, head.data() + 12, 4);
  std::memcpy(&chunk_type, head.data() + 16, 4);
  if (total > file_size || chunk_length > file_size - 20 || chunk_type != 0x4E4F534Au)
    fail(path, "GLB header declares " + std::to_string(total) + " bytes and a JSON chunk of " +
                   std::to_string(chunk_length) + " bytes, but the file has " + std::to_string(file_size) +
                   " (truncated or corrupted)");
}

void check_glb_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char head[20] = {};
  in.read(head, 20);
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(path, ec);
  check_glb(std::string_view(head, static_cast<size_t>(in.gcount())), ec ? 0 : size, path);
}

bool gltf_uses_draco_bytes(std::string_view bytes, bool glb) {
  std::string_view text = bytes;
  if (glb) {  // the JSON chunk; check_glb has bounded its length by the file's
    if (bytes.size() < 20) return false;
    uint32_t chunk_length;
    std::memcpy(&chunk_length, bytes.data() + 12, 4);
    if (chunk_length > bytes.size() - 20) return false;
    text = bytes.substr(20, chunk_length);
  }
  const json j = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  return !j.is_discarded() && j.is_object() && lists_draco(j);
}

void check_gltf_json(std::string_view bytes, const std::filesystem::path& path) {
  const json j = json::parse(bytes.begin(), bytes.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object() || !j.contains("asset"))
    fail(path, "not a glTF file: its JSON does not parse to an object with an 'asset'");
}

bool gltf_uses_draco(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".glb" && ext != ".gltf") return false;
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::string bytes;
  if (ext == ".glb") {
    check_glb_file(path);  // before anything the header declares is allocated
    char head[20];
    if (!in.read(head, 20)) return false;
    uint32_t chunk_length;
    std::memcpy(&chunk_length, head + 12, 4);
    bytes.assign(head, 20);
    bytes.resize(20 + size_t(chunk_length));
    if (!in.read(bytes.data() + 20, chunk_length)) return false;
  } else {
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return gltf_uses_draco_bytes(bytes, ext == ".glb");
}

namespace {

RawMesh collect_model(tinygltf::Model& model, const std::string& warn, const std::filesystem::path& path);

}  // namespace

RawMesh read_gltf_tinygltf(const std::filesystem::path& path) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(ignore_image, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  std::string ext = path.extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".glb") check_glb_file(path);
  const bool ok = ext == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, path.string())
                                : loader.LoadASCIIFromFile(&model, &err, &warn, path.string());
  if (!ok) fail(path, "cannot read glTF (tinygltf): " + (err.empty() ? std::string("unknown error") : err));
  return collect_model(model, warn, path);
}

RawMesh read_gltf_tinygltf_bytes(const std::string& bytes, bool glb, const std::filesystem::path& path) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(ignore_image, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  if (glb) check_glb(bytes, bytes.size(), path);
  // No base folder: a glTF read from memory must embed its buffers.
  const bool ok =
      glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                        static_cast<unsigned>(bytes.size()), "")
          : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), static_cast<unsigned>(bytes.size()), "");
  if (!ok) fail(path, "cannot read glTF (tinygltf): " + (err.empty() ? std::string("unknown error") : err));
  return collect_model(model, warn, path);
}

namespace {

RawMesh collect_model(tinygltf::Model& model, const std::string& warn, const std::filesystem::path& path) {
  Collector collect(model, path);
  const Eigen::Matrix4d identity = Eigen::Matrix4d::Identity();
  if (!model.scenes.empty()) {
    const int s = model.defaultScene >= 0 && model.defaultScene < static_cast<int>(model.scenes.size())
                      ? model.defaultScene : 0;
    for (int n : model.scenes[s].nodes) collect.node(n, identity, 0);
  } else if (!model.nodes.empty()) {
    // No scene: every root node (one nobody lists as a child) is drawn.
    std::vector<bool> is_child(model.nodes.size(), false);
    for (const auto& n : model.nodes)
      for (int c : n.children)
        if (c >= 0 && c < static_cast<int>(is_child.size())) is_child[c] = true;
    for (size_t n = 0; n < model.nodes.size(); ++n)
      if (!is_child[n]) collect.node(static_cast<int>(n), identity, 0);
  } else {
    for (size_t m = 0; m < model.meshes.size(); ++m) collect.mesh(static_cast<int>(m), identity);
  }
  RawMesh mesh = collect.take();
  if (!warn.empty()) mesh.warnings.push_back(located(path.string(), 0, "tinygltf: " + warn));
  return mesh;
}

}  // namespace
}  // namespace facetray::detail
