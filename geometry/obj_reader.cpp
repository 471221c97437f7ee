// Streaming Wavefront OBJ reader (geometry/obj_reader.hpp): one pass, line by line, nothing per face on the heap.
#include "geometry/obj_reader.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>

#include "geometry/error.hpp"

namespace facetray::detail {
namespace {

using Vec = Eigen::Vector3d;
using Tri = std::array<uint32_t, 3>;

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// The next whitespace-separated word of `s` (consumed from it); "" at the end of the line or at a # comment.
std::string_view next_word(std::string_view& s) {
  size_t i = 0;
  while (i < s.size() && is_space(s[i])) ++i;
  if (i == s.size() || s[i] == '#') {
    s = {};
    return {};
  }
  size_t j = i;
  while (j < s.size() && !is_space(s[j])) ++j;
  const std::string_view w = s.substr(i, j - i);
  s.remove_prefix(j);
  return w;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// A whole word as a double; "nan" and "inf" parse (and are reported later), an overflow reads as infinite.
bool parse_double(std::string_view w, double& out) {
  if (!w.empty() && w.front() == '+') w.remove_prefix(1);
  const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), out);
  if (ec == std::errc::result_out_of_range) out = HUGE_VAL;
  return end == w.data() + w.size() && !w.empty() && (ec == std::errc() || ec == std::errc::result_out_of_range);
}

// The vertex part of a face corner "v", "v/vt", "v//vn" or "v/vt/vn".
bool parse_index(std::string_view w, long long& out) {
  w = w.substr(0, w.find('/'));
  if (!w.empty() && w.front() == '+') w.remove_prefix(1);
  const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), out);
  return !w.empty() && ec == std::errc() && end == w.data() + w.size();
}

// Writes the n - 2 triangles of polygon `p` (indices into `v`) to `out`, keeping the polygon's winding.
// Quads are fanned from their concave corner, if any (a quad has at most one; as assimp does); larger
// polygons are fanned when convex, otherwise ear-clipped in the plane of their Newell normal, falling back to
// a fan when no ear is found (a self-intersecting polygon).
void triangulate(const std::vector<Vec>& v, const uint32_t* p, size_t n, Tri* out) {
  if (n == 3) {
    out[0] = {p[0], p[1], p[2]};
    return;
  }
  if (n == 4) {
    size_t s = 0;
    for (size_t i = 0; i < 4; ++i) {
      const Vec& c = v[p[i]];
      const Vec left = (v[p[(i + 3) % 4]] - c).normalized(), diag = (v[p[(i + 2) % 4]] - c).normalized(),
                right = (v[p[(i + 1) % 4]] - c).normalized();
      // The diagonal leaves the corner outside the angle between its edges only at the concave corner.
      if (std::acos(std::clamp(left.dot(diag), -1.0, 1.0)) + std::acos(std::clamp(right.dot(diag), -1.0, 1.0)) >
          M_PI) {
        s = i;
        break;
      }
    }
    out[0] = {p[s], p[(s + 1) % 4], p[(s + 2) % 4]};
    out[1] = {p[s], p[(s + 2) % 4], p[(s + 3) % 4]};
    return;
  }
  Vec normal = Vec::Zero();  // Newell: twice the vector area
  for (size_t i = 0; i < n; ++i) normal += v[p[i]].cross(v[p[(i + 1) % n]]);
  int k = 0;
  normal.cwiseAbs().maxCoeff(&k);
  // Project onto the two other axes in cyclic order, swapped when the normal points down that axis, so the
  // projected polygon runs counter-clockwise.
  int a = (k + 1) % 3, b = (k + 2) % 3;
  if (normal[k] < 0) std::swap(a, b);
  std::vector<Eigen::Vector2d> q(n);
  for (size_t i = 0; i < n; ++i) q[i] = {v[p[i]][a], v[p[i]][b]};
  auto cross = [&](size_t i, size_t j, size_t l) {
    return (q[j] - q[i]).x() * (q[l] - q[j]).y() - (q[j] - q[i]).y() * (q[l] - q[j]).x();
  };
  size_t t = 0;
  bool convex = true;
  for (size_t i = 0; i < n && convex; ++i) convex = cross((i + n - 1) % n, i, (i + 1) % n) >= 0.0;
  std::vector<size_t> rest(n);
  for (size_t i = 0; i < n; ++i) rest[i] = i;
  while (!convex && rest.size() > 3) {
    const size_t m = rest.size();
    bool clipped = false;
    for (size_t j = 0; j < m && !clipped; ++j) {
      const size_t i0 = rest[(j + m - 1) % m], i1 = rest[j], i2 = rest[(j + 1) % m];
      if (!(cross(i0, i1, i2) > 0.0)) continue;  // a reflex or flat corner is no ear
      bool empty = true;
      for (size_t r : rest) {
        if (q[r] == q[i0] || q[r] == q[i1] || q[r] == q[i2]) continue;
        if (cross(i0, i1, r) >= 0.0 && cross(i1, i2, r) >= 0.0 && cross(i2, i0, r) >= 0.0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      out[t++] = {p[i0], p[i1], p[i2]};
      rest.erase(rest.begin() + static_cast<long>(j));
      clipped = true;
    }
    if (!clipped) break;
  }
  for (size_t j = 1; j + 1 < rest.size(); ++j) out[t++] = {p[rest[0]], p[rest[j]], p[rest[j + 1]]};
}

class ObjReader {
 public:
  explicit ObjReader(const std::filesystem::path& path) : path_(path) {}

  RawMesh read() {
    std::vector<char> io(size_t(1) << 20);
    std::ifstream in;
    in.rdbuf()->pubsetbuf(io.data(), static_cast<std::streamsize>(io.size()));
    in.open(path_, std::ios::binary);
    if (!in) fail(0, "mesh file cannot be opened");
    return read(in);
  }

  RawMesh read(std::istream& in) {
    std::string line, more;
    int number = 0;
    bool free_form = false;  // inside a cstype ... end section (curves and surfaces carry no triangles)
    while (std::getline(in, line)) {
      const int at = ++number;
      // A line ending in a backslash continues on the next one.
      while (!line.empty() && (line.back() == '\r' || line.back() == '\\')) {
        const bool joined = line.back() == '\\';
        line.pop_back();
        if (joined && std::getline(in, more)) {
          ++number;
          line += ' ';
          line += more;
        }
      }
      std::string_view s(line);
      if (at == 1 && s.substr(0, 3) == "\xEF\xBB\xBF") s.remove_prefix(3);  // UTF-8 byte order mark
      const std::string_view tag = next_word(s);
      if (free_form) {
        free_form = tag != "end";
      } else if (tag == "v") {
        vertex(s, at);
      } else if (tag == "f") {
        face(s, at);
      } else if (tag == "l" || tag == "p") {
        size_t corners = 0;
        while (!next_word(s).empty()) ++corners;
        skipped_ += tag == "p" ? corners : (corners > 0 ? corners - 1 : 0);  // points; segments of a polyline
      } else if (tag == "usemtl") {
        std::string name(trim(s));
        if (name == "DefaultMaterial") name.clear();  // assimp's name for "no material"
        if (!trim(s).empty() && name != material_) material_ = std::move(name), slot_ = -1;
      } else if (tag == "mtllib") {
        mtllibs_.emplace_back(at, std::string(trim(s)));
      } else if (tag == "cstype") {
        free_form = true;
      }
    }
    if (in.bad()) fail(0, "read error");
    finish();
    return std::move(mesh_);
  }

 private:
  struct BadIndex {
    int line;
    size_t triangle;  // the face's first triangle, counted from the start of the file
    long long index;  // as written
    bool definite;    // 0, or negative past the first vertex; otherwise it was past the vertices read so far
  };
  struct Deferred {  // a face with an index not yet known to be valid: triangulated once all vertices are read
    size_t first_triangle, offset, corners;
  };

  [[noreturn]] void fail(int line, const std::string& message) const {
    throw InputError(located(path_.string(), line, message));
  }

  void vertex(std::string_view s, int line) {
    double x[8];
    int n = 0;
    for (std::string_view w = next_word(s); !w.empty(); w = next_word(s)) {
      if (n == 8) break;
      if (!parse_double(w, x[n])) fail(line, "cannot read vertex coordinate '" + std::string(w) + "'");
      ++n;
    }
    if (n != 3 && n != 4 && n != 6 && n != 7)
      fail(line, "vertex: expected x y z (optionally w, or r g b), got " + std::to_string(n) + " numbers");
    Vec p(x[0], x[1], x[2]);
    if (n == 4) {
      if (x[3] == 0.0) fail(line, "vertex: homogeneous coordinate w is 0");
      p /= x[3];
    }
    if (!p.allFinite()) bad_vertices_.emplace_back(mesh_.vertices.size(), line);
    if (mesh_.vertices.size() == UINT32_MAX) fail(line, "more than 4294967295 vertices");
    mesh_.vertices.push_back(p);
  }

  void face(std::string_view s, int line) {
    corners_.clear();
    const size_t first = mesh_.triangles.size();
    bool pending = false;
    const long long read = static_cast<long long>(mesh_.vertices.size());
    for (std::string_view w = next_word(s); !w.empty(); w = next_word(s)) {
      long long i = 0;
      if (!parse_index(w, i)) fail(line, "face: cannot read vertex index '" + std::string(w) + "'");
      // Negative indices count back from the vertices read so far (OBJ spec); positive ones from the start.
      const long long resolved = i < 0 ? read + i : i - 1;
      if (resolved < 0 || resolved >= read) {
        pending = true;
        bad_.push_back({line, first, i, resolved < 0 || resolved >= INT64_C(4294967295)});
      }
      corners_.push_back(static_cast<uint32_t>(std::clamp<long long>(resolved, 0, UINT32_MAX)));
    }
    if (corners_.size() < 3) {
      if (!corners_.empty()) ++skipped_;  // a point or a line written as a face (its indices are still checked)
      return;
    }
    const size_t n = corners_.size();
    mesh_.triangles.resize(first + n - 2);
    mesh_.triangle_material.resize(first + n - 2, slot());
    if (pending) {
      deferred_.push_back({first, deferred_corners_.size(), n});
      deferred_corners_.insert(deferred_corners_.end(), corners_.begin(), corners_.end());
    } else {
      triangulate(mesh_.vertices, corners_.data(), n, &mesh_.triangles[first]);
    }
  }

  // Slot of the current usemtl name, created when the first triangle uses it.
  int slot() {
    if (slot_ < 0) {
      auto [it, inserted] = slots_.try_emplace(material_, static_cast<int>(mesh_.material_names.size()));
      if (inserted) mesh_.material_names.push_back(material_);
      slot_ = it->second;
    }
    return slot_;
  }

  void finish() {
    const size_t total = mesh_.vertices.size();
    for (const BadIndex& b : bad_)  // forward references are fine once the whole file is read
      if (b.definite || b.index > static_cast<long long>(total))
        fail(b.line, "triangle " + std::to_string(b.triangle) + ": vertex index " + std::to_string(b.index) +
                         " out of range (the file has " + std::to_string(total) + " vertices)");
    for (const Deferred& d : deferred_)
      triangulate(mesh_.vertices, &deferred_corners_[d.offset], d.corners, &mesh_.triangles[d.first_triangle]);
    deferred_corners_ = {};

    // Keep only the vertices that triangles use, in file order.
    std::vector<uint32_t> remap(total, UINT32_MAX);
    for (const Tri& t : mesh_.triangles)
      for (uint32_t k : t) remap[k] = 0;
    uint32_t kept = 0;
    for (size_t i = 0; i < total; ++i)
      if (remap[i] == 0) {
        remap[i] = kept;
        mesh_.vertices[kept++] = mesh_.vertices[i];
      }
    for (const auto& [index, line] : bad_vertices_)
      if (remap[index] != UINT32_MAX)
        fail(line, "OBJ vertex " + std::to_string(index + 1) + " is not finite (NaN or Inf)");
    mesh_.vertices.resize(kept);
    mesh_.vertices.shrink_to_fit();
    for (Tri& t : mesh_.triangles)
      for (uint32_t& k : t) k = remap[k];

    if (skipped_ > 0)
      mesh_.warnings.push_back(located(path_.string(), 0, std::to_string(skipped_) +
                                                              " point/line primitive(s) ignored (no surface)"));
    for (const auto& [line, rest] : mtllibs_) warn_missing_mtllib(line, rest);
  }

  // A missing .mtl is only a warning: facetray uses the usemtl names, never the .mtl contents.
  void warn_missing_mtllib(int line, const std::string& rest) {
    if (rest.empty()) return;
    const auto folder = path_.parent_path();
    std::error_code ec;  // a name the OS refuses (too long, say) is just as missing: never a filesystem_error
    if (std::filesystem::exists(folder / rest, ec)) return;  // one name that contains spaces
    std::istringstream names(rest);
    std::string name;
    while (names >> name)
      if (!std::filesystem::exists(folder / name, ec))
        mesh_.warnings.push_back(located(path_.string(), line,
                                         "material library '" + name +
                                             "' not found; usemtl names are kept for material_map"));
  }

  std::filesystem::path path_;
  RawMesh mesh_;
  std::string material_;  // current usemtl name, "" before the first
  int slot_ = -1;         // its slot in mesh_.material_names, -1 = not looked up yet
  std::map<std::string, int> slots_;
  std::vector<uint32_t> corners_;
  std::vector<BadIndex> bad_;
  std::vector<Deferred> deferred_;
  std::vector<uint32_t> deferred_corners_;
  std::vector<std::pair<size_t, int>> bad_vertices_;  // (0-based vertex, line) of non-finite positions
  std::vector<std::pair<int, std::string>> mtllibs_;
  uint64_t skipped_ = 0;
};

}  // namespace

RawMesh read_obj(const std::filesystem::path& path) { return ObjReader(path).read(); }

RawMesh read_obj_bytes(std::string_view bytes, const std::filesystem::path& name) {
  // A read-only stream over the bytes, without copying them.
  struct View : std::streambuf {
    explicit View(std::string_view b) {
      char* p = const_cast<char*>(b.data());
      setg(p, p, p + b.size());
    }
  } view(bytes);
  std::istream in(&view);
  return ObjReader(name).read(in);
}

}  // namespace facetray::detail
