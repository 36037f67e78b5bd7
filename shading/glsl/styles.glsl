// Every style's math, written once (ARCHITECTURE.md, "One shader source, two backends"): the GL
// backend compiles this file as GLSL 4.50; the CPU backend includes it as C++ over glm, one
// fragment at a time (src/style_math.hpp), and, for its SIMD path, over 8-lane types whose
// operations are glm's in the same order (src/style_math_wide.hpp), so both give the same bits.
// The table in include/nprt/shading/styles.hpp names each style's functions.
// Keep to the common subset:
//  - float literals with an F suffix; no in/out qualifiers; no swizzles on the left of '='
//  - no ?: on a value that varies per fragment: use mix(a, b, condition) (GLSL 4.50 §8.3)
//  - vertex functions inside #ifndef NPRT_FRAGMENT_ONLY (the 8-lane build has fragments only)
// A vertex function maps Attributes and Uniforms to the style's varyings; gl_Position is always
// mvp * vec4(position, 1.0), done by the backends. A fragment function maps the interpolated
// varyings (plus Uniforms, Textures and the fragment's built-ins) to gl_FragColor.

struct Attributes {
  vec3 position; // model space (the unit-sphere-normalised mesh)
  vec3 normal;   // unit vertex normal
  vec2 hatch0;   // the hatch coordinate sets at this corner (hatching styles; else 0)
  vec2 hatch1;
  vec2 hatch2;
  float curvature; // the curvature style's value over its colour map's range (else 0)
};

struct Uniforms {
  mat4 modelView;
  mat3 normalMatrix; // transpose(inverse(mat3(modelView)))
  vec3 lightEye;     // GL_LIGHT0's position in eye space (a point light, w = 1)
  vec3 diffuse;      // the material's diffuse colour
};

struct Textures {
  sampler3D hatch; // the report's hatch texture: LINEAR, REPEAT in s and t, CLAMP_TO_EDGE in p
};

struct Fragment {
  vec3 coord;        // gl_FragCoord.xyz: window position of the pixel centre, depth in [0, 1]
  uint primitiveId;  // gl_PrimitiveID
  bool frontFacing;  // gl_FrontFacing
};

// The lit vertex stage (the report's, §II.A): the normal by the normal matrix, and the vector
// from the vertex to the light, both in eye space.
struct Lit {
  vec3 normal;
  vec3 light;
};

#ifndef NPRT_FRAGMENT_ONLY
Lit litVertex(Attributes a, Uniforms u) {
  Lit o;
  o.normal = u.normalMatrix * a.normal;
  o.light = u.lightEye - vec3(u.modelView * vec4(a.position, 1.0F));
  return o;
}
#endif

// Debug styles: the unit normal as a colour; window depth as grey; the primitive id + 1 in the 24
// bits of RGB (black stays the background); the diffuse colour unlit.
vec4 normalsFragment(Lit v, Uniforms u, Textures t, Fragment f) {
  vec3 n = normalize(v.normal);
  return vec4(n * 0.5F + vec3(0.5F), 1.0F);
}

vec4 depthFragment(Lit v, Uniforms u, Textures t, Fragment f) {
  return vec4(f.coord.z, f.coord.z, f.coord.z, 1.0F);
}

vec4 primitiveIdColour(uint id) {
  uint c = id + 1u;
  return vec4(float(c & 255u), float((c >> 8u) & 255u), float((c >> 16u) & 255u), 255.0F) / 255.0F;
}

vec4 primitiveIdFragment(Lit v, Uniforms u, Textures t, Fragment f) {
  return primitiveIdColour(f.primitiveId);
}

vec4 flatFragment(Lit v, Uniforms u, Textures t, Fragment f) {
  return vec4(u.diffuse, 1.0F);
}

// Three-tone shading (the report, §II.A): the diffuse term of the re-normalised interpolated
// normal and light vector; below 0.15 the shadow tone (0.6 x diffuse), above 0.95 the highlight
// (1.2 x), else the diffuse colour.
const float kShadowBelow = 0.15F;
const float kHighlightAbove = 0.95F;

vec4 threeToneFragment(Lit v, Uniforms u, Textures t, Fragment f) {
  float d = dot(normalize(v.normal), normalize(v.light));
  float k = mix(mix(1.0F, 1.2F, d > kHighlightAbove), 0.6F, d < kShadowBelow);
  return vec4(clamp(k * u.diffuse, 0.0F, 1.0F), 1.0F);
}

// Pencil hatching (the report, §I.B.3 and §II.B.3): the lit varyings and the face's three hatch
// coordinate sets at this corner; p = max(n . l, 0) picks the tone (the third texture coordinate),
// and the three sets give three samples whose average is the colour.
struct Pencil {
  vec3 normal;
  vec3 light;
  vec2 st0;
  vec2 st1;
  vec2 st2;
};

#ifndef NPRT_FRAGMENT_ONLY
Pencil pencilVertex(Attributes a, Uniforms u) {
  Lit lit = litVertex(a, u);
  Pencil o;
  o.normal = lit.normal;
  o.light = lit.light;
  o.st0 = a.hatch0;
  o.st1 = a.hatch1;
  o.st2 = a.hatch2;
  return o;
}
#endif

vec4 pencilFragment(Pencil v, Uniforms u, Textures t, Fragment f) {
  float p = max(dot(normalize(v.normal), normalize(v.light)), 0.0F);
  float a = texture(t.hatch, vec3(v.st0, p)).r;
  float b = texture(t.hatch, vec3(v.st1, p)).r;
  float c = texture(t.hatch, vec3(v.st2, p)).r;
  float m = (a + b + c) / 3.0F;
  return vec4(m, m, m, 1.0F);
}

// Cool-to-warm shading (Gooch, Gooch, Shirley and Cohen 1998, eq. 2): k_cool = k_blue + alpha k_d,
// k_warm = k_yellow + beta k_d, blended by (1 + n . l) / 2 (warm facing the light), with the
// paper's b = y = 0.4, alpha = 0.2, beta = 0.6.
vec4 goochFragment(Lit v, Uniforms u, Textures t, Fragment f) {
  vec3 cool = vec3(0.0F, 0.0F, 0.4F) + 0.2F * u.diffuse;
  vec3 warm = vec3(0.4F, 0.4F, 0.0F) + 0.6F * u.diffuse;
  float w = (1.0F + dot(normalize(v.normal), normalize(v.light))) * 0.5F;
  return vec4(clamp(mix(cool, warm, w), 0.0F, 1.0F), 1.0F);
}

// Curvature (the curvature style): a principal, mean or Gaussian curvature per vertex, divided by
// the colour map's range on the CPU (scene.cpp), interpolated, and shown through Moreland's
// cool-to-warm diverging map ("Diverging Color Maps for Scientific Visualization", 2009: blue
// below 0, grey at 0, red above; nine of his table's entries, linear between them), lit by
// 0.7 + 0.3 max(n . l, 0) so that the shape still reads.
struct LitValue {
  vec3 normal;
  vec3 light;
  float value;
};

#ifndef NPRT_FRAGMENT_ONLY
LitValue litValueVertex(Attributes a, Uniforms u) {
  Lit lit = litVertex(a, u);
  LitValue o;
  o.normal = lit.normal;
  o.light = lit.light;
  o.value = a.curvature;
  return o;
}
#endif

// x in [-1, 1] (clamped) to the map's colour: each mix moves on to the next entry as x passes it.
vec3 divergingColour(float x) {
  float t = (clamp(x, -1.0F, 1.0F) + 1.0F) * 4.0F; // 0 .. 8: the eight intervals
  vec3 c = vec3(59.0F, 76.0F, 192.0F);
  c = mix(c, vec3(98.0F, 130.0F, 234.0F), clamp(t, 0.0F, 1.0F));
  c = mix(c, vec3(141.0F, 176.0F, 254.0F), clamp(t - 1.0F, 0.0F, 1.0F));
  c = mix(c, vec3(184.0F, 208.0F, 249.0F), clamp(t - 2.0F, 0.0F, 1.0F));
  c = mix(c, vec3(221.0F, 221.0F, 221.0F), clamp(t - 3.0F, 0.0F, 1.0F));
  c = mix(c, vec3(245.0F, 196.0F, 173.0F), clamp(t - 4.0F, 0.0F, 1.0F));
  c = mix(c, vec3(244.0F, 154.0F, 123.0F), clamp(t - 5.0F, 0.0F, 1.0F));
  c = mix(c, vec3(222.0F, 96.0F, 77.0F), clamp(t - 6.0F, 0.0F, 1.0F));
  c = mix(c, vec3(180.0F, 4.0F, 38.0F), clamp(t - 7.0F, 0.0F, 1.0F));
  return c * (1.0F / 255.0F);
}

vec4 curvatureFragment(LitValue v, Uniforms u, Textures t, Fragment f) {
  float light = 0.7F + 0.3F * max(dot(normalize(v.normal), normalize(v.light)), 0.0F);
  return vec4(clamp(divergingColour(v.value) * light, 0.0F, 1.0F), 1.0F);
}
