// RAII Embree device and scene: one triangle geometry, robust traversal, high build quality (docs/geometry.md);
// the index buffer is the Geometry's own triangle array.
#include "geometry/scene.hpp"

#include <malloc.h>

#include <array>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <string>

namespace facetray {
namespace {

// Embree reports errors through a callback inside its C API; record them there and throw after the call
// returns, so no exception ever unwinds through Embree's frames.
thread_local std::string embree_error;

void on_embree_error(void*, RTCError code, const char* message) {
  if (code == RTC_ERROR_NONE || !embree_error.empty()) return;  // keep the first error of a call sequence
  embree_error = std::string("Embree error ") + std::to_string(static_cast<int>(code)) + ": " +
                 (message ? message : "(no message)");
}

void throw_if_embree_failed(RTCDevice device, const char* what) {
  std::string message;
  message.swap(embree_error);
  const RTCError code = device ? rtcGetDeviceError(device) : RTC_ERROR_NONE;
  if (message.empty() && code != RTC_ERROR_NONE)
    message = "Embree error " + std::to_string(static_cast<int>(code));
  if (!message.empty()) throw std::runtime_error(std::string(what) + ": " + message);
}

// One device per process is plenty (Embree's thread pool is per device); scenes share it while any is alive.
std::shared_ptr<EmbreeDevice> shared_device() {
  static std::mutex mutex;
  static std::weak_ptr<EmbreeDevice> cached;
  std::lock_guard<std::mutex> lock(mutex);
  auto device = cached.lock();
  if (!device) {
    device = std::make_shared<EmbreeDevice>();
    cached = device;
  }
  return device;
}

}  // namespace

EmbreeDevice::EmbreeDevice() {
  device_ = rtcNewDevice(nullptr);
  if (device_ == nullptr) {
    const RTCError code = rtcGetDeviceError(nullptr);
    throw std::runtime_error("cannot create Embree device (error " + std::to_string(static_cast<int>(code)) + ")");
  }
  rtcSetDeviceErrorFunction(device_, on_embree_error, nullptr);
}

EmbreeDevice::~EmbreeDevice() {
  if (device_) rtcReleaseDevice(device_);
}

Scene::Scene(const Geometry& geometry) : geometry_(geometry), device_(shared_device()) {
  // Heap freed by the caller (mesh import, grouping) would otherwise stay resident under Embree's own memory.
  malloc_trim(0);
  RTCDevice dev = device_->get();
  embree_error.clear();
  scene_ = rtcNewScene(dev);
  throw_if_embree_failed(dev, "rtcNewScene");
  try {
    // Robust: watertight-ish traversal so rays do not slip between adjacent triangles at shared edges.
    // Context filter: the solver collects every hit along a ray (shadowed surfaces too); unused otherwise.
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);

    if (!geometry.triangles.empty()) {
      RTCGeometry geom = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
      throw_if_embree_failed(dev, "rtcNewGeometry");
      rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
      // Vertices: Embree traces float; the geometry keeps double. Its own buffer is padded for 16-byte loads.
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                            3 * sizeof(float), geometry.vertices.size()));
      if (v == nullptr) {
        rtcReleaseGeometry(geom);
        throw_if_embree_failed(dev, "rtcSetNewGeometryBuffer");
        throw std::runtime_error("rtcSetNewGeometryBuffer: out of memory");
      }
      for (size_t i = 0; i < geometry.vertices.size(); ++i)
        for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(geometry.vertices[i][k]);
      // Indices: std::array<uint32_t, 3> is 12 contiguous bytes, exactly RTC_FORMAT_UINT3, so Embree reads the
      // geometry's own array (which outlives the scene: Scene keeps a reference to the Geometry anyway).
      static_assert(sizeof(std::array<uint32_t, 3>) == 3 * sizeof(unsigned));
      rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, geometry.triangles.data(), 0,
                                 3 * sizeof(unsigned), geometry.triangles.size());
      try {
        throw_if_embree_failed(dev, "rtcSetSharedGeometryBuffer");
      } catch (...) {
        rtcReleaseGeometry(geom);
        throw;
      }
      rtcCommitGeometry(geom);
      const unsigned id = rtcAttachGeometry(scene_, geom);  // first and only geometry: geomID 0
      rtcReleaseGeometry(geom);
      throw_if_embree_failed(dev, "building the Embree geometry");
      if (id != 0) throw std::runtime_error("Embree geometry id is not 0");
    }
    rtcCommitScene(scene_);
    throw_if_embree_failed(dev, "rtcCommitScene");
    malloc_trim(0);  // the builder's temporary arrays
  } catch (...) {
    rtcReleaseScene(scene_);
    scene_ = nullptr;
    throw;
  }

  // Bounding sphere: centre of the bounding box, radius to the farthest vertex.
  if (!geometry.vertices.empty()) {
    Eigen::AlignedBox3d box;
    for (const auto& p : geometry.vertices) box.extend(p);
    centre_ = box.center();
    double r2 = 0.0;
    for (const auto& p : geometry.vertices) r2 = std::max(r2, (p - centre_).squaredNorm());
    radius_ = std::sqrt(r2);
  }
}

Scene::~Scene() {
  if (scene_) rtcReleaseScene(scene_);
}

}  // namespace facetray
