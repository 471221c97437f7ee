#pragma once
// RAII Embree device + scene over a Geometry: robust traversal, high build quality, primitive id = triangle index.
#include <embree3/rtcore.h>

#include <memory>

#include "geometry/geometry.hpp"

namespace facetray {

class EmbreeDevice {
 public:
  EmbreeDevice();  // throws std::runtime_error with Embree's message on failure
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;
  RTCDevice get() const { return device_; }

 private:
  RTCDevice device_ = nullptr;
};

// One committed Embree scene holding every triangle of the geometry as a single mesh (geomID 0). Embree reads
// geometry.triangles in place (a shared index buffer), so the Geometry must outlive the Scene unchanged.
class Scene {
 public:
  explicit Scene(const Geometry& geometry);
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  RTCScene get() const { return scene_; }
  const Geometry& geometry() const { return geometry_; }
  // Bounding sphere of all vertices (metres): rays are launched from a disc of this radius.
  const Eigen::Vector3d& centre() const { return centre_; }
  double radius() const { return radius_; }

 private:
  const Geometry& geometry_;
  std::shared_ptr<EmbreeDevice> device_;
  RTCScene scene_ = nullptr;
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  double radius_ = 0.0;
};

}  // namespace facetray
