#pragma once
// Coincident faces: distinct triangles that lie in one plane and overlap with positive area, as CAD exports carry
// them (duplicated shells, a panel and its cover, a face exported twice). The solver lights one face of such a
// stack (docs/solver.md); `facetray inspect` reports where they are (docs/geometry.md, "Coincident faces").
#include <cstdint>
#include <utility>
#include <vector>

#include "geometry/geometry.hpp"

namespace facetray {

// Two faces are coplanar when their normals differ by less than this (rad) up to sign, and every corner of one
// lies within kCoincidentRelativeDistance times the model's bounding-box diagonal of the other's plane; the
// solver's ray layers use 1e-6 of the bounding radius. Duplicated CAD faces agree to float round-off (~1e-7).
inline constexpr double kCoincidentAngle = 1e-6;
inline constexpr double kCoincidentRelativeDistance = 1e-6;

struct ComponentCoincidence {
  uint64_t coincident_pairs = 0;   // overlapping pairs with at least one face in this component
  uint64_t cross_component_pairs = 0;  // of those, pairs whose other face is in another component
  uint64_t opposed_pairs = 0;      // of those, back to back (normals opposite: a zero-thickness double wall)
  double coincident_area = 0.0;    // m^2 of this component's faces covered by another face (overlap, capped)
  uint32_t shells = 0;             // edge-connected pieces
  uint32_t duplicated_shells = 0;  // shells whose area is >= 99 % covered, face by face, by one other shell
};

struct CoincidenceReport {
  std::vector<ComponentCoincidence> components;  // as Geometry::components
  uint64_t pairs = 0;                            // every overlapping pair once
  std::vector<std::pair<uint32_t, uint32_t>> pair_list;  // those pairs, triangle indices (lower first)
};

// Exact in the plane: overlap areas by polygon clipping, so faces that only share an edge never count.
CoincidenceReport find_coincident_faces(const Geometry& g);

}  // namespace facetray
