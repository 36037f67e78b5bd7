// Included by exactly one translation unit per instruction set (render_cpu.cpp, render_cpu_avx2.cpp).
// The CPU backend: each style of the table (styles.hpp) as a raster shader (raster/shader.hpp)
// whose vertex and fragment stages are the style's functions in glsl/styles.glsl, compiled as C++.
// Compiled twice (isa.hpp): render_cpu.cpp for baseline x86-64, render_cpu_avx2.cpp for AVX2,
// whose fragment stage runs eight lanes at once through style_math_wide.hpp.

#include "nprt/raster/draw.hpp"
#include "nprt/shading/scene.hpp"
#include "style_math.hpp"
#if defined(NPRT_BUILD_AVX2)
#include "style_math_wide.hpp"
#endif

#include <cstddef>
#include <cstring>
#include <type_traits>

namespace nprt::shading {
inline namespace NPRT_ISA {

namespace {

/// What every style's shader reads of the scene: the attributes and the uniforms of styles.glsl.
struct StyleInputs {
  const Scene* scene;
  glm::mat4 mvp;
  glsl::Uniforms uniforms;
  glsl::Textures textures;

  explicit StyleInputs(const Scene& s)
      : scene(&s), mvp(s.camera.projection * s.camera.view), uniforms{s.camera.view, normalMatrix(s.camera.view),
                                                                      s.lightEye,    s.diffuse,
                                                                      s.tamScale(),  s.paperAbove},
        textures{{s.hatchTexture.get(), s.hatchSampler}, {s.tamTexture.get(), s.tamSampler}} {}

  /// What cornerAttributes(i) reads, on its way into the cache.
  void prefetchCorner(std::uint32_t i) const {
    raster::prefetchLine(&scene->hatch[i]);
    raster::prefetchLine(reinterpret_cast<const char*>(&scene->hatch[i]) + sizeof(scene->hatch[i]) - 1);
  }

  /// The attributes of the mesh's own vertex p, for a hatching scene (per-corner ones left 0).
  glsl::Attributes meshAttributes(std::uint32_t p) const {
    return {scene->meshPositions[p], scene->meshNormals[p], {}, {}, {}, 0.0F, {}};
  }
  /// Corner i's own attributes, for a hatching scene (its mesh vertex's left 0).
  glsl::Attributes cornerAttributes(std::uint32_t i) const {
    const auto& h = scene->hatch[i];
    glsl::Attributes a{{}, {}, {h[0], h[1]}, {h[2], h[3]}, {h[4], h[5]}, 0.0F, {}};
    a.corner[static_cast<int>(i % 3)] = 1.0F; // per face corner: vertex 3 f + k is corner k (scene.hpp)
    return a;
  }

  glsl::Attributes attributes(std::uint32_t i) const {
    glsl::Attributes a{scene->positions[i], scene->normals[i], {}, {}, {}, 0.0F, {}};
    if (!scene->curvature.empty()) a.curvature = scene->curvature[i];
    if (!scene->hatch.empty()) {
      const auto& h = scene->hatch[i];
      a.hatch0 = {h[0], h[1]}, a.hatch1 = {h[2], h[3]}, a.hatch2 = {h[4], h[5]};
      a.corner[static_cast<int>(i % 3)] = 1.0F; // per face corner: vertex 3 f + k is corner k (scene.hpp)
    }
    return a;
  }
};

/// The first of a derivative style's varyings that its fragment function differentiates (the
/// struct's last members; raster/shader.hpp): the TAM's coordinate sets. The others' derivatives
/// are never formed on the CPU (GLSL forms them, unread).
template <class V> constexpr int differentiatedFrom() {
  if constexpr (std::is_same_v<V, glsl::Tam>)
    return static_cast<int>(offsetof(glsl::Tam, st0) / sizeof(float));
  else
    return 0;
}

/// The first of a hatching style's varyings that depend on the face corner (its coordinate sets
/// and barycentric weights, copies of the corner's attributes): those before, the normal and the
/// light vector, are functions of the mesh vertex's position and normal alone (litVertex), shared
/// by its corners (raster/shader.hpp).
template <class V> constexpr int sharedVaryings() {
  if constexpr (std::is_same_v<V, glsl::Tam>)
    return static_cast<int>(offsetof(glsl::Tam, weights) / sizeof(float));
  else if constexpr (std::is_same_v<V, glsl::Pencil>)
    return static_cast<int>(offsetof(glsl::Pencil, st0) / sizeof(float));
  else
    return 0;
}

/// A style as a raster shader: V is its varyings struct (floats only, interpolated as a flat
/// array), Vertex and Fragment its functions in styles.glsl, Flags its table entry's (styles.hpp); a Fragment that
/// takes the varyings' derivatives too (the kDerivatives flag) makes it a kDerivatives shader (raster/shader.hpp).
template <class V, V (*Vertex)(glsl::Attributes, glsl::Uniforms), auto Fragment, unsigned Flags> struct StyleShader {
  static constexpr int kVaryings = static_cast<int>(sizeof(V) / sizeof(float));
  static constexpr bool kReadsVaryings = !(Flags & kNoVaryings); // raster/shader.hpp
  static_assert(sizeof(V) == kVaryings * sizeof(float), "varyings are floats");
  static constexpr bool kMayDiscard = false;
  static constexpr bool kNoSideEffects = true;
  static constexpr bool kDerivatives =
      std::is_invocable_v<decltype(Fragment), V, V, V, glsl::Uniforms, glsl::Textures, glsl::Fragment>;
  static constexpr int kDerivativesFrom = differentiatedFrom<V>();
  StyleInputs in;

  // Flattened: glm's matrix products inlined (out of line they were 6% of a pencil frame).
  [[gnu::flatten]] void vertex(std::uint32_t i, glm::vec4& glPosition, float* varyings) const {
    const glsl::Attributes a = in.attributes(i);
    glPosition = in.mvp * glm::vec4(a.position, 1.0F);
    // A style whose fragment stage reads no varyings (raster/shader.hpp) leaves them 0, as a GLSL
    // linker drops them: the lit ones took a third of the flat style's vertex stage.
    if constexpr (!kReadsVaryings) {
      std::memset(varyings, 0, sizeof(V));
      return;
    }
    const V v = Vertex(a, in.uniforms);
    std::memcpy(varyings, &v, sizeof v);
  }
  // The vertex stage split (raster/shader.hpp), for per-corner vertices: gl_Position and the
  // shared varyings of the mesh's vertex p (the same operations as vertex()'s, on the same floats:
  // a corner's position and normal are its mesh vertex's), and corner i's own varyings, from its
  // own attributes alone (those are copies of them, sharedVaryings()).
  static constexpr int kSharedVaryings = sharedVaryings<V>();
  [[gnu::flatten]] void position(std::uint32_t p, glm::vec4& glPosition, float* varyings) const {
    const glsl::Attributes a = in.meshAttributes(p);
    glPosition = in.mvp * glm::vec4(a.position, 1.0F);
    const V v = Vertex(a, in.uniforms);
    std::memcpy(varyings, &v, kSharedVaryings * sizeof(float));
  }
  // The hatching styles' own varyings are copies of the corner's attributes (styles.glsl:
  // pencilVertex and tamVertex set st_k = hatch_k, tamVertex also weights = corner), and are
  // copied here as such. Through the vertex function, the attributes were built in memory part by
  // part and read back whole: failed store-to-load forwardings, 0.7 of the pencil frame's 2.4 ms
  // of planes. test_shading checks the copy against the vertex function (per-corner vertices).
  [[gnu::flatten]] void varyings(std::uint32_t i, float* varyings) const {
    if constexpr (std::is_same_v<V, glsl::Pencil> || std::is_same_v<V, glsl::Tam>) {
      constexpr std::size_t st = offsetof(V, st0) / sizeof(float);
      static_assert(offsetof(V, st2) == offsetof(V, st0) + 4 * sizeof(float) && sizeof(V) == (st + 6) * sizeof(float));
      std::memcpy(varyings + st, in.scene->hatch[i].data(), 6 * sizeof(float));
      if constexpr (std::is_same_v<V, glsl::Tam>) {
        constexpr std::size_t w = offsetof(glsl::Tam, weights) / sizeof(float);
        static_assert(w == kSharedVaryings && w + 3 == st);
        for (std::uint32_t k = 0; k < 3; ++k) varyings[w + k] = k == i % 3 ? 1.0F : 0.0F; // cornerAttributes
      } else {
        static_assert(st == kSharedVaryings);
      }
    } else {
      const V v = Vertex(in.cornerAttributes(i), in.uniforms);
      constexpr std::size_t shared = kSharedVaryings * sizeof(float);
      std::memcpy(varyings + kSharedVaryings, reinterpret_cast<const char*>(&v) + shared, sizeof v - shared);
    }
  }
  void prefetchVaryings(std::uint32_t i) const { in.prefetchCorner(i); }
  std::uint8_t fragment(const raster::FragmentQuad<kVaryings>& q, glm::vec4 (&out)[4]) const {
    auto lane = [](const float(&a)[kVaryings][4], int l) {
      float flat[kVaryings];
      for (int k = 0; k < kVaryings; ++k) flat[k] = a[k][l];
      V v;
      std::memcpy(&v, flat, sizeof v);
      return v;
    };
    for (int l = 0; l < 4; ++l) {
      const glsl::Fragment f{{q.fragCoordX[l], q.fragCoordY[l], q.fragDepth[l]}, q.primitiveId[l], q.frontFacing[l]};
      if constexpr (kDerivatives)
        out[l] = Fragment(lane(q.varying, l), lane(q.dVdx, l), lane(q.dVdy, l), in.uniforms, in.textures, f);
      else
        out[l] = Fragment(lane(q.varying, l), in.uniforms, in.textures, f);
    }
    return 0xF;
  }
};

#if defined(NPRT_BUILD_AVX2)
/// toUnorm8 (rasterize.hpp) on eight lanes: clamp to [0, 1] as std::clamp does (NaN stays NaN),
/// times 255, round to nearest even (cvtps2dq, as cvtss2si), clamp to [0, 255] (NaN -> 0).
inline __m256i unorm8(__m256 c) {
  const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0F);
  c = _mm256_blendv_ps(c, zero, _mm256_cmp_ps(c, zero, _CMP_LT_OQ));
  c = _mm256_blendv_ps(c, one, _mm256_cmp_ps(one, c, _CMP_LT_OQ));
  const __m256i r = _mm256_cvtps_epi32(_mm256_mul_ps(c, _mm256_set1_ps(255.0F)));
  return _mm256_min_epi32(_mm256_max_epi32(r, _mm256_setzero_si256()), _mm256_set1_epi32(255));
}

/// The style's shader with its vertex and fragment stages over eight lanes (style_math_wide.hpp):
/// W is the 8-lane twin of the varyings struct, laid out as the lanes' [varying][lane] floats,
/// WideVertex and Wide the style's functions over eight lanes.
template <class Base, class W, W (*WideVertex)(glsl8::Attributes, glsl8::Uniforms), auto Wide> struct WideStyleShader
    : Base {
  static constexpr int kLanes = 8;
  static_assert(sizeof(W) == sizeof(float) * 8 * Base::kVaryings, "the 8-lane varyings are [varying][lane]");
  glsl8::Uniforms uniforms;
  glsl8::Textures textures;

  explicit WideStyleShader(const Base& b)
      : Base(b), uniforms{b.in.uniforms.modelView, b.in.uniforms.normalMatrix, b.in.uniforms.lightEye,
                          b.in.uniforms.diffuse,   b.in.uniforms.tamScale,     b.in.uniforms.paperAbove},
        textures{{b.in.textures.hatch.texture, b.in.textures.hatch.sampler, b.in.textures.hatch.linear},
                 {b.in.textures.tam.texture, b.in.textures.tam.sampler, b.in.textures.tam.linear}} {}

  // The vertex stage eight vertices at a time (raster/shader.hpp, vertex8 and position8): vertex()
  // and position() lane by lane, the same attributes through the same operations (the wide vertex
  // function), so the same bits (test_shading_vertex compares the functions, test_shading the
  // images of the two paths). One at a time, a vertex took some 28 cycles, a branch per clip plane
  // among them.
  [[gnu::flatten]] void vertex8(std::uint32_t first, raster::VertexLanes<Base::kVaryings>& out) const {
    const StyleInputs& in = this->in;
    glsl8::Attributes a = attributes8(first, in.scene->positions, in.scene->normals);
    if (!in.scene->curvature.empty()) a.curvature = glsl8::Float(_mm256_loadu_ps(&in.scene->curvature[first]));
    if (!in.scene->hatch.empty()) {
      alignas(32) float h[6][8], corner[3][8];
      for (int l = 0; l < 8; ++l) {
        for (int k = 0; k < 6; ++k) h[k][l] = in.scene->hatch[first + l][k];
        for (std::uint32_t k = 0; k < 3; ++k) corner[k][l] = (first + l) % 3 == k ? 1.0F : 0.0F;
      }
      a.hatch0 = {lanes(h[0]), lanes(h[1])}, a.hatch1 = {lanes(h[2]), lanes(h[3])},
      a.hatch2 = {lanes(h[4]), lanes(h[5])};
      a.corner = {lanes(corner[0]), lanes(corner[1]), lanes(corner[2])};
    }
    clipPosition(a, out);
    if constexpr (!Base::kReadsVaryings) {
      std::memset(out.varying, 0, sizeof out.varying);
    } else {
      const W v = WideVertex(a, uniforms);
      std::memcpy(out.varying, &v, sizeof v);
    }
  }
  [[gnu::flatten]] void position8(std::uint32_t first, raster::VertexLanes<Base::kVaryings>& out) const {
    const glsl8::Attributes a = attributes8(first, this->in.scene->meshPositions, this->in.scene->meshNormals);
    clipPosition(a, out);
    const W v = WideVertex(a, uniforms);
    std::memcpy(out.varying, &v, Base::kSharedVaryings * 8 * sizeof(float));
  }
  static glsl8::Float lanes(const float (&f)[8]) { return glsl8::Float(_mm256_load_ps(f)); }
  /// Positions and normals of vertices first .. first + 7 (the others 0, as meshAttributes leaves them).
  static glsl8::Attributes attributes8(std::uint32_t first, const std::vector<glm::vec3>& positions,
                                       const std::vector<glm::vec3>& normals) {
    __m256 p[3], n[3];
    raster::detail::lanesOfVec3(&positions[first], p[0], p[1], p[2]);
    raster::detail::lanesOfVec3(&normals[first], n[0], n[1], n[2]);
    const glsl8::Float zero(0.0F);
    return {{glsl8::Float(p[0]), glsl8::Float(p[1]), glsl8::Float(p[2])},
            {glsl8::Float(n[0]), glsl8::Float(n[1]), glsl8::Float(n[2])},
            {zero, zero},
            {zero, zero},
            {zero, zero},
            zero,
            glsl8::Vec3(zero)};
  }
  /// gl_Position = mvp * vec4(position, 1), as vertex() computes it.
  void clipPosition(const glsl8::Attributes& a, raster::VertexLanes<Base::kVaryings>& out) const {
    const glsl8::Vec4 c = this->in.mvp * glsl8::Vec4(a.position, glsl8::Float(1.0F));
    _mm256_store_ps(out.position[0], c.x.v), _mm256_store_ps(out.position[1], c.y.v);
    _mm256_store_ps(out.position[2], c.z.v), _mm256_store_ps(out.position[3], c.w.v);
  }

  void fragment8(const raster::FragmentLanes<Base::kVaryings, 8>& q, raster::Rgba8 (&out)[8]) const {
    W v;
    std::memcpy(&v, q.varying, sizeof v);
    const __m128i facing = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(q.frontFacing));
    const glsl8::Fragment f{
        {glsl8::Float(_mm256_load_ps(q.fragCoordX)), glsl8::Float(_mm256_load_ps(q.fragCoordY)),
         glsl8::Float(_mm256_load_ps(q.fragDepth))},
        glsl8::UInt(_mm256_load_si256(reinterpret_cast<const __m256i*>(q.primitiveId))),
        {_mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_cvtepu8_epi32(facing), _mm256_setzero_si256()))}};
    glsl8::vec4 c;
    if constexpr (Base::kDerivatives) {
      W dx, dy;
      std::memcpy(&dx, q.dVdx, sizeof dx);
      std::memcpy(&dy, q.dVdy, sizeof dy);
      c = Wide(v, dx, dy, uniforms, textures, f);
    } else {
      c = Wide(v, uniforms, textures, f);
    }
    const __m256i rgba =
        _mm256_or_si256(_mm256_or_si256(unorm8(c.x.v), _mm256_slli_epi32(unorm8(c.y.v), 8)),
                        _mm256_or_si256(_mm256_slli_epi32(unorm8(c.z.v), 16), _mm256_slli_epi32(unorm8(c.w.v), 24)));
    static_assert(sizeof(out) == sizeof(rgba)); // r in the lowest byte: RGBA8 in memory order (little endian)
    std::memcpy(out, &rgba, sizeof out);
  }
};
#endif

/// Lines and the light's marker: model-space points in a constant colour.
struct ColourShader {
  static constexpr int kVaryings = 0;
  static constexpr bool kMayDiscard = false;
  static constexpr bool kNoSideEffects = true;
  const std::vector<glm::vec3>* points;
  glm::mat4 mvp;
  glm::vec4 colour;
  void vertex(std::uint32_t i, glm::vec4& glPosition, float*) const {
    glPosition = mvp * glm::vec4((*points)[i], 1.0F);
  }
  std::uint8_t fragment(const raster::FragmentQuad<0>&, glm::vec4 (&out)[4]) const {
    for (auto& o : out) o = colour;
    return 0xF;
  }
};

void drawSceneLines(raster::Framebuffer& fb, const Scene& s, const raster::DrawState& state) {
  if (s.linePoints.empty()) return;
  const ColourShader shader{&s.linePoints, s.camera.projection * s.camera.view, glm::vec4(s.lineColour, 1.0F)};
  raster::drawLineArrays(fb, state, shader, static_cast<std::uint32_t>(s.linePoints.size())); // 2 points a segment
}

void drawMarker(raster::Framebuffer& fb, const Scene& s, raster::DrawState state) {
  if (!s.marker) return;
  state.offsetFactor = state.offsetUnits = 0.0F;
  const ColourShader shader{&s.marker->positions, s.camera.projection * s.camera.view,
                            glm::vec4(s.marker->colour, 1.0F)};
  raster::drawTriangles(fb, state, shader, static_cast<std::uint32_t>(s.marker->positions.size()), s.marker->indices);
}

template <class Shader> void drawMesh(raster::Framebuffer& fb, const Scene& s, const raster::DrawState& state) {
  const Shader shader(typename Shader::Scalar{StyleInputs(s)});
  // A hatching style's vertices are per face corner, its indices 0 .. 3F - 1 (scene.hpp): a
  // glDrawArrays, whose vertices are shaded where they are used and never stored for the draw.
  // Each corner's position is its mesh vertex's: transformed once per mesh vertex.
  if (styleInfo(s.style).hatching() && !s.cornerVertex.empty())
    raster::drawTriangleArraysSharedPositions(fb, state, shader, s.cornerVertex,
                                              static_cast<std::uint32_t>(s.meshPositions.size()));
  else if (styleInfo(s.style).hatching())
    raster::drawTriangleArrays(fb, state, shader, static_cast<std::uint32_t>(s.positions.size()));
  else
    raster::drawTriangles(fb, state, shader, static_cast<std::uint32_t>(s.positions.size()), s.indices);
}

/// The shader of a style: with its 8-lane fragment stage in the AVX2 build.
#if defined(NPRT_BUILD_AVX2)
template <class V, V (*Vertex)(glsl::Attributes, glsl::Uniforms), auto Fragment, unsigned Flags, class W,
          W (*WideVertex)(glsl8::Attributes, glsl8::Uniforms), auto Wide>
struct ShaderFor : WideStyleShader<StyleShader<V, Vertex, Fragment, Flags>, W, WideVertex, Wide> {
  using Scalar = StyleShader<V, Vertex, Fragment, Flags>;
  explicit ShaderFor(const Scalar& s) : WideStyleShader<Scalar, W, WideVertex, Wide>(s) {}
};
#define NPRT_SHADER_FOR(varyings, vertex, fragment, flags)                                                             \
  ShaderFor<glsl::varyings, glsl::vertex##Vertex, glsl::fragment##Fragment, (flags), glsl8::varyings,                  \
            glsl8::vertex##Vertex, glsl8::fragment##Fragment>
#else
template <class V, V (*Vertex)(glsl::Attributes, glsl::Uniforms), auto Fragment, unsigned Flags> struct ShaderFor
    : StyleShader<V, Vertex, Fragment, Flags> {
  using Scalar = StyleShader<V, Vertex, Fragment, Flags>;
  explicit ShaderFor(const Scalar& s) : Scalar(s) {}
};
#define NPRT_SHADER_FOR(varyings, vertex, fragment, flags)                                                             \
  ShaderFor<glsl::varyings, glsl::vertex##Vertex, glsl::fragment##Fragment, (flags)>
#endif

} // namespace

/// This instruction set's renderCpu (render_cpu.cpp chooses; scene.hpp documents it).
void renderCpuIsa(const Scene& s, raster::Framebuffer& fb, raster::PixelTrace* trace, raster::DrawStats* stats,
                  raster::Framebuffer* const* moreSamples) {
  raster::DrawState mesh = s.state, lines = s.lineState;
  mesh.samples = lines.samples = s.samples;
  mesh.moreSamples = lines.moreSamples = moreSamples;
  lines.rectangularLines = s.samples > 1;
  mesh.trace = lines.trace = trace;
  mesh.stats = lines.stats = stats;
  const glm::vec4 bg = glm::clamp(s.background, 0.0F, 1.0F);
  const raster::ClearValues clear{
      {raster::toUnorm8(bg.r), raster::toUnorm8(bg.g), raster::toUnorm8(bg.b), raster::toUnorm8(bg.a)}};
  mesh.clear = &clear; // the mesh's draw clears each tile before rasterizing it
  switch (s.style) {
#define NPRT_STYLE_DRAW(e, name, varyings, vertex, fragment, flags)                                                    \
  case Style::e: drawMesh<NPRT_SHADER_FOR(varyings, vertex, fragment, flags)>(fb, s, mesh); break;
    NPRT_STYLES(NPRT_STYLE_DRAW)
#undef NPRT_STYLE_DRAW
  }
  drawSceneLines(fb, s, lines);
  mesh.clear = nullptr;
  drawMarker(fb, s, mesh);
}

} // namespace NPRT_ISA
} // namespace nprt::shading
