#pragma once
// Fixed-function state of a draw: what glEnable/glDepthFunc/glPolygonOffset/glCullFace set.

#include "nprt/raster/framebuffer.hpp"

#include <cstddef>
#include <cstdint>

namespace nprt::raster {

struct PixelTrace;
struct DrawStats;

enum class CullMode { None, Back, Front };
enum class DepthFunc { Less, LEqual, Always };

/// glClearColor / glClearDepth values; primitive ids clear to kNoPrimitive.
struct ClearValues {
  Rgba8 colour{0, 0, 0, 0};
  float depth = 1.0F;
};

/// A sample's place in a pixel, in 1/256 pixel from its lower-left corner (y up).
struct SamplePosition {
  int x, y;
};
/// 4x multisampling's sample positions: llvmpipe's, as glGetMultisamplefv(GL_SAMPLE_POSITION)
/// reports them, (0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875) (the standard
/// rotated grid), in sample order.
inline constexpr SamplePosition kSamplePositions4[4] = {{96, 32}, {224, 96}, {32, 160}, {160, 224}};
/// The farthest a sample of kSamplePositions4 lies from its pixel's centre in x or y, 1/256 pixel.
inline constexpr int kSampleMargin = 96;

struct DrawState {
  CullMode cull = CullMode::None; ///< front faces are counter-clockwise in window coordinates (GL_CCW)
  bool depthTest = true;
  DepthFunc depthFunc = DepthFunc::Less;
  bool depthWrite = true;
  bool colourWrite = true;
  /// glPolygonOffset(factor, units): o = factor * max(|dz/dx|, |dz/dy|) + r * units (GL 4.6 §14.6.5).
  float offsetFactor = 0.0F;
  float offsetUnits = 0.0F;
  /// Standard alpha blending: src * a_src + dst * (1 - a_src) (used for lines).
  bool blend = false;
  /// glLineWidth, in pixels.
  float lineWidth = 1.0F;
  /// Multisampling (GL 4.6 §14.3.1): 1, or 4 samples a pixel at kSamplePositions4, the draw's
  /// framebuffer holding sample 0 and `moreSamples` samples 1, 2, 3 (framebuffers of its size).
  /// Coverage and depth are taken at each sample, each fragment shaded once at its pixel's centre
  /// (a pixel whose samples 0 and k show the same primitive takes sample 0's colour for k).
  int samples = 1;
  Framebuffer* const* moreSamples = nullptr;
  /// The sample one pass of rasterization is at, in 1/256 pixel from the pixel's lower-left corner
  /// (the centre, 128, without multisampling): set by the draw for each of its samples.
  int sampleX = 128, sampleY = 128;
  /// Lines as the rectangles of multisampled rasterization (GL 4.6 §14.5.4, llvmpipe's
  /// rectangular lines, setup_line.hpp) rather than the aliased diamond-exit parallelograms.
  bool rectangularLines = false;
  /// The sample's place in the pixel as floats (exact: multiples of 1/256).
  float sampleFx() const { return static_cast<float>(sampleX) / 256.0F; }
  float sampleFy() const { return static_cast<float>(sampleY) / 256.0F; }
  /// Added to the index of each primitive to give gl_PrimitiveID.
  std::uint32_t primitiveIdBase = 0;
  /// Debugging (trace.hpp): when set, the draw touches only the pixel (trace->x, trace->y) and
  /// records each of its fragments there.
  PixelTrace* trace = nullptr;
  /// When set, the draw first clears the framebuffer to these values (glClear before the draw),
  /// tile by tile as each tile is rasterized (draw.hpp).
  const ClearValues* clear = nullptr;
  /// When set, the draw adds its counters and stage times (stats.hpp).
  DrawStats* stats = nullptr;
  /// Not GL state: a draw sets up, bins and rasterizes at most this many chunks of 4096
  /// primitives at a time (draw.hpp), which bounds its memory; the image does not depend on it.
  std::size_t batchChunks = 64;
};

} // namespace nprt::raster
