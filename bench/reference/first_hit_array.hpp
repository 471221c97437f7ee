#pragma once
// The independent reference: a classic first-hit pixel array (as NASA SPAD and pyRTX compute it). It shares no code
// with solver/ so that a bug there cannot hide in both; it reads only the mesh (facetray::Geometry).
#include <embree3/rtcore.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "geometry/geometry.hpp"

namespace facetray::reference {

enum class DragLaw { flat_plate, newton, sentman };

// The free stream of the drag law; speed_ratio s and temperature T_inf (K) are used by Sentman only.
struct DragStream {
  DragLaw law = DragLaw::flat_plate;
  double speed_ratio = 0;
  double temperature = 0;
};

// Force (m^2 per unit pressure) and torque (m^3) about spec.reference_point.
struct Wrench6 {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
};

struct FirstHitResult {
  double silhouette = 0;  // m^2, projected area of every pixel that hits
  double lit = 0;         // m^2, pixels whose first hit is an exposed side
  double unexposed = 0;   // m^2, pixels whose first hit is the back of a one-sided triangle (no force)
  Wrench6 srp, drag;
  uint64_t rays = 0;   // primary rays (bounce_rays apart)
  double seconds = 0;  // wall time of trace()
  double pixel = 0;    // m
  // specular_bounces > 0 only. Powers are per unit P (m^2), as the projected areas above are for the primaries.
  // srp_bounce[k - 1]: what the landings k mirror rays after the primary hit add; srp includes all of them, so the
  // SRP of N' < N bounces is srp minus srp_bounce[N'..N-1] (each landing's own reflection escapes by its law).
  std::vector<Wrench6> srp_bounce;
  uint64_t bounce_rays = 0;
  double bounce_escaped = 0;    // specular light seen to leave the spacecraft
  double bounce_unexposed = 0;  // stopped by the back of a one-sided triangle: no force, as for a primary ray
  double bounce_in_flight = 0;  // leaving the last landing, unfollowed (escapes by the facet law)
};

class FirstHitArray {
 public:
  explicit FirstHitArray(const Geometry& g);  // builds the BVH once; keeps its own copy of what it needs
  ~FirstHitArray();
  FirstHitArray(FirstHitArray&& o) noexcept;
  FirstHitArray& operator=(FirstHitArray&& o) noexcept;
  FirstHitArray(const FirstHitArray&) = delete;
  FirstHitArray& operator=(const FirstHitArray&) = delete;

  double radius() const { return radius_; }                   // farthest vertex from centre(), times (1 + 1e-6), m
  const Eigen::Vector3d& centre() const { return centre_; }  // centre of the vertices' bounding box

  // One uniform grid of pixel centres (pitch `pixel`, m) over the disc of radius() around centre(), on the plane
  // perpendicular to dir, first hits only; SRP and drag of every exposed side hit, on projected area pixel^2.
  // dir: toward the Sun / along the velocity relative to the air (normalised here); rays travel along -dir.
  // Sentman adds the lee sides (exposed, n.dir <= 0) as a whole-area facet sum: never shadowed, by the model.
  // Bit-identical for any thread count and for parallel on/off. Throws std::invalid_argument on a zero or
  // non-finite dir, a pixel <= 0, more than 2^31 rays, or a Sentman stream without s > 0 and T_inf > 0.
  // jitter_seed 0 casts at pixel centres (the classic method); any other seed casts each pixel's ray at a random
  // point inside it (stratified sampling: unbiased, free of the aliasing of centres against mesh edges, and two
  // seeds measure its own error).
  // specular_bounces N (0 to kMaxSpecularBounces; 0 = the classic first-hit array, bit for bit): from each lit
  // first hit a mirror ray carries rho_s times the power on, up to N rays; each side it lands on (chosen as for a
  // primary ray; the back of a one-sided triangle stops it with no force) applies the same facet law to that beam.
  // Diffuse light always escapes analytically (no samples). Mirror rays start 2e-6 (R + |centre|) off their surface.
  FirstHitResult trace(const Eigen::Vector3d& dir, double pixel, const DragStream& drag = {}, bool parallel = true,
                       uint64_t jitter_seed = 0, int specular_bounces = 0) const;
  static constexpr int kMaxSpecularBounces = 16;

 private:
  struct Side {
    Eigen::Vector3d normal;  // outward unit normal of the front side (from the winding)
    Eigen::Vector3d centroid;
    double area = 0;
    uint16_t front = 0, back = 0;
    bool two_sided = false;
  };
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  std::vector<Side> tri_;
  std::vector<Material> materials_;
  Eigen::Vector3d reference_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  double radius_ = 0;
};

}  // namespace facetray::reference
