#pragma once
// Mesh checks on one component after units and transforms: vertex welding, open / non-manifold edges, winding
// orientation per closed surface ("shell"), and the units sanity check (docs/geometry.md, "Checks").
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace facetray::checks {

// Weld tolerance relative to the component's bounding-box diagonal: above float round-off of exported
// coordinates (~6e-8 relative), far below any feature that matters for forces.
inline constexpr double kWeldRelativeTolerance = 1e-7;
// A triangle whose area is below this times diagonal^2 is degenerate (dropped by build_geometry).
inline constexpr double kDegenerateRelativeArea = 1e-12;

// Representative vertex per vertex: vertices within `tolerance` (max-norm) of an earlier one map to it.
// tolerance <= 0 welds exactly equal positions only.
std::vector<uint32_t> weld_vertices(const std::vector<Eigen::Vector3d>& vertices, double tolerance);

struct SurfaceCheck {
  uint64_t open_edges = 0;         // welded edges used by exactly one triangle
  uint64_t nonmanifold_edges = 0;  // welded edges used by more than two triangles
  std::string orientation;         // of the winding as read: "outward" | "inward" | "mixed" | "open"
  std::vector<uint8_t> flip;       // per triangle: 1 = reverse its winding so its normal points outward
  std::vector<uint8_t> two_sided;  // per triangle: 1 = its shell has no known outward side
  std::vector<uint32_t> shell;     // per triangle: index of its shell
  uint32_t shells = 0;             // edge-connected pieces
  uint32_t open_shells = 0;        // shells with open edges (two-sided)
  uint32_t inward_shells = 0;      // consistent but wound inward (flipped)
  uint32_t reoriented_shells = 0;  // closed, inconsistent winding, made consistent and outward
  uint32_t unresolved_shells = 0;  // closed, but no outward side could be found (two-sided)
};

// `triangles` index `vertices`; `weld` comes from weld_vertices over the same vertices. Triangles whose welded
// corners repeat must have been removed. Every value reported here is about the file's winding; `flip` says how
// to store the triangles so that closed shells face outward.
SurfaceCheck check_surface(const std::vector<Eigen::Vector3d>& vertices, const std::vector<uint32_t>& weld,
                           const std::vector<std::array<uint32_t, 3>>& triangles);

// Orientation of a whole made of parts: all "outward" -> "outward", all "inward" -> "inward", any "open" ->
// "open", otherwise "mixed". An empty list gives "open".
std::string combine_orientations(const std::vector<std::string>& parts);

// "" when the bounding-box diagonal (m) looks like a spacecraft (0.01 m .. 200 m), else the warning text.
std::string units_warning(double bbox_diagonal_m);

}  // namespace facetray::checks
