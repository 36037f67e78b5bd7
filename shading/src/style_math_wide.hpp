#pragma once
// glsl/styles.glsl's vertex and fragment functions compiled as C++ over eight lanes (AVX2), for
// the CPU backend's SIMD path (render_cpu_avx2.cpp only). Each operation is the one glm performs,
// in the same order (glm 0.9.9: dot = (x x' + y y') + z z', normalize = v * (1 / sqrt(dot(v, v))),
// max(x, y) = x < y ? y : x, clamp = min(max(x, lo), hi), mix(x, y, a) = x (1 - a) + y a, the
// selecting mix(x, y, b) = b ? y : x, mat3 * v = m[0] x + m[1] y + m[2] z left to right,
// mat4 * v = (m[0] x + m[1] y) + (m[2] z + m[3] w)), every one correctly rounded IEEE
// arithmetic: each lane gets the bits the scalar build (style_math.hpp) gets. `float`, `uint` and `bool` in the GLSL
// source name the 8-lane types here (macros around the #include, nothing after them).

#include "nprt/raster/lanes.hpp"
#include "nprt/raster/sample_linear3d.hpp"
#include "nprt/raster/sample_linear_array.hpp"
#include "nprt/raster/texture.hpp"

#include <glm/glm.hpp>

#include <immintrin.h>

#include <cmath>
#include <cstdint>
#include <optional>

namespace nprt::shading::glsl8 {
namespace {

// The lanes themselves, with their arithmetic, comparisons and select (b ? y : x): raster's
// eight-lane types (lanes.hpp), which the pipeline's own steps use.
using Bool = raster::lanes8::Bool;
using Float = raster::lanes8::Float;
using UInt = raster::lanes8::UInt;

inline Float abs(Float a) { return Float(_mm256_andnot_ps(_mm256_set1_ps(-0.0F), a.v)); }
/// std::floor per lane (roundps toward -infinity: exact, as floor is).
inline Float floor(Float a) { return Float(_mm256_round_ps(a.v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC)); }
/// std::log2 lane by lane: libm's correctly rounded-or-nearly result is not a few SIMD
/// instructions, and the scalar build's bits are the contract.
inline Float log2(Float a) {
  alignas(32) float x[8];
  _mm256_store_ps(x, a.v);
  for (float& e : x) e = std::log2(e);
  return Float(_mm256_load_ps(x));
}
/// std::exp2 lane by lane, for the same reason (the pencil style takes it of whole numbers only,
/// where it is exact).
inline Float exp2(Float a) {
  alignas(32) float x[8];
  _mm256_store_ps(x, a.v);
  for (float& e : x) e = std::exp2(e);
  return Float(_mm256_load_ps(x));
}
struct Vec2 {
  Float x, y;
  Vec2() = default;
  Vec2(Float a, Float b) : x(a), y(b) {}
};

inline Vec2 operator*(Vec2 a, Float s) { return {a.x * s, a.y * s}; }
/// GLSL's vector != (and glm's): any component different, NaN unequal to everything.
inline Bool operator!=(Vec2 a, Vec2 b) {
  return {_mm256_or_ps(_mm256_cmp_ps(a.x.v, b.x.v, _CMP_NEQ_UQ), _mm256_cmp_ps(a.y.v, b.y.v, _CMP_NEQ_UQ))};
}
inline Float dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }

struct Vec4;

struct Vec3 {
  union {
    Float x, r;
  };
  union {
    Float y, g;
  };
  union {
    Float z, b;
  };
  Vec3() = default;
  explicit Vec3(Float s) : x(s), y(s), z(s) {} // vec3(0.5F)
  Vec3(Float a, Float b_, Float c) : x(a), y(b_), z(c) {}
  Vec3(Vec2 v, Float c) : x(v.x), y(v.y), z(c) {}
  Vec3(glm::vec3 u) : x(u.x), y(u.y), z(u.z) {} // NOLINT: a uniform broadcast
  explicit Vec3(const Vec4& v);                 // vec3(v): its x, y, z
};

struct Vec4 {
  union {
    Float x, r;
  };
  union {
    Float y, g;
  };
  union {
    Float z, b;
  };
  union {
    Float w, a;
  };
  Vec4() = default;
  explicit Vec4(Float s) : x(s), y(s), z(s), w(s) {}
  Vec4(Float s0, Float s1, Float s2, Float s3) : x(s0), y(s1), z(s2), w(s3) {}
  Vec4(Vec3 v, Float s) : x(v.x), y(v.y), z(v.z), w(s) {}
};
inline Vec3::Vec3(const Vec4& v) : x(v.x), y(v.y), z(v.z) {}

// Component-wise arithmetic, as glm's vector operators.
inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(Vec3 a, Vec3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
inline Vec3 operator*(Vec3 a, Float s) { return {a.x * s, a.y * s, a.z * s}; }
inline Vec3 operator*(Float s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline Vec3 operator*(Vec3 a, float s) { return a * Float(s); }
inline Vec3 operator*(float s, Vec3 a) { return Float(s) * a; }
inline Vec4 operator/(Vec4 a, Float s) { return {a.x / s, a.y / s, a.z / s, a.w / s}; }
/// glm's vec4 dot: (x x' + y y') + (z z' + w w').
inline Float dot(Vec4 a, Vec4 b) { return (a.x * b.x + a.y * b.y) + (a.z * b.z + a.w * b.w); }
inline Vec4 mix(Vec4 x, Vec4 y, Float a) {
  const Float na = Float(1.0F) - a;
  return {x.x * na + y.x * a, x.y * na + y.y * a, x.z * na + y.z * a, x.w * na + y.w * a};
}
inline Vec4 operator/(Vec4 a, float s) { return a / Float(s); }

inline Float sqrt(Float x) { return Float(_mm256_sqrt_ps(x.v)); }
inline Float inversesqrt(Float x) { return Float(1.0F) / sqrt(x); }
inline Float dot(Vec3 a, Vec3 b) {
  const Vec3 t = a * b;
  return t.x + t.y + t.z;
}
inline Vec3 normalize(Vec3 v) { return v * inversesqrt(dot(v, v)); }
inline Float max(Float x, Float y) { return select(x, y, x < y); }
inline Float min(Float x, Float y) { return select(x, y, y < x); }
inline Float clamp(Float x, Float lo, Float hi) { return min(max(x, lo), hi); }
inline Vec3 clamp(Vec3 v, Float lo, Float hi) { return {clamp(v.x, lo, hi), clamp(v.y, lo, hi), clamp(v.z, lo, hi)}; }
inline Float mix(Float x, Float y, Bool b) { return select(x, y, b); }
/// glm's scalar mix: x (1 - a) + y a.
inline Float mix(Float x, Float y, Float a) { return x * (Float(1.0F) - a) + y * a; }
inline Vec3 mix(Vec3 x, Vec3 y, Float a) {
  const Float na = Float(1.0F) - a;
  return {x.x * na + y.x * a, x.y * na + y.y * a, x.z * na + y.z * a};
}

/// A sampler3D uniform, as style_math.hpp's, over eight lanes: the specialised filter where it
/// applies, else sampleLevel lane by lane.
struct sampler3D {
  const raster::Texture* texture = nullptr;
  raster::Sampler sampler;
  std::optional<raster::LinearSampler3D> linear;
};

/// texture() without the specialised filter: sampleLevel lane by lane (out of line: rare, and
/// large).
[[gnu::noinline]] inline Vec4 textureByLane(const sampler3D& s, Vec3 str) {
  alignas(32) float x[8], y[8], z[8], c[4][8];
  _mm256_store_ps(x, str.x.v), _mm256_store_ps(y, str.y.v), _mm256_store_ps(z, str.z.v);
  for (int l = 0; l < 8; ++l) {
    const glm::vec4 t = raster::sampleLevel(*s.texture, s.sampler, 0, s.sampler.magFilter == raster::Filter::Linear,
                                            glm::vec3(x[l], y[l], z[l]));
    for (int k = 0; k < 4; ++k) c[k][l] = t[k];
  }
  return {Float(_mm256_load_ps(c[0])), Float(_mm256_load_ps(c[1])), Float(_mm256_load_ps(c[2])),
          Float(_mm256_load_ps(c[3]))};
}

/// Always inlined; the specialised filter is called (sample8, out of line: inlined three times it
/// made the pencil style's fragment stage too large to inline).
[[gnu::always_inline]] inline Vec4 texture(const sampler3D& s, Vec3 str) {
  if (!s.linear) return textureByLane(s, str);
  Float c[4];
  s.linear->sample8(str.x, str.y, str.z, c);
  return {c[0], c[1], c[2], c[3]};
}

/// A sampler2DArray uniform, as style_math.hpp's: the specialised filter where it applies, else
/// textureLod lane by lane.
struct sampler2DArray {
  const raster::Texture* texture = nullptr;
  raster::Sampler sampler;
  std::optional<raster::LinearSamplerArray> linear;
};

/// textureLod() without the specialised filter, lane by lane (out of line, as textureByLane).
[[gnu::noinline]] inline Vec4 textureLodByLane(const sampler2DArray& s, Vec3 str, Float lod) {
  alignas(32) float x[8], y[8], z[8], d[8], c[4][8];
  _mm256_store_ps(x, str.x.v), _mm256_store_ps(y, str.y.v), _mm256_store_ps(z, str.z.v), _mm256_store_ps(d, lod.v);
  for (int l = 0; l < 8; ++l) {
    const glm::vec4 t = raster::textureLod(*s.texture, s.sampler, glm::vec3(x[l], y[l], z[l]), d[l]);
    for (int k = 0; k < 4; ++k) c[k][l] = t[k];
  }
  return {Float(_mm256_load_ps(c[0])), Float(_mm256_load_ps(c[1])), Float(_mm256_load_ps(c[2])),
          Float(_mm256_load_ps(c[3]))};
}

/// Always inlined, as texture().
[[gnu::always_inline]] inline Vec4 textureLod(const sampler2DArray& s, Vec3 str, Float lod) {
  if (!s.linear) return textureLodByLane(s, str, lod);
  Float c[4];
  s.linear->sampleLod<raster::Lanes<8>>(str.x, str.y, str.z, lod, c);
  return {c[0], c[1], c[2], c[3]};
}

using vec2 = Vec2;
using vec3 = Vec3;
using vec4 = Vec4;
using mat3 = glm::mat3; // uniforms only: a matrix times eight lanes' vectors below
using mat4 = glm::mat4;

/// glm's mat3 * vec3 (type_mat3x3.inl): row r is m[0][r] x + m[1][r] y + m[2][r] z, left to right.
inline Vec3 operator*(const glm::mat3& m, Vec3 v) {
  return {Float(m[0][0]) * v.x + Float(m[1][0]) * v.y + Float(m[2][0]) * v.z,
          Float(m[0][1]) * v.x + Float(m[1][1]) * v.y + Float(m[2][1]) * v.z,
          Float(m[0][2]) * v.x + Float(m[1][2]) * v.y + Float(m[2][2]) * v.z};
}
/// Row r of glm's mat4 * vec4 (type_mat4x4.inl: the columns times the components, summed in pairs).
inline Float mat4Row(const glm::mat4& m, int r, const Vec4& v) {
  return (Float(m[0][r]) * v.x + Float(m[1][r]) * v.y) + (Float(m[2][r]) * v.z + Float(m[3][r]) * v.w);
}
inline Vec4 operator*(const glm::mat4& m, Vec4 v) {
  return {mat4Row(m, 0, v), mat4Row(m, 1, v), mat4Row(m, 2, v), mat4Row(m, 3, v)};
}

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#define float Float
#define uint UInt
#define bool Bool
#include "../glsl/styles.glsl"
#undef bool
#undef uint
#undef float
#pragma GCC diagnostic pop

} // namespace
} // namespace nprt::shading::glsl8
