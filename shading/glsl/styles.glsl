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

// Pencil hatching (the report, §I.B.3 and §II.B.3): p = max(n . l, 0) picks the tone (the third
// texture coordinate), and the three coordinate sets, one per source vertex of the face, give
// three samples whose average is the colour. LINEAR filtering, REPEAT on s and t, CLAMP_TO_EDGE on
// p (set on the sampler).
vec4 pencil(sampler3D hatch, vec2 st0, vec2 st1, vec2 st2, vec3 n, vec3 l) {
  float p = max(dot(normalize(n), normalize(l)), 0.0F);
  float a = texture(hatch, vec3(st0, p)).r;
  float b = texture(hatch, vec3(st1, p)).r;
  float c = texture(hatch, vec3(st2, p)).r;
  float v = (a + b + c) / 3.0F;
  return vec4(v, v, v, 1.0F);
}
