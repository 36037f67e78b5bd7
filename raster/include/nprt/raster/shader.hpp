#pragma once
// The programmable stages, as C++ templates (no virtual call per vertex or per fragment).
//
// A shader is a type S with
//   static constexpr int kVaryings;            // floats passed from vertex to fragment stage
//   static constexpr bool kMayDiscard;         // false lets the depth test run before shading
//   void vertex(std::uint32_t vertexId, glm::vec4& gl_Position, float* varyings) const;
//   std::uint8_t fragment(const FragmentQuad<kVaryings>& q, glm::vec4 (&gl_FragColor)[4]) const;
// fragment() shades a 2x2 quad at once, helper lanes included, and returns the mask of lanes it
// keeps (a cleared bit is GLSL's discard). Quads are how GL defines dFdx, dFdy and texture LOD
// (GL 4.6 §8.14.1, §15.2.3): lanes 0 (x, y), 1 (x + 1, y), 2 (x, y + 1), 3 (x + 1, y + 1) in window
// coordinates, x and y even. (Or, for a shader with kNoSideEffects, four visible pixels.)
//
// A shader with kNoSideEffects may also offer, for the visibility-buffer path, eight independent
// lanes at once with the colour already converted to RGBA8 (as toUnorm8 does):
//   static constexpr int kLanes = 8;
//   void fragment8(const FragmentLanes<kVaryings, 8>& q, Rgba8 (&out)[8]) const;
//
// A shader may split its vertex stage, for draws whose vertices share positions (a mesh split per
// face corner, draw.hpp's drawTriangleArraysSharedPositions): varyings [0, kSharedVaryings) are
// functions of the shared position's attributes alone, the same for every vertex that shares it,
// the others the vertex's own:
//   static constexpr int kSharedVaryings;
//   void position(std::uint32_t positionId, glm::vec4& gl_Position, float* varyings) const;
//                                    // gl_Position and varyings [0, kSharedVaryings) of a position
//   void varyings(std::uint32_t vertexId, float* varyings) const;
//                                    // the vertex's own varyings [kSharedVaryings, kVaryings)
// with vertex(i) giving the same bits as position(positionIndex[i]) and varyings(i) together.
//
// In the AVX2 build a shader may also run its vertex stage eight vertices at a time, with the bits
// of vertex() (and position()) on each (vertex.hpp has VertexLanes, [component][lane]):
//   void vertex8(std::uint32_t firstVertexId, VertexLanes<kVaryings>& out) const;
//                                    // vertices first .. first + 7: gl_Position, every varying
//   void position8(std::uint32_t firstPositionId, VertexLanes<kVaryings>& out) const;
//                                    // positions first .. first + 7: gl_Position, varyings
//                                    // [0, kSharedVaryings)
//
// A shader that reads screen derivatives of its varyings (GLSL's dFdxFine, dFdyFine: texture LOD
// from quad derivatives) declares `static constexpr bool kDerivatives = true`; then every lane's
// dVdx, dVdy hold, for the 2x2 quad (qx, qy) = (x & ~1, y & ~1) the pixel (x, y) belongs to,
//   dVdx = v(qx + 1, y) - v(qx, y),   dVdy = v(x, qy + 1) - v(x, qy)          (GL 4.6 §15.2.3)
// with v the primitive's perspective-correct varyings, helper pixels included; only for the
// varyings from `static constexpr int kDerivativesFrom` (if declared, else 0) on, the others'
// being left unset (a style puts the varyings it differentiates last). The visibility-
// buffer path interpolates the same primitive at the pixel's quad neighbours, by the same formula
// as the quad path's helper lanes, so the two paths give the same bits.

#include "nprt/raster/framebuffer.hpp"
#include "nprt/raster/isa.hpp"

#include <glm/vec4.hpp>

#include <concepts>
#include <cstdint>

namespace nprt::raster {
inline namespace NPRT_ISA {

template <int N, int L> struct FragmentLanes {
  alignas(32) float varying[N > 0 ? N : 1][L]; ///< perspective-correct varyings, [varying][lane]
  alignas(32) float fragCoordX[L];
  alignas(32) float fragCoordY[L];
  alignas(32) float fragDepth[L];           ///< window-space depth before the depth-buffer conversion
  alignas(32) std::uint32_t primitiveId[L]; ///< gl_PrimitiveID
  alignas(32) float dVdx[N > 0 ? N : 1][L]; ///< kDerivatives shaders only (above), [varying][lane]
  alignas(32) float dVdy[N > 0 ? N : 1][L];
  bool frontFacing[L];   ///< gl_FrontFacing
  std::uint8_t coverage; ///< lanes inside the primitive; the others are helper lanes
};
template <int N> using FragmentQuad = FragmentLanes<N, 4>;

/// The lanes a shader's visibility-buffer path takes at once: 8 with fragment8(), else 4.
template <class S> constexpr int shaderLanes() {
  if constexpr (requires { S::kLanes; })
    return S::kLanes;
  else
    return 4;
}

/// Whether S splits its vertex stage (above).
template <class S> constexpr bool splitsVertexStage() {
  return requires(const S& s, glm::vec4& p, float* v) {
    { S::kSharedVaryings } -> std::convertible_to<int>;
    s.position(0u, p, v);
    s.varyings(0u, v);
  };
}

/// Whether S reads dVdx, dVdy (above).
template <class S> constexpr bool shaderDerivatives() {
  if constexpr (requires { S::kDerivatives; })
    return S::kDerivatives;
  else
    return false;
}
/// The first varying S differentiates (above).
template <class S> constexpr int derivativesFrom() {
  if constexpr (requires { S::kDerivativesFrom; })
    return S::kDerivativesFrom;
  else
    return 0;
}

/// A shader may declare `static constexpr bool kNoSideEffects = true`: its fragment stage writes
/// nothing but its outputs (derivatives come from dVdx, dVdy), so a pixel's colour is the output of the last
/// fragment written there. The rasterizer may then resolve visibility first and run the fragment
/// stage once per visible pixel (a visibility buffer, rasterize.hpp) instead of on every fragment
/// that passes the depth test at the time; the quad's lanes are then four independent pixels,
/// possibly of different primitives. The image is the same bit for bit.
template <class S> constexpr bool shadesVisibleOnly() {
  if constexpr (requires { S::kNoSideEffects; })
    return S::kNoSideEffects && !S::kMayDiscard;
  else
    return false;
}

/// A shader of the visibility-buffer path may declare `static constexpr bool kReadsVaryings =
/// false`: its fragment stage reads none of its varyings (only the built-ins: gl_FragCoord,
/// gl_PrimitiveID, gl_FrontFacing), as a GLSL linker finds when it drops unused varyings. Its
/// primitives' varying planes are then never made and nothing is interpolated (visibility.hpp),
/// and its vertex stage may leave them 0 (the pixel trace then shows none).
template <class S> constexpr bool readsVaryings() {
  if constexpr (requires { S::kReadsVaryings; })
    return S::kReadsVaryings && S::kVaryings > 0;
  else
    return S::kVaryings > 0;
}

/// Coarse derivatives within a quad (GLSL dFdxCoarse, dFdyCoarse): the same value for all four lanes.
inline float dFdx(const float (&v)[4]) { return v[1] - v[0]; }
inline float dFdy(const float (&v)[4]) { return v[2] - v[0]; }

/// The fine derivatives of a whole quad's varyings (above): lanes 0 (x, y), 1 (x + 1, y),
/// 2 (x, y + 1), 3 (x + 1, y + 1).
template <int N> void quadDerivatives(FragmentQuad<N>& q, int from = 0) {
  for (int k = from; k < N; ++k) {
    const float* v = q.varying[k];
    q.dVdx[k][0] = q.dVdx[k][1] = v[1] - v[0];
    q.dVdx[k][2] = q.dVdx[k][3] = v[3] - v[2];
    q.dVdy[k][0] = q.dVdy[k][2] = v[2] - v[0];
    q.dVdy[k][1] = q.dVdy[k][3] = v[3] - v[1];
  }
}

} // namespace NPRT_ISA
} // namespace nprt::raster
