// The fragment-stage math of every style, written once (ARCHITECTURE.md, "One shader source, two
// backends"): the GL backend compiles this file as GLSL 4.50; the CPU backend includes it as C++
// over glm (src/style_math.hpp), where GLSL's names (vec3, normalize, dot, clamp) are glm's.
// Keep to the common subset: float literals with an F suffix, no in/out qualifiers, no swizzles
// on the left of an assignment.

// Debug styles.
vec4 normalsColour(vec3 n) {
  vec3 u = normalize(n);
  return vec4(u * 0.5F + vec3(0.5F), 1.0F);
}

vec4 depthColour(float z) { return vec4(z, z, z, 1.0F); }

// id + 1 in the 24 bits of RGB, so that black stays the background.
vec4 primitiveIdColour(uint id) {
  uint v = id + 1u;
  return vec4(float(v & 255u), float((v >> 8u) & 255u), float((v >> 16u) & 255u), 255.0F) / 255.0F;
}

// Three-tone shading (the report, §II.A): the diffuse term of the re-normalised interpolated
// normal and light vector; below 0.15 the shadow tone, above 0.95 the highlight.
const float kShadowBelow = 0.15F;
const float kHighlightAbove = 0.95F;

vec4 threeTone(vec3 n, vec3 l, vec3 diffuse) {
  float d = dot(normalize(n), normalize(l));
  float k = d < kShadowBelow ? 0.6F : (d > kHighlightAbove ? 1.2F : 1.0F);
  return vec4(clamp(k * diffuse, 0.0F, 1.0F), 1.0F);
}
