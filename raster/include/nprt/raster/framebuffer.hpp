#pragma once
// The render target: RGBA8 colour, a depth buffer (D24 unorm or D32F), and an optional primitive-id
// buffer. Rows are stored bottom-up, as GL's window coordinates (origin lower left); an image file
// is written top row first, so the one flip happens at save time (GL-RULES.md, "Coverage").

#include <array>
#include <cstdint>
#include <vector>

namespace nprt::raster {

enum class DepthFormat { D24, D32F };

/// D24's largest value, 2^24 - 1: a fixed-point depth is round(z (2^24 - 1)) (GL 4.6 section
/// 2.3.5.1, the conversion of a float in [0, 1] to an unsigned normalised integer of b bits).
inline constexpr double kD24Max = 16777215.0;

using Rgba8 = std::array<std::uint8_t, 4>;
/// 16-bit RGBA, for output only (the framebuffer is RGBA8, as GL's): a supersampled render's
/// resolve keeps its averages' precision in it (shading/supersample.hpp).
using Rgba16 = std::array<std::uint16_t, 4>;

/// The largest framebuffer side nprt draws (the command line's --width and --height, and the
/// samples across of --supersample): with the guard band it bounds every window coordinate
/// (setup.hpp's fixed-point budget).
inline constexpr int kMaxFramebufferExtent = 8192;

/// The primitive-id value of a pixel no triangle wrote.
inline constexpr std::uint32_t kNoPrimitive = 0xFFFFFFFFu;

/// 24-bit unorm from a window-space depth in [0, 1]: round(z * (2^24 - 1)), round to nearest.
std::uint32_t depthToD24(float z);

class Framebuffer {
public:
  Framebuffer(int width, int height, DepthFormat depth = DepthFormat::D24, bool primitiveIds = false);

  int width() const { return width_; }
  int height() const { return height_; }
  DepthFormat depthFormat() const { return depthFormat_; }
  bool hasPrimitiveIds() const { return !primId_.empty(); }

  void clear(Rgba8 colour, float depth = 1.0F);

  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * width_ + x; }
  Rgba8& colour(int x, int y) { return colour_[index(x, y)]; }
  const Rgba8& colour(int x, int y) const { return colour_[index(x, y)]; }
  std::uint32_t primitiveId(int x, int y) const { return primId_.empty() ? kNoPrimitive : primId_[index(x, y)]; }
  /// Depth as stored: the 24-bit value for D24, the float's bits for D32F.
  std::uint32_t depthBits(int x, int y) const { return depth_[index(x, y)]; }
  /// Depth as a float in [0, 1].
  float depth(int x, int y) const;

  const std::vector<Rgba8>& colours() const { return colour_; }
  std::vector<Rgba8>& colours() { return forgetCleanTiles(), colour_; }
  std::vector<std::uint32_t>& depthStorage() { return forgetCleanTiles(), depth_; }
  const std::vector<std::uint32_t>& depthStorage() const { return depth_; }
  std::vector<std::uint32_t>& primitiveIdStorage() { return forgetCleanTiles(), primId_; }
  const std::vector<std::uint32_t>& primitiveIdStorage() const { return primId_; }

  /// The buffers' memory as the draw pipeline writes it (draw.hpp), which keeps the clean tiles
  /// (below) itself; primitiveId is null without a primitive-id buffer.
  struct Pixels {
    Rgba8* colour;
    std::uint32_t* depth;
    std::uint32_t* primitiveId;
  };
  Pixels pixels() { return {colour_.data(), depth_.data(), primId_.empty() ? nullptr : primId_.data()}; }

  /// Which of the draw pipeline's tiles hold nothing but the values of the clear that last wrote
  /// them (`colour` and `depth` as stored, no primitive), so that a clear to the same values need
  /// not write them again (draw.hpp). Kept by the pipeline; forgotten (`known` false) by clear()
  /// and by every other mutable access to the buffers, which may have written anything anywhere
  /// (at the call: a reference kept across a draw and written through after it goes unseen).
  struct CleanTiles {
    std::vector<std::uint8_t> tile;
    std::uint32_t colour = 0, depth = 0;
    bool known = false;
  };
  CleanTiles& cleanTiles() { return clean_; }

private:
  int width_, height_;
  DepthFormat depthFormat_;
  std::vector<Rgba8> colour_;
  std::vector<std::uint32_t> depth_; // D24 value, or the bits of a D32F value (compared as float)
  std::vector<std::uint32_t> primId_;
  CleanTiles clean_;
  void forgetCleanTiles() { clean_.known = false; }
};

} // namespace nprt::raster
