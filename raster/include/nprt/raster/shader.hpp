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

#include "nprt/raster/framebuffer.hpp"
#include "nprt/raster/isa.hpp"

#include <glm/vec4.hpp>

#include <cstdint>

namespace nprt::raster {
inline namespace NPRT_ISA {

template <int N, int L> struct FragmentLanes {
  alignas(32) float varying[N > 0 ? N : 1][L]; ///< perspective-correct varyings, [varying][lane]
  alignas(32) float fragCoordX[L];
  alignas(32) float fragCoordY[L];
  alignas(32) float fragDepth[L];           ///< window-space depth before the depth-buffer conversion
  alignas(32) std::uint32_t primitiveId[L]; ///< gl_PrimitiveID
  bool frontFacing[L];                      ///< gl_FrontFacing
  std::uint8_t coverage;                    ///< lanes inside the primitive; the others are helper lanes
};
template <int N> using FragmentQuad = FragmentLanes<N, 4>;

/// The lanes a shader's visibility-buffer path takes at once: 8 with fragment8(), else 4.
template <class S> constexpr int shaderLanes() {
  if constexpr (requires { S::kLanes; })
    return S::kLanes;
  else
    return 4;
}

/// A shader may declare `static constexpr bool kNoSideEffects = true`: its fragment stage writes
/// nothing but its outputs and reads no derivatives, so a pixel's colour is the output of the last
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

/// Coarse derivatives within a quad (GLSL dFdx, dFdy): the same value for all four lanes.
inline float dFdx(const float (&v)[4]) { return v[1] - v[0]; }
inline float dFdy(const float (&v)[4]) { return v[2] - v[0]; }

} // namespace NPRT_ISA
} // namespace nprt::raster
