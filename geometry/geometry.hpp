#pragma once
// The assembled spacecraft: every triangle in metres in the body frame, with component, materials, area, normal.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "geometry/cad_import.hpp"
#include "geometry/model.hpp"

namespace facetray {

struct ComponentInfo {
  std::string name;
  uint32_t first_triangle = 0;   // triangles of a component are contiguous
  uint32_t triangle_count = 0;
  double area = 0.0;             // m^2
  std::string orientation;       // of the file's winding: "outward" | "inward" | "mixed" | "open"
  uint64_t degenerate_dropped = 0;
  uint64_t open_edges = 0;
  uint64_t nonmanifold_edges = 0;
  std::optional<CadReport> cad;  // STEP/IGES components: file unit, tessellation, parts (docs/step-iges.md)
};

// Structure-of-arrays facet data; triangle i is Embree primitive i, so hit -> facet is O(1).
struct Geometry {
  ModelSpec spec;                                   // materials, drag, rays, reference point (metres)
  std::vector<Eigen::Vector3d> vertices;            // metres, body frame
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<uint16_t> front_material;             // per triangle, index into spec.materials
  std::vector<uint8_t> two_sided;                   // per triangle: 1 = on an open surface (no outward side)
                                                    // or its component has back_material
  std::vector<ComponentInfo> components;
  // Per component, not per triangle (6 B per triangle less, docs/performance-findings.md F6); see component().
  std::vector<uint32_t> component_first;            // each component's first triangle, in component order
  std::vector<int32_t> component_back;              // each component's back_material, or -1: the front one

  // Mesh checks (reported by `facetray inspect`).
  uint64_t degenerate_dropped = 0;
  uint64_t open_edges = 0;
  uint64_t nonmanifold_edges = 0;
  std::string orientation;                          // "outward" | "inward" | "mixed" | "open"
  std::string units_warning;                        // "" when the size looks plausible
  double tessellation_area = 0.0;                   // m^2, STEP/IGES: sum of |B-rep - triangle area| per face
  std::vector<std::string> warnings;

  size_t size() const { return triangles.size(); }
  // Per triangle, from the winding (closed surfaces are stored wound outward, docs/geometry.md). Computed, not
  // stored: 32 B per triangle on the peak (docs/performance-findings.md, F6); the same arithmetic gives the same bits.
  Eigen::Vector3d winding_cross(size_t i) const {  // (v1-v0)x(v2-v0), twice the area along the normal
    const auto& t = triangles[i];
    return (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]);
  }
  Eigen::Vector3d normal(size_t i) const {  // unit; never degenerate (build_geometry drops those)
    const Eigen::Vector3d n = winding_cross(i);
    return n / n.norm();
  }
  double area(size_t i) const { return 0.5 * winding_cross(i).norm(); }  // m^2
  // A component's triangles are contiguous, so triangle i is in the last component starting at or before it.
  uint32_t component(size_t i) const {
    return uint32_t(std::upper_bound(component_first.begin(), component_first.end(), uint32_t(i)) -
                    component_first.begin() - 1);
  }
  uint16_t back_material(size_t i) const {  // index into spec.materials
    const int32_t b = component_back[component(i)];
    return b < 0 ? front_material[i] : uint16_t(b);
  }
  double total_area() const;
  Eigen::AlignedBox3d bbox() const;
};

// Imports all components, applies units and transforms, binds materials, drops degenerate triangles and runs
// the mesh checks. Throws InputError on bad input.
Geometry build_geometry(const ModelSpec& spec);
inline Geometry load_geometry(const std::filesystem::path& model_path) {
  return build_geometry(load_model_spec(model_path));
}

}  // namespace facetray
