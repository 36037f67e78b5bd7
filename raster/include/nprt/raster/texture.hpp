#pragma once
// Textures and samplers with the GL specification's formulas, in float (GL 4.6 §8.14, ES 3.0
// §3.8.10): 2D, 2D array and 3D; R8 and RGBA8; NEAREST and LINEAR; the *_MIPMAP_* filters for 2D
// and 2D arrays; REPEAT, CLAMP_TO_EDGE and MIRRORED_REPEAT.
//
// LINEAR: u = size * s, i0 = wrap(floor(u - 1/2)), i1 = wrap(i0 + 1), alpha = frac(u - 1/2); the
// same for j / beta and k / gamma; the result is the weighted sum of 2, 4 or 8 texels, in the
// spec's order. This is the reference mode: llvmpipe matches it under GALLIVM_PERF=no_aos_sampling
// (its default path filters RGBA8 in 8.8 fixed point instead; GL-RULES.md).

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace nprt::raster {

enum class TextureTarget { Tex2D, Tex2DArray, Tex3D };
enum class TextureFormat { R8, RGBA8 };
enum class Filter {
  Nearest,
  Linear,
  NearestMipmapNearest,
  LinearMipmapNearest,
  NearestMipmapLinear,
  LinearMipmapLinear
};
enum class Wrap { Repeat, ClampToEdge, MirroredRepeat };

struct Sampler {
  Filter minFilter = Filter::Linear;
  Filter magFilter = Filter::Linear; ///< Nearest or Linear
  Wrap wrapS = Wrap::Repeat, wrapT = Wrap::Repeat, wrapR = Wrap::Repeat;
};

struct TextureLevel {
  int width = 0, height = 0, depth = 1; ///< depth: layers of a 2D array, slices of a 3D texture
  std::vector<std::uint8_t> texels;     ///< row-major, x fastest, then y, then z; channels per texel
};

class Texture {
public:
  /// Level 0 from texels (width x height x depth x channels bytes).
  Texture(TextureTarget target, TextureFormat format, int width, int height, int depth,
          std::vector<std::uint8_t> texels);

  /// Every level given: level i + 1 is max(1, w / 2) x max(1, h / 2) of level i, the same depth, down
  /// to 1 x 1 (a complete mipmap chain, GL 4.6 §8.14.4), for images drawn per level (a tonal art
  /// map's, whose levels are not filtered from each other). Not for 3D textures.
  Texture(TextureTarget target, TextureFormat format, std::vector<TextureLevel> levels);

  /// Fills levels 1..q with 2x2 (2D, per layer) box-filtered averages, rounded to nearest. The
  /// GL backend uploads these same levels rather than calling glGenerateMipmap, so both backends
  /// sample identical data. 3D textures are not mipmapped here.
  void generateMipmaps();

  TextureTarget target() const { return target_; }
  TextureFormat format() const { return format_; }
  int channels() const { return format_ == TextureFormat::R8 ? 1 : 4; }
  int levelCount() const { return static_cast<int>(levels_.size()); }
  const TextureLevel& level(int i) const { return levels_[static_cast<std::size_t>(i)]; }

  /// Texel (i, j, k) of a level as float RGBA; R8 gives (r, 0, 0, 1) as GL does.
  glm::vec4 fetch(int level, int i, int j, int k) const;

  /// Level 0's first channel as the floats fetch() gives (texel / 255), one per texel, made on
  /// the first call (thread-safe): what the specialised samplers read (sample_linear3d.hpp).
  const std::vector<float>& redAsFloat() const;

  /// Every level of an RGBA8 texture as one array of 32-bit texels (the bytes r, g, b, a in
  /// memory order), level l from levelOffsets()[l]: what the 2D-array sampler gathers
  /// (sample_linear_array.hpp). Made on the first call (thread-safe), after which the levels
  /// must not change.
  const std::vector<std::uint32_t>& packedTexels() const;
  const std::vector<std::size_t>& levelOffsets() const;

private:
  TextureTarget target_;
  TextureFormat format_;
  std::vector<TextureLevel> levels_;
  struct RedCache {
    std::once_flag once;
    std::vector<float> red;
  };
  std::shared_ptr<RedCache> red_ = std::make_shared<RedCache>(); // level 0 never changes: copies share it
  struct PackedCache {
    std::once_flag once;
    std::vector<std::uint32_t> texels;
    std::vector<std::size_t> offsets;
  };
  std::shared_ptr<PackedCache> packed_ = std::make_shared<PackedCache>();
  const PackedCache& packed() const;
};

/// wrap() of GL 4.6 Table 8.20 on an integer texel coordinate.
int wrapCoord(Wrap w, int i, int size);

/// Filters one level at normalised coordinates (s, t, r); for 2D arrays r is the layer index
/// (rounded and clamped, GL 4.6 §8.14.2), for 2D it is ignored.
glm::vec4 sampleLevel(const Texture& tex, const Sampler& smp, int level, bool linear, glm::vec3 str);

/// texture(): with the level of detail lambda already computed (0 = magnification).
glm::vec4 textureLod(const Texture& tex, const Sampler& smp, glm::vec3 str, float lambda);

/// lambda from derivatives of the normalised coordinates (GL 4.6 eq. 8.4-8.6):
/// rho = max(|d(u,v,w)/dx|, |d(u,v,w)/dy|) in texels of level 0, lambda = log2(rho).
float textureLambda(const Texture& tex, glm::vec3 dPdx, glm::vec3 dPdy);

} // namespace nprt::raster
