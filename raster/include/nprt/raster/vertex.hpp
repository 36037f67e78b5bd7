#pragma once
// The vertex stage's fixed-function part for a group of vertices, written once over the lane type
// (lanes.hpp): the outcodes (clip.hpp, ClipPlanes::outcodes) and the projection (setup.hpp,
// project) of W clip-space positions, and the store of the W vertices into the stage's arrays,
// for a shader that shades eight vertices at once (shader.hpp, vertex8); one vertex at a time is
// width 1 of the same functions. test_raster_vertex checks both widths against the formulas.

#include "nprt/raster/clip.hpp"
#include "nprt/raster/isa.hpp"
#include "nprt/raster/lanes.hpp"
#include "nprt/raster/setup.hpp"

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cstdint>

#if defined(NPRT_BUILD_AVX2)
#include <immintrin.h>
#endif

namespace nprt::raster {
inline namespace NPRT_ISA {

/// What a shader's vertex8 makes of W vertices: gl_Position and the varyings, [component][lane].
template <int N, int W = 8> struct VertexLanes {
  alignas(32) float position[4][W];
  alignas(32) float varying[N > 0 ? N : 1][W];
};

namespace detail {

/// The vertex stage's outputs of W vertices first .. first + W - 1 into v, p, o (each indexed
/// from the first): gl_Position and varyings [0, K), the outcode, and the projection (written
/// where the outcode is not 0 too, and never read there: setup reads the projection of unclipped
/// primitives only). The vertices' floats (gl_Position, then the varyings) go in by rows
/// (lanes.hpp, storeRows): one store a vertex each, not one a float.
template <class L, int K, int N>
[[gnu::always_inline]] inline void storeVertices(const VertexLanes<N, L::kWidth>& in, const ClipPlanes& planes,
                                                 const Viewport& vp, ClipVertex<N>* v, ProjectedVertex* p,
                                                 std::uint32_t* o) {
  using F = typename L::Float;
  const F x = L::load(in.position[0]), y = L::load(in.position[1]);
  const F z = L::load(in.position[2]), w = L::load(in.position[3]);
  L::store(o, planes.template outcodes<L>(x, y, z, w));
  project<L>(x, y, z, w, vp, [&](int l) { return p + l; });
  static_assert(offsetof(ClipVertex<N>, varying) == sizeof(glm::vec4) && K <= N);
  F rows[4 + K];
  for (int j = 0; j < 4 + K; ++j) rows[j] = L::load(j < 4 ? in.position[j] : in.varying[j - 4]);
  L::storeRows(rows, [&](int l) { return reinterpret_cast<float*>(&v[l]); });
}

#if defined(NPRT_BUILD_AVX2)
/// Eight consecutive vec3 (p[0] .. p[7], 96 bytes) as x, y, z lanes: three loads, each lane's
/// component picked from them by a permutation and two blends.
[[gnu::always_inline]] inline void lanesOfVec3(const glm::vec3* p, __m256& x, __m256& y, __m256& z) {
  static_assert(sizeof(glm::vec3) == 12);
  const float* f = &p[0].x;
  const __m256 a = _mm256_loadu_ps(f), b = _mm256_loadu_ps(f + 8), c = _mm256_loadu_ps(f + 16);
  // a = x0 y0 z0 x1 y1 z1 x2 y2, b = z2 x3 y3 z3 x4 y4 z4 x5, c = y5 z5 x6 y6 z6 x7 y7 z7
  const __m256i ix = _mm256_setr_epi32(0, 3, 6, 1, 4, 7, 2, 5), iy = _mm256_setr_epi32(1, 4, 7, 2, 5, 0, 3, 6);
  const __m256i iz = _mm256_setr_epi32(2, 5, 0, 3, 6, 1, 4, 7);
  x = _mm256_blend_ps(_mm256_blend_ps(_mm256_permutevar8x32_ps(a, ix), _mm256_permutevar8x32_ps(b, ix), 0x38),
                      _mm256_permutevar8x32_ps(c, ix), 0xC0);
  y = _mm256_blend_ps(_mm256_blend_ps(_mm256_permutevar8x32_ps(a, iy), _mm256_permutevar8x32_ps(b, iy), 0x18),
                      _mm256_permutevar8x32_ps(c, iy), 0xE0);
  z = _mm256_blend_ps(_mm256_blend_ps(_mm256_permutevar8x32_ps(a, iz), _mm256_permutevar8x32_ps(b, iz), 0x1C),
                      _mm256_permutevar8x32_ps(c, iz), 0xE0);
}

#endif

} // namespace detail
} // namespace NPRT_ISA
} // namespace nprt::raster
