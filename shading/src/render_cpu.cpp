// The CPU backend: each style of the table (styles.hpp) as a raster shader (raster/shader.hpp)
// whose vertex and fragment stages are the style's functions in glsl/styles.glsl, compiled as C++.

#include "nprt/raster/draw.hpp"
#include "nprt/shading/scene.hpp"
#include "style_math.hpp"

#include <cstring>

namespace nprt::shading {

namespace {

/// What every style's shader reads of the scene: the attributes and the uniforms of styles.glsl.
struct StyleInputs {
  const Scene* scene;
  glm::mat4 mvp;
  glsl::Uniforms uniforms;
  glsl::Textures textures;

  explicit StyleInputs(const Scene& s)
      : scene(&s), mvp(s.camera.projection * s.camera.view), uniforms{s.camera.view, normalMatrix(s.camera.view),
                                                                      s.lightEye, s.diffuse},
        textures{{s.hatchTexture.get(), s.hatchSampler}} {}

  glsl::Attributes attributes(std::uint32_t i) const {
    glsl::Attributes a{scene->positions[i], scene->normals[i], {}, {}, {}};
    if (!scene->hatch.empty()) {
      const auto& h = scene->hatch[i];
      a.hatch0 = {h[0], h[1]}, a.hatch1 = {h[2], h[3]}, a.hatch2 = {h[4], h[5]};
    }
    return a;
  }
};

/// A style as a raster shader: V is its varyings struct (floats only, interpolated as a flat
/// array), Vertex and Fragment its functions in styles.glsl.
template <class V, V (*Vertex)(glsl::Attributes, glsl::Uniforms),
          glsl::vec4 (*Fragment)(V, glsl::Uniforms, glsl::Textures, glsl::Fragment)>
struct StyleShader {
  static constexpr int kVaryings = static_cast<int>(sizeof(V) / sizeof(float));
  static_assert(sizeof(V) == kVaryings * sizeof(float), "varyings are floats");
  static constexpr bool kMayDiscard = false;
  static constexpr bool kNoSideEffects = true;
  StyleInputs in;

  void vertex(std::uint32_t i, glm::vec4& glPosition, float* varyings) const {
    const glsl::Attributes a = in.attributes(i);
    glPosition = in.mvp * glm::vec4(a.position, 1.0F);
    const V v = Vertex(a, in.uniforms);
    std::memcpy(varyings, &v, sizeof v);
  }
  std::uint8_t fragment(const raster::FragmentQuad<kVaryings>& q, glm::vec4 (&out)[4]) const {
    for (int l = 0; l < 4; ++l) {
      float flat[kVaryings];
      for (int k = 0; k < kVaryings; ++k) flat[k] = q.varying[k][l];
      V v;
      std::memcpy(&v, flat, sizeof v);
      const glsl::Fragment f{{q.fragCoordX[l], q.fragCoordY[l], q.fragDepth[l]}, q.primitiveId[l], q.frontFacing[l]};
      out[l] = Fragment(v, in.uniforms, in.textures, f);
    }
    return 0xF;
  }
};

/// Lines: a constant colour.
struct LineShader {
  static constexpr int kVaryings = 0;
  static constexpr bool kMayDiscard = false;
  static constexpr bool kNoSideEffects = true;
  const Scene* scene;
  glm::mat4 mvp;
  glm::vec4 colour;
  void vertex(std::uint32_t i, glm::vec4& glPosition, float*) const {
    glPosition = mvp * glm::vec4(scene->linePoints[i], 1.0F);
  }
  std::uint8_t fragment(const raster::FragmentQuad<0>&, glm::vec4 (&out)[4]) const {
    for (auto& o : out) o = colour;
    return 0xF;
  }
};

void drawSceneLines(raster::Framebuffer& fb, const Scene& s, const raster::DrawState& state) {
  if (s.linePoints.empty()) return;
  std::vector<std::uint32_t> idx(s.linePoints.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<std::uint32_t>(i);
  const LineShader shader{&s, s.camera.projection * s.camera.view, glm::vec4(s.lineColour, 1.0F)};
  raster::drawLines(fb, state, shader, static_cast<std::uint32_t>(idx.size()), idx);
}

template <class Shader> void drawMesh(raster::Framebuffer& fb, const Scene& s, const raster::DrawState& state) {
  const Shader shader{StyleInputs(s)};
  raster::drawTriangles(fb, state, shader, static_cast<std::uint32_t>(s.positions.size()), s.indices);
}

} // namespace

raster::Rgba8 primitiveIdRgba8(std::uint32_t id) {
  const glm::vec4 c = glsl::primitiveIdColour(id);
  return {raster::toUnorm8(c.r), raster::toUnorm8(c.g), raster::toUnorm8(c.b), raster::toUnorm8(c.a)};
}

raster::Framebuffer renderCpu(const Scene& s) {
  raster::Framebuffer fb(s.width, s.height, raster::DepthFormat::D24, true);
  renderCpu(s, fb);
  return fb;
}

void renderCpu(const Scene& s, raster::Framebuffer& fb, raster::PixelTrace* trace, raster::DrawStats* stats) {
  raster::DrawState mesh = s.state, lines = s.lineState;
  mesh.trace = lines.trace = trace;
  mesh.stats = lines.stats = stats;
  const glm::vec4 bg = glm::clamp(s.background, 0.0F, 1.0F);
  const raster::ClearValues clear{
      {raster::toUnorm8(bg.r), raster::toUnorm8(bg.g), raster::toUnorm8(bg.b), raster::toUnorm8(bg.a)}};
  mesh.clear = &clear; // the mesh's draw clears each tile before rasterizing it
  switch (s.style) {
#define NPRT_STYLE_DRAW(e, name, varyings, vertex, fragment, flags)                                                    \
  case Style::e:                                                                                                       \
    drawMesh<StyleShader<glsl::varyings, glsl::vertex##Vertex, glsl::fragment##Fragment>>(fb, s, mesh);                \
    break;
    NPRT_STYLES(NPRT_STYLE_DRAW)
#undef NPRT_STYLE_DRAW
  }
  drawSceneLines(fb, s, lines);
}

} // namespace nprt::shading
