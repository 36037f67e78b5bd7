#include "nprt/reference/embree_visibility.hpp"

#include "nprt/core/error.hpp"
#include "nprt/core/parallel.hpp"

#include <embree3/rtcore.h>
#include <glm/glm.hpp>

#include <cstring>
#include <limits>
#include <string>

#include "nprt/raster/setup.hpp"

namespace nprt::reference {

// The device, scene and geometry, each released by its owner whatever throws; Embree's errors
// reach us through the device's error callback (the first one is kept) and become nprt errors.
struct EmbreeScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::string error;

  Impl() {
#ifdef NPRT_PARALLEL_STD
    // ThreadSanitizer builds (core/parallel.hpp): Embree's own TBB workers are invisible to TSan,
    // so its BVH builds run on the calling thread; the ray casts stay on our (checked) threads.
    device = rtcNewDevice("threads=1");
#else
    device = rtcNewDevice(nullptr);
#endif
    if (!device) throw Error("Embree: cannot create a device: " + describe(rtcGetDeviceError(nullptr)));
    rtcSetDeviceErrorFunction(device, &Impl::onError, this);
  }
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  /// Throws the first error Embree reported since the last check.
  void check(const char* during) {
    if (error.empty()) return;
    const std::string message = "Embree: " + std::string(during) + ": " + error;
    error.clear();
    throw Error(message);
  }

  static std::string describe(RTCError code) {
    switch (code) {
    case RTC_ERROR_NONE: return "no error";
    case RTC_ERROR_UNKNOWN: return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
    case RTC_ERROR_CANCELLED: return "cancelled";
    }
    return "error " + std::to_string(static_cast<int>(code));
  }
  static void onError(void* self, RTCError code, const char* message) {
    auto& e = static_cast<Impl*>(self)->error;
    if (e.empty()) e = describe(code) + (message && *message ? std::string(" (") + message + ")" : std::string());
  }
};

/// Owns a geometry until it is attached to a scene.
struct GeometryHandle {
  RTCGeometry g;
  ~GeometryHandle() {
    if (g) rtcReleaseGeometry(g);
  }
};

EmbreeScene::EmbreeScene(const std::vector<glm::vec3>& positions, const std::vector<std::uint32_t>& indices)
    : impl_(std::make_unique<Impl>()) {
  impl_->scene = rtcNewScene(impl_->device);
  impl_->check("rtcNewScene");
  const GeometryHandle geometry{rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE)};
  impl_->check("rtcNewGeometry");
  RTCGeometry g = geometry.g;
  auto* vb = static_cast<float*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), positions.size()));
  auto* ib = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), indices.size() / 3));
  impl_->check("geometry buffers");
  if (!vb || !ib) throw Error("Embree: cannot allocate geometry buffers");
  std::memcpy(vb, positions.data(), positions.size() * sizeof(glm::vec3));
  std::memcpy(ib, indices.data(), indices.size() * sizeof(std::uint32_t));
  // Embree skips triangles with a NaN vertex (behind the eye in windowSpaceVertices).
  rtcCommitGeometry(g);
  rtcAttachGeometry(impl_->scene, g);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST); // watertight traversal
  rtcCommitScene(impl_->scene);
  impl_->check("building the BVH");
}

EmbreeScene::~EmbreeScene() = default;

void EmbreeScene::firstHits(const std::vector<glm::vec3>& from, const std::vector<glm::vec3>& to,
                            std::vector<std::uint32_t>& ids) const {
  ids.assign(from.size(), raster::kNoPrimitive);
  constexpr std::size_t kPacket = 8;
  parallel::forEach(std::size_t{0}, (from.size() + kPacket - 1) / kPacket, [&](std::size_t p) {
    alignas(32) RTCRayHit8 rh;
    alignas(32) int valid[kPacket]; // rtcIntersect8 requires 32-byte alignment
    for (std::size_t k = 0; k < kPacket; ++k) {
      const std::size_t i = p * kPacket + k;
      valid[k] = i < from.size() ? -1 : 0;
      const glm::vec3 o = i < from.size() ? from[i] : glm::vec3(0),
                      d = i < from.size() ? to[i] - from[i] : glm::vec3(1);
      rh.ray.org_x[k] = o.x, rh.ray.org_y[k] = o.y, rh.ray.org_z[k] = o.z;
      rh.ray.dir_x[k] = d.x, rh.ray.dir_y[k] = d.y, rh.ray.dir_z[k] = d.z;
      rh.ray.tnear[k] = 0.0F, rh.ray.tfar[k] = 1.0F;
      rh.ray.time[k] = 0.0F, rh.ray.mask[k] = 0xFFFFFFFFu, rh.ray.id[k] = static_cast<unsigned>(k), rh.ray.flags[k] = 0;
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    rtcIntersect8(valid, impl_->scene, &ctx, &rh);
    for (std::size_t k = 0; k < kPacket; ++k) {
      const std::size_t i = p * kPacket + k;
      if (i < from.size() && rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID) ids[i] = rh.hit.primID[k];
    }
  });
}

void EmbreeScene::crossingCounts(const std::vector<glm::vec3>& from, const std::vector<glm::vec3>& to, int cap,
                                 std::vector<std::uint8_t>& counts) const {
  counts.assign(from.size(), 0);
  parallel::forEach(std::size_t{0}, from.size(), [&](std::size_t i) {
    const glm::vec3 d = to[i] - from[i];
    // Past a hit by a relative step: the hit's own triangle, or its neighbour through a shared
    // edge (watertight traversal may report the edge on both), is not counted twice.
    constexpr float kStep = 1e-5F;
    float t = 0.0F;
    int n = 0;
    while (n < cap) {
      RTCRayHit rh;
      rh.ray.org_x = from[i].x, rh.ray.org_y = from[i].y, rh.ray.org_z = from[i].z;
      rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
      rh.ray.tnear = t, rh.ray.tfar = 1.0F, rh.ray.time = 0.0F, rh.ray.mask = 0xFFFFFFFFu, rh.ray.id = 0;
      rh.ray.flags = 0;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID, rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);
      rtcIntersect1(impl_->scene, &ctx, &rh);
      if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) break;
      ++n;
      t = rh.ray.tfar + kStep;
    }
    counts[i] = static_cast<std::uint8_t>(n);
  });
}

bool EmbreeScene::segmentClear(glm::vec3 from, glm::vec3 to, float tolerance) const {
  RTCRay r;
  const glm::vec3 d = to - from;
  r.org_x = from.x, r.org_y = from.y, r.org_z = from.z;
  r.dir_x = d.x, r.dir_y = d.y, r.dir_z = d.z;
  r.tnear = 0.0F, r.tfar = 1.0F - tolerance, r.time = 0.0F, r.mask = 0xFFFFFFFFu, r.id = 0, r.flags = 0;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcOccluded1(impl_->scene, &ctx, &r);
  return r.tfar >= 0.0F; // Embree sets tfar to -inf when occluded
}

raster::Framebuffer EmbreeScene::primitiveIdImage(int width, int height) const {
  const std::size_t n = static_cast<std::size_t>(width) * height;
  std::vector<glm::vec3> from(n), to(n);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * width + x;
      from[i] = {x + 0.5F, y + 0.5F, 0.0F};
      to[i] = {x + 0.5F, y + 0.5F, 1.0F};
    }
  raster::Framebuffer fb(width, height, raster::DepthFormat::D24, true);
  fb.clear({0, 0, 0, 0});
  firstHits(from, to, fb.primitiveIdStorage());
  return fb;
}

} // namespace nprt::reference
