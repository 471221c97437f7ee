// Stack survey (solver/stack_survey.hpp): the solver's launch frame and hit filter, counting instead of summing.
#include "solver/stack_survey.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <mutex>

#include "solver/ray_frame.hpp"

namespace facetray {

std::vector<Eigen::Vector3d> cube_directions() {
  std::vector<Eigen::Vector3d> d;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x || y || z) d.push_back(Eigen::Vector3d(x, y, z).normalized());
  return d;
}

StackSurvey survey_stacks(const Scene& scene, const std::vector<Eigen::Vector3d>& dirs, double pixel) {
  const Geometry& g = scene.geometry();
  StackSurvey out;
  out.pixel = pixel;
  out.component_deepest.assign(g.components.size(), 0);
  std::mutex m;
  for (const Eigen::Vector3d& d : dirs) {
    const rays::Frame f = rays::make_frame(scene, d, pixel, 0);
    const size_t tiles = size_t(f.tiles_x) * f.tiles_x;
    tbb::parallel_for(size_t(0), tiles, [&](size_t t) {
      std::vector<uint32_t> per(g.components.size(), 0), deepest_comp(g.components.size(), 0);
      uint32_t deepest = 0;
      uint64_t rays = 0;
      std::array<rays::RayHits, 16> hits;
      std::array<Eigen::Vector3d, 16> origin;
      rays::for_each_packet(f, t, nullptr, [&](const rays::Cell* cells, const int*, int count) {
        rays::cast_all_hits(scene.get(), f, cells, count, false, hits.data(), origin.data());
        rays += count;
        for (int l = 0; l < count; ++l) {
          deepest = std::max(deepest, uint32_t(hits[l].h.size()));
          for (const auto& h : hits[l].h) ++per[g.component(h.prim)];
          for (const auto& h : hits[l].h) {
            const uint32_t comp = g.component(h.prim);
            uint32_t& c = per[comp];
            deepest_comp[comp] = std::max(deepest_comp[comp], c);
            c = 0;
          }
        }
      });
      std::lock_guard<std::mutex> lock(m);
      out.rays += rays;
      if (deepest > out.deepest) out.deepest = deepest, out.deepest_dir = f.dir;
      for (size_t c = 0; c < per.size(); ++c) out.component_deepest[c] = std::max(out.component_deepest[c], deepest_comp[c]);
    });
  }
  return out;
}

}  // namespace facetray
