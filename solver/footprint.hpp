#pragma once
// Where the model can be hit, per direction: a conservative mask of the 4x4-pixel packets of a launch frame that
// the projected model may cover, so a pass casts no ray that is certain to miss. Most pixels of the bounding disc
// miss a real spacecraft (docs/performance.md), and a miss costs ray setup and a traversal all the same.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "geometry/geometry.hpp"
#include "solver/ray_frame.hpp"

namespace facetray {

// Triangles in groups of up to kClusterSize, spatially coherent (Morton order of centroids), each with its
// axis-aligned box, and groups of kGroupSize such clusters with theirs. Built once per solver; a direction
// projects the boxes instead of the triangles, a group's own box where it covers only a few packets anyway or
// the grid is coarse.
class Footprint {
 public:
  static constexpr int kClusterSize = 32, kGroupSize = 32;
  explicit Footprint(const Geometry& g);

  // One byte per packet (packet (bi, bj) covers pixels 4bi..4bi+3, 4bj..4bj+3), row-major with
  // rays::packets_per_side(f) per row: 1 where some cluster box projects onto the packet's square, else 0.
  void mask(const rays::Frame& f, std::vector<uint8_t>& out) const;
  size_t clusters() const { return lo_.size(); }

 private:
  std::vector<Eigen::Vector3d> lo_, hi_;    // cluster boxes (double: the frame's own precision)
  std::vector<Eigen::Vector3d> glo_, ghi_;  // group boxes: clusters kGroupSize g .. kGroupSize (g + 1) - 1
};

}  // namespace facetray
