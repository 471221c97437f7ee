#pragma once
// Light that leaves a lit surface, followed on (docs/physics.md, "Reflections and re-emission"). The classic facet
// law lets every reflected or re-emitted photon escape; on a concave spacecraft some of it lands on another
// surface and pushes again. A chain starts where a primary ray lit a facet side and follows, up to `bounces`
// secondary rays deep: the specular part along its exact mirror direction, and the Lambertian parts (diffuse
// reflection, thermal re-emission) along cosine-weighted samples. Every surface a chain reaches applies the facet
// law to the light it receives with its own reflection escaping, so the force telescopes to "incident momentum
// minus outgoing momentum" over all hops, with nothing counted twice.
#include <Eigen/Core>
#include <cstdint>

#include "geometry/scene.hpp"
#include "solver/exposed_sides.hpp"

namespace facetray {

struct ChainSettings {
  int bounces = 0;          // secondary rays along a chain after the primary hit
  int diffuse_samples = 0;  // cosine-weighted rays per Lambertian part at the primary hit (one at later hits)
};

class LightChains {
 public:
  LightChains(const Scene& scene, ChainSettings settings);

  // A primary ray of the pass (per unit projected area) lit, at x, a side of unit normal n (toward the Sun S),
  // material mat and emission e. The caller has applied that side's own law (add_side); this adds what its
  // reflected and emitted light does next: forces, torques and energy moved out of Accumulator::kInFlight, and
  // the diffuse samples' variance times cell_area. `seed` fixes every sample (per grid node and cell, never per
  // thread). Returns a signature of where the specular path went (for the pass's refinement); nonzero. `rays`
  // counts the secondary rays cast.
  uint64_t trace(const Eigen::Vector3d& x, const Eigen::Vector3d& n, const Material& mat, Emission e,
                 const Eigen::Vector3d& S, uint64_t seed, double cell_area, double* vals, uint64_t& rays) const;

  const ChainSettings& settings() const { return settings_; }

 private:
  struct Hop;
  struct Sink {  // where a chain's values go
    double* vals;
    uint64_t rays = 0;
  };
  void leave(const Hop& hop, uint64_t seed, Sink& out, uint64_t* specular_sig) const;
  // A secondary ray from origin, on a side of normal n0, along d (d . n0 > 0), carrying reflected + emitted power
  // (kept apart only for escapes).
  void arrive(const Eigen::Vector3d& origin, const Eigen::Vector3d& n0, const Eigen::Vector3d& d, double reflected,
              double emitted, int depth, uint64_t seed, Sink& out, uint64_t* specular_sig) const;
  void lambertian(const Hop& hop, bool back, double reflected, double emitted, uint64_t seed, Sink& out) const;

  const Scene& scene_;
  ChainSettings settings_;
  double layer_ = 0.0;   // m: hits this close along a ray lie on one surface layer (coincident faces)
  float tfar_ = 0.0f;
};

}  // namespace facetray
