// build_geometry: read every component's mesh, place it in the body frame in metres, bind materials, drop
// degenerate triangles, run the mesh checks, and lay the triangles out contiguously per component.
#include <malloc.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include "geometry/cad_import.hpp"
#include "geometry/error.hpp"
#include "geometry/geometry.hpp"
#include "geometry/material_match.hpp"
#include "geometry/mesh.hpp"
#include "geometry/mesh_checks.hpp"

namespace facetray {
namespace {

// cos and sin of an angle in degrees, exact at multiples of 90 so quarter turns map axes onto axes exactly.
std::pair<double, double> cos_sin_deg(double deg) {
  const double r = std::fmod(deg, 360.0);
  if (std::fmod(r, 90.0) == 0.0) {
    const int q = ((static_cast<int>(r / 90.0) % 4) + 4) % 4;
    static constexpr double c[4] = {1, 0, -1, 0}, s[4] = {0, 1, 0, -1};
    return {c[q], s[q]};
  }
  const double a = deg * (M_PI / 180.0);
  return {std::cos(a), std::sin(a)};
}

// XYZ Euler angles: R = Rz(z) * Ry(y) * Rx(x) applied to column vectors, i.e. the rotation about X acts first.
Eigen::Matrix3d euler_xyz_deg(const Eigen::Vector3d& deg) {
  const auto [cx, sx] = cos_sin_deg(deg.x());
  const auto [cy, sy] = cos_sin_deg(deg.y());
  const auto [cz, sz] = cos_sin_deg(deg.z());
  Eigen::Matrix3d rx, ry, rz;
  rx << 1, 0, 0, 0, cx, -sx, 0, sx, cx;
  ry << cy, 0, sy, 0, 1, 0, -sy, 0, cy;
  rz << cz, -sz, 0, sz, cz, 0, 0, 0, 1;
  return rz * ry * rx;
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "'" : ", '") + n + "'";
  return s;
}

std::vector<std::string> material_names(const ModelSpec& spec) {
  std::vector<std::string> names;
  for (const auto& m : spec.materials) names.push_back(m.name);
  return names;
}

// Model material id of `name`, or an InputError at the component's line with a did-you-mean.
uint16_t material_id(const ModelSpec& spec, const ComponentSpec& c, const std::string& name,
                     const std::string& what) {
  for (size_t i = 0; i < spec.materials.size(); ++i)
    if (spec.materials[i].name == name) return static_cast<uint16_t>(i);
  std::string msg = "component '" + c.name + "': " + what + " '" + name + "' is not a defined material";
  const std::string near = closest_match(name, material_names(spec));
  if (!near.empty()) msg += " (did you mean '" + near + "'?)";
  throw InputError(located(spec.file.string(), c.line, msg));
}

// One component, transformed, cleaned and checked, with local vertex indices.
struct Part {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<uint16_t> front;
  checks::SurfaceCheck check;
  uint64_t dropped = 0;
  std::optional<CadReport> cad;  // STEP/IGES: what the import did, with kept triangles per part
};

// STEP/IGES through OpenCASCADE with the component's deflections; every other format through read_mesh.
RawMesh read_component_mesh(const ModelSpec& spec, const ComponentSpec& c, std::optional<CadReport>& cad) {
  if (!is_cad_mesh(c.mesh)) return read_mesh(c.mesh);
  const CadTessellation tess{c.tessellation_linear.value_or(0.0), c.tessellation_angular.value_or(0.0)};
  cad.emplace();
  return read_cad(c.mesh, tess, spec.unit_scale, spec.units, &*cad);
}

Part make_part(const ModelSpec& spec, const ComponentSpec& c, std::vector<std::string>& warnings) {
  Part part;
  RawMesh raw = read_component_mesh(spec, c, part.cad);
  for (auto& w : raw.warnings) warnings.push_back(std::move(w));

  // Materials: mesh material name (or STEP/IGES colour, or a glob) -> model material via material_map, else
  // the component default (geometry/material_match.hpp has the order).
  const uint16_t fallback = material_id(spec, c, c.material, "material");
  std::vector<uint16_t> slot_material(raw.material_names.size(), fallback);
  std::vector<std::string> unmapped;
  std::set<std::string> used_keys;
  const std::vector<std::string> keys = ordered_material_keys(c);
  for (size_t s = 0; s < raw.material_names.size(); ++s) {
    const std::string& name = raw.material_names[s];
    const std::string colour = s < raw.material_colours.size() ? raw.material_colours[s] : "";
    if (const std::string* key = match_material_key(keys, name, colour)) {
      slot_material[s] = material_id(spec, c, c.material_map.at(*key), "material_map['" + *key + "'] ->");
      used_keys.insert(*key);
    } else if (!c.material_map.empty()) {
      std::string label = name.empty() ? "(no material)" : name;
      if (!colour.empty()) label += " " + colour;
      if (std::find(unmapped.begin(), unmapped.end(), label) == unmapped.end()) unmapped.push_back(label);
    }
  }
  if (part.cad)
    for (size_t s = 0; s < part.cad->parts.size() && s < slot_material.size(); ++s)
      part.cad->parts[s].material = spec.materials[slot_material[s]].name;
  if (!unmapped.empty())
    warnings.push_back(located(spec.file.string(), c.line,
                               "component '" + c.name + "': mesh material(s) " + join(unmapped) +
                                   " not in material_map; they get the default '" + c.material + "'"));
  std::vector<std::string> mesh_names(raw.material_names.begin(), raw.material_names.end());
  for (const auto& colour : raw.material_colours)
    if (!colour.empty()) mesh_names.push_back(colour);
  for (const auto& key : keys) {
    if (used_keys.count(key)) continue;
    std::string msg = "component '" + c.name + "': material_map key '" + key + "' matches no material of " +
                      c.mesh.filename().string();
    const std::string near = closest_match(key, mesh_names);
    if (!near.empty()) msg += " (did you mean '" + near + "'?)";
    warnings.push_back(located(spec.file.string(), c.line, msg));
  }

  // Place in the body frame: v' = R * (unit_scale * v) + translate (translate is already in metres).
  const Eigen::Matrix3d rot = euler_xyz_deg(c.rotate_deg);
  std::vector<Eigen::Vector3d> placed = std::move(raw.vertices);  // transformed in place: no second copy
  Eigen::AlignedBox3d box;
  for (auto& p : placed) {
    p = rot * (spec.unit_scale * p) + c.translate;
    box.extend(p);
  }
  const double diag = box.diagonal().norm();
  const std::vector<uint32_t> weld = checks::weld_vertices(placed, checks::kWeldRelativeTolerance * diag);

  // Degenerate: (near-)zero area relative to the component's size, or corners that weld together.
  const double min_area = checks::kDegenerateRelativeArea * diag * diag;
  std::vector<uint32_t> remap(placed.size(), UINT32_MAX);
  for (size_t t = 0; t < raw.triangles.size(); ++t) {
    const auto& tri = raw.triangles[t];
    const double area = 0.5 * (placed[tri[1]] - placed[tri[0]]).cross(placed[tri[2]] - placed[tri[0]]).norm();
    if (weld[tri[0]] == weld[tri[1]] || weld[tri[1]] == weld[tri[2]] || weld[tri[0]] == weld[tri[2]] ||
        !(area >= min_area) || area == 0.0) {
      ++part.dropped;
      continue;
    }
    std::array<uint32_t, 3> local{};
    for (int k = 0; k < 3; ++k) {
      if (remap[tri[k]] == UINT32_MAX) {
        remap[tri[k]] = static_cast<uint32_t>(part.vertices.size());
        part.vertices.push_back(placed[tri[k]]);
      }
      local[k] = remap[tri[k]];
    }
    part.triangles.push_back(local);
    part.front.push_back(slot_material[raw.triangle_material[t]]);
    if (part.cad && size_t(raw.triangle_material[t]) < part.cad->parts.size())
      ++part.cad->parts[raw.triangle_material[t]].kept_triangles;
  }
  if (part.triangles.empty())
    throw InputError(located(spec.file.string(), c.line,
                             "component '" + c.name + "': all " + std::to_string(raw.triangles.size()) +
                                 " triangles of " + c.mesh.string() + " are degenerate (zero area)"));
  if (part.dropped > 0)
    warnings.push_back(located(spec.file.string(), c.line,
                               "component '" + c.name + "': dropped " + std::to_string(part.dropped) +
                                   " degenerate triangle(s)"));

  // Re-weld the kept vertices: a representative may have belonged only to dropped triangles.
  const std::vector<uint32_t> kept_weld =
      checks::weld_vertices(part.vertices, checks::kWeldRelativeTolerance * diag);
  part.check = checks::check_surface(part.vertices, kept_weld, part.triangles);

  const auto& k = part.check;
  if (k.inward_shells > 0)
    warnings.push_back(located(spec.file.string(), c.line,
                               "component '" + c.name + "': " + std::to_string(k.inward_shells) +
                                   " closed surface(s) wound inward; stored normals flipped to point outward"));
  if (k.reoriented_shells > 0)
    warnings.push_back(located(spec.file.string(), c.line,
                               "component '" + c.name + "': " + std::to_string(k.reoriented_shells) +
                                   " closed surface(s) with inconsistent winding; re-wound consistently outward"));
  if (k.unresolved_shells > 0)
    warnings.push_back(located(spec.file.string(), c.line,
                               "component '" + c.name + "': " + std::to_string(k.unresolved_shells) +
                                   " closed surface(s) without a usable outward side (inconsistent winding or "
                                   "no enclosed volume); treated as two-sided"));
  return part;
}

}  // namespace

double Geometry::total_area() const {
  double sum = 0.0;
  for (size_t i = 0; i < size(); ++i) sum += area(i);
  return sum;
}

Eigen::AlignedBox3d Geometry::bbox() const {
  Eigen::AlignedBox3d box;
  for (const auto& v : vertices) box.extend(v);
  return box;
}

Geometry build_geometry(const ModelSpec& spec) {
  const std::string file = spec.file.string();
  if (spec.components.empty()) throw InputError(located(file, 0, "the model has no components"));
  if (spec.materials.empty()) throw InputError(located(file, 0, "the model defines no materials"));
  if (spec.materials.size() > 65535) throw InputError(located(file, 0, "more than 65535 materials"));
  if (!(spec.unit_scale > 0.0) || !std::isfinite(spec.unit_scale))
    throw InputError(located(file, 0, "units: scale must be a positive number of metres per unit"));

  Geometry g;
  g.spec = spec;
  g.warnings = spec.warnings;
  // Two passes: every component is read, cleaned and checked first (28 B per triangle), then the arrays are
  // allocated once at their exact size and each part is freed as soon as it is copied. Growing the arrays
  // component by component instead copies them, briefly holding twice the geometry.
  std::vector<Part> parts;
  std::vector<uint16_t> backs;
  size_t vertex_total = 0, triangle_total = 0;
  for (const ComponentSpec& c : spec.components) {
    if (!c.translate.allFinite() || !c.rotate_deg.allFinite())
      throw InputError(located(file, c.line, "component '" + c.name + "': translate/rotate must be finite"));
    parts.push_back(make_part(spec, c, g.warnings));
    backs.push_back(c.back_material ? material_id(spec, c, *c.back_material, "back_material") : 0);
    vertex_total += parts.back().vertices.size();
    triangle_total += parts.back().triangles.size();
  }
  if (vertex_total > UINT32_MAX || triangle_total > UINT32_MAX)
    throw InputError(located(file, 0, "more than 4294967295 vertices or triangles in all"));
  g.vertices.reserve(vertex_total);
  g.triangles.reserve(triangle_total);
  g.front_material.reserve(triangle_total);
  g.two_sided.reserve(triangle_total);

  std::vector<std::string> orientations;
  for (size_t ci = 0; ci < spec.components.size(); ++ci) {
    const ComponentSpec& c = spec.components[ci];
    Part part = std::move(parts[ci]);
    const uint16_t back = backs[ci];

    ComponentInfo info;
    info.name = c.name;
    info.first_triangle = static_cast<uint32_t>(g.triangles.size());
    info.triangle_count = static_cast<uint32_t>(part.triangles.size());
    info.orientation = part.check.orientation;
    info.degenerate_dropped = part.dropped;
    info.open_edges = part.check.open_edges;
    info.nonmanifold_edges = part.check.nonmanifold_edges;
    if (part.cad) g.tessellation_area += part.cad->tessellation_area;
    info.cad = std::move(part.cad);
    g.component_first.push_back(info.first_triangle);
    g.component_back.push_back(c.back_material ? int32_t(back) : -1);

    const uint32_t base = static_cast<uint32_t>(g.vertices.size());
    g.vertices.insert(g.vertices.end(), part.vertices.begin(), part.vertices.end());
    for (size_t t = 0; t < part.triangles.size(); ++t) {
      auto tri = part.triangles[t];
      if (part.check.flip[t]) std::swap(tri[1], tri[2]);  // closed surfaces are stored wound outward
      g.triangles.push_back({base + tri[0], base + tri[1], base + tri[2]});
      g.front_material.push_back(part.front[t]);
      g.two_sided.push_back(static_cast<uint8_t>(part.check.two_sided[t] || c.back_material.has_value()));
      info.area += g.area(g.triangles.size() - 1);
    }
    g.degenerate_dropped += part.dropped;
    g.open_edges += part.check.open_edges;
    g.nonmanifold_edges += part.check.nonmanifold_edges;
    orientations.push_back(info.orientation);
    g.components.push_back(std::move(info));
    const bool large = part.triangles.size() > 50'000;
    part = Part{};
    if (large) malloc_trim(0);  // hand the copied part back to the OS before the next one is copied
  }
  g.orientation = checks::combine_orientations(orientations);
  g.units_warning = checks::units_warning(g.bbox().diagonal().norm());
  // The meshes' and checks' freed heap would otherwise stay resident under the Embree build that follows.
  malloc_trim(0);
  return g;
}

}  // namespace facetray
