#include "nprt/raster/framebuffer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace nprt::raster {

std::uint32_t depthToD24(float z) {
  // In double: z * (2^24 - 1) is not exact in float for z near 1.
  return static_cast<std::uint32_t>(std::nearbyint(static_cast<double>(std::clamp(z, 0.0F, 1.0F)) * kD24Max));
}

namespace {
/// Depth d as a buffer of format f stores it.
std::uint32_t storedDepth(DepthFormat f, float d) {
  if (f == DepthFormat::D24) return depthToD24(d);
  std::uint32_t bits = 0;
  std::memcpy(&bits, &d, 4);
  return bits;
}
} // namespace

// Made cleared to 0 and depth 1, each buffer written once: a new framebuffer's pages are first
// touched here, and the kernel's zeroing of them is most of a one-shot render's start (perf).
Framebuffer::Framebuffer(int width, int height, DepthFormat depth, bool primitiveIds)
    : width_(width), height_(height), depthFormat_(depth),
      colour_(static_cast<std::size_t>(width) * height, Rgba8{0, 0, 0, 0}),
      depth_(colour_.size(), storedDepth(depth, 1.0F)), primId_(primitiveIds ? colour_.size() : 0, kNoPrimitive) {}

void Framebuffer::clear(Rgba8 c, float d) {
  forgetCleanTiles();
  std::fill(colour_.begin(), colour_.end(), c);
  std::fill(depth_.begin(), depth_.end(), storedDepth(depthFormat_, d));
  std::fill(primId_.begin(), primId_.end(), kNoPrimitive);
}

float Framebuffer::depth(int x, int y) const {
  const std::uint32_t b = depth_[index(x, y)];
  if (depthFormat_ == DepthFormat::D24) return static_cast<float>(b / kD24Max);
  float f;
  std::memcpy(&f, &b, 4);
  return f;
}

} // namespace nprt::raster
