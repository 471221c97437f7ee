#pragma once
// How deep the surface stacks of a model are: the most surfaces one ray crosses, over a set of directions, in
// all and per component (`facetray inspect`). CAD assemblies reach 40 and more (MLI layers, doubled shells).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "geometry/scene.hpp"

namespace facetray {

struct StackSurvey {
  uint32_t deepest = 0;                      // most hits along one ray
  Eigen::Vector3d deepest_dir = Eigen::Vector3d::Zero();  // the first direction where it was seen
  std::vector<uint32_t> component_deepest;   // per component: most of its own hits along one ray
  uint64_t rays = 0;
  double pixel = 0.0;                        // m
};

// Uniform pixel grid (pitch `pixel`, pixel centres) over the bounding disc, every hit collected, per direction.
StackSurvey survey_stacks(const Scene& scene, const std::vector<Eigen::Vector3d>& dirs, double pixel);

// The 26 directions of a cube's faces, edges and corners: CAD parts are mostly axis-aligned, so stacks are
// deepest along these.
std::vector<Eigen::Vector3d> cube_directions();

}  // namespace facetray
