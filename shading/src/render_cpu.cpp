// The CPU backend: each style as a raster shader (raster/shader.hpp), the fragment math from
// glsl/styles.glsl. The vertex stage is GL's: eye-space position and normal-matrix normal.

#include "nprt/raster/draw.hpp"
#include "nprt/shading/scene.hpp"
#include "style_math.hpp"

namespace nprt::shading {

namespace {

struct Transforms {
  glm::mat4 modelView, mvp;
  glm::mat3 normal;
  explicit Transforms(const Scene& s)
      : modelView(s.camera.view), mvp(s.camera.projection * s.camera.view), normal(normalMatrix(s.camera.view)) {}
};

/// Varyings: eye-space normal (3) and eye-space light vector (3).
struct LitVertexStage {
  static constexpr int kVaryings = 6;
  const Scene* scene;
  Transforms xf;
  void vertex(std::uint32_t i, glm::vec4& glPosition, float* v) const {
    const glm::vec4 p(scene->positions[i], 1.0F);
    glPosition = xf.mvp * p;
    const glm::vec3 n = xf.normal * scene->normals[i];
    const glm::vec3 l = scene->lightEye - glm::vec3(xf.modelView * p);
    v[0] = n.x, v[1] = n.y, v[2] = n.z, v[3] = l.x, v[4] = l.y, v[5] = l.z;
  }
};

template <class Colour> struct LitShader : LitVertexStage {
  static constexpr bool kMayDiscard = false;
  static constexpr bool kNoSideEffects = true;
  Colour colour;
  std::uint8_t fragment(const raster::FragmentQuad<6>& q, glm::vec4 (&out)[4]) const {
    for (int l = 0; l < 4; ++l)
      out[l] = colour(glm::vec3(q.varying[0][l], q.varying[1][l], q.varying[2][l]),
                      glm::vec3(q.varying[3][l], q.varying[4][l], q.varying[5][l]), q, l);
    return 0xF;
  }
};

template <class Colour>
void drawLit(raster::Framebuffer& fb, const Scene& s, const raster::DrawState& state, Colour c) {
  LitShader<Colour> shader{{&s, Transforms(s)}, c};
  raster::drawTriangles(fb, state, shader, static_cast<std::uint32_t>(s.positions.size()), s.indices);
}

/// Pencil: the lit varyings plus the three hatch coordinate sets (6).
struct PencilShader {
  static constexpr int kVaryings = 12;
  static constexpr bool kMayDiscard = false;
  static constexpr bool kNoSideEffects = true;
  LitVertexStage lit;
  glsl::sampler3D hatch;
  void vertex(std::uint32_t i, glm::vec4& glPosition, float* v) const {
    lit.vertex(i, glPosition, v);
    for (int k = 0; k < 6; ++k) v[6 + k] = lit.scene->hatch[i][k];
  }
  std::uint8_t fragment(const raster::FragmentQuad<12>& q, glm::vec4 (&out)[4]) const {
    for (int l = 0; l < 4; ++l) {
      auto v = [&](int k) { return q.varying[k][l]; };
      out[l] = glsl::pencil(hatch, {v(6), v(7)}, {v(8), v(9)}, {v(10), v(11)}, {v(0), v(1), v(2)}, {v(3), v(4), v(5)});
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
  using Q = raster::FragmentQuad<6>;
  switch (s.style) {
  case Style::Normals:
    drawLit(fb, s, mesh, [](glm::vec3 n, glm::vec3, const Q&, int) { return glsl::normalsColour(n); });
    break;
  case Style::Depth:
    drawLit(fb, s, mesh, [](glm::vec3, glm::vec3, const Q& q, int l) { return glsl::depthColour(q.fragDepth[l]); });
    break;
  case Style::PrimitiveId:
    drawLit(fb, s, mesh,
            [](glm::vec3, glm::vec3, const Q& q, int l) { return glsl::primitiveIdColour(q.primitiveId[l]); });
    break;
  case Style::Flat: {
    const glm::vec4 c(s.diffuse, 1.0F);
    drawLit(fb, s, mesh, [c](glm::vec3, glm::vec3, const Q&, int) { return c; });
    break;
  }
  case Style::ThreeTone: {
    const glm::vec3 d = s.diffuse;
    drawLit(fb, s, mesh, [d](glm::vec3 n, glm::vec3 l, const Q&, int) { return glsl::threeTone(n, l, d); });
    break;
  }
  case Style::Pencil: {
    const PencilShader shader{{&s, Transforms(s)}, {s.hatchTexture.get(), s.hatchSampler}};
    raster::drawTriangles(fb, mesh, shader, static_cast<std::uint32_t>(s.positions.size()), s.indices);
    break;
  }
  }
  drawSceneLines(fb, s, lines);
}

} // namespace nprt::shading
