// Every style's math, written once (ARCHITECTURE.md, "One shader source, two backends"): the GL
// backend compiles this file as GLSL 4.50; the CPU backend includes it as C++ over glm, one
// fragment at a time (src/style_math.hpp), and, for its SIMD path, over 8-lane types whose
// operations are glm's in the same order (src/style_math_wide.hpp), so both give the same bits.
// The table in include/nprt/shading/styles.hpp names each style's functions.
// Keep to the common subset:
//  - float literals with an F suffix; no in/out qualifiers; no swizzles on the left of '='
//  - no ?: on a value that varies per fragment: use mix(a, b, condition) (GLSL 4.50 §8.3)
//  - no dFdx or dFdy: a style that needs derivatives takes its varyings' (the kDerivatives flag
//    of styles.hpp), which the CPU rasterizer forms per quad and GLSL by a <vertex>Dx / <vertex>Dy
//    function under #ifdef NPRT_GLSL_FRAGMENT_STAGE (the GL backend's fragment shaders define it)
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
  vec3 corner;     // hatching styles: this corner's barycentric coordinates in its face (e_k)
};

struct Uniforms {
  mat4 modelView;
  mat3 normalMatrix; // transpose(inverse(mat3(modelView)))
  vec3 lightEye;     // GL_LIGHT0's position in eye space (a point light, w = 1)
  vec3 diffuse;      // the material's diffuse colour
  float tamScale;    // the tonal art map's texels per coordinate repeat, for its LOD (Scene::tamScale)
  float paperAbove;  // the tonal art map's tone curve: bare paper where n.l >= this (tamTone)
};

struct Textures {
  sampler3D hatch; // the report's hatch texture: LINEAR, REPEAT in s and t, CLAMP_TO_EDGE in p
  sampler2DArray tam; // the tonal art map: RGBA8, LINEAR_MIPMAP_LINEAR, REPEAT (tonal_art_map.hpp)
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

Lit litVertex(Attributes a, Uniforms u) {
  Lit o;
  o.normal = u.normalMatrix * a.normal;
  o.light = u.lightEye - vec3(u.modelView * vec4(a.position, 1.0F));
  return o;
}

// The normals style's vertex stage: the lit stage's eye-space normal, the one varying its
// fragment function reads (a GLSL linker drops a varying no fragment reads; the CPU backend
// interpolates every member of the struct, so the struct holds only what is read).
struct Normal {
  vec3 normal;
};

Normal normalVertex(Attributes a, Uniforms u) {
  Normal o;
  o.normal = litVertex(a, u).normal;
  return o;
}

// Debug styles: the unit normal as a colour; window depth as grey; the primitive id + 1 in the 24
// bits of RGB (black stays the background); the diffuse colour unlit.
vec4 normalsFragment(Normal v, Uniforms u, Textures t, Fragment f) {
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

vec4 pencilFragment(Pencil v, Uniforms u, Textures t, Fragment f) {
  float p = max(dot(normalize(v.normal), normalize(v.light)), 0.0F);
  float a = texture(t.hatch, vec3(v.st0, p)).r;
  float b = texture(t.hatch, vec3(v.st1, p)).r;
  float c = texture(t.hatch, vec3(v.st2, p)).r;
  float m = (a + b + c) / 3.0F;
  return vec4(m, m, m, 1.0F);
}

// Hatching with a tonal art map (Praun, Hoppe, Webb and Finkelstein 2001), the report's pencil
// style made to hold at any distance: the same three coordinate sets per face, but
//  - the tone is continuous: x = (1 - p) kTamTones, between the two bracketing tones of the map
//    (tone 0 is white paper, kTamTones the darkest), both in one layer of the 2D array (layer k
//    holds tones k and k + 1), so that the tone axis is never filtered into the wrong tone, and
//    the darker tone's strokes appear whole as the tone passes their thresholds rather than
//    fading in grey (threshold textures: Webb, Praun, Finkelstein and Hoppe 2002);
//  - the level of detail comes from the coordinates' screen derivatives (GL 4.6 eq. 8.4-8.6,
//    the exact rho), and the two levels are blended as LINEAR_MIPMAP_LINEAR does (eq. 8.18),
//    in this source, so no driver's own LOD shortcut enters;
//  - the three sets are blended with the fragment's barycentric weights (Praun 2001, section 4.2:
//    each vertex's set fades to zero on the opposite edge), so strokes continue across edges.
const float kTamTones = 6.0F;

struct Tam {
  vec3 normal;
  vec3 light;
  vec3 weights; // barycentric: corner k's set has weight 1 at corner k, 0 on the opposite edge
  vec2 st0;
  vec2 st1;
  vec2 st2;
};

Tam tamVertex(Attributes a, Uniforms u) {
  Lit lit = litVertex(a, u);
  Tam o;
  o.normal = lit.normal;
  o.light = lit.light;
  o.weights = a.corner;
  o.st0 = a.hatch0;
  o.st1 = a.hatch1;
  o.st2 = a.hatch2;
  return o;
}

#ifdef NPRT_GLSL_FRAGMENT_STAGE
Tam tamDx(Tam v) {
  return Tam(dFdxFine(v.normal), dFdxFine(v.light), dFdxFine(v.weights), dFdxFine(v.st0), dFdxFine(v.st1),
             dFdxFine(v.st2));
}
Tam tamDy(Tam v) {
  return Tam(dFdyFine(v.normal), dFdyFine(v.light), dFdyFine(v.weights), dFdyFine(v.st0), dFdyFine(v.st1),
             dFdyFine(v.st2));
}
#endif

// One coordinate set's texel: level of detail lambda = log2(rho) - kTamLodBias, rho the larger
// screen-space length of the texel-scaled derivatives (GL 4.6 eq. 8.5-8.6), clamped to [0, 16]
// (the texture's own maximum level clamps further); the levels floor(lambda) and
// floor(lambda) + 1 blended by frac(lambda). The bias: at GL's
// own lambda a level's texel spans 0.5-1 pixel along the axis of larger derivative (more across
// the other), so the map's 2.4-texel strokes are 1.2-2.4 px there and the level blended in
// twice that (a 3.9 px median width, measured by the hatching issue); half a level finer they
// are 0.85-1.7 px blended with 1.7-3.4 (the map's levels nest, so the finer level holds the same
// strokes: Praun et al. 2001). A whole level sharpens them further but they then alias in motion
// (bench/hatch_metrics.py's flicker at the far distance: 0.16 on the horse, 0.13 at half a level).
// Magnified (lambda < 0, a close view), the strokes would grow with the zoom: instead the finest
// level is drawn at 2^k and 2^(k+1) times the coordinates, k = floor(-lambda), blended by
// frac(-lambda), so the map's nested strokes keep their width on screen within an octave
// (infinite zoom: Benard, Bousseau and Thollot 2009); at most 2^8, where floats keep 15 bits of
// a repeat's fraction. Unmagnified the two samples are exactly the two levels above. The two
// octaves hold different strokes, each drawn at its blend weight where both show, so they blend
// over the middle kTamZoomBlend of the octave alone: blended over all of it, close views' strokes
// were grey and wide (stroke core 0.42, 90th percentile width 6.5 px on the horse,
// bench/hatch_metrics.py; what this costs is in docs/guides/hatching.md). The levels of a
// minified map hold the same strokes, so their blend keeps GL's whole level.
const float kTamLodBias = 0.5F;
const float kTamZoomBlend = 0.3F;
vec4 tamSample(sampler2DArray tam, vec2 st, vec2 dx, vec2 dy, float size, float layer) {
  vec2 ux = dx * size;
  vec2 uy = dy * size;
  float rho = sqrt(max(dot(ux, ux), dot(uy, uy))); // = max of the two lengths: sqrt is monotonic
  float lambda = clamp(log2(rho) - kTamLodBias, -8.0F, 16.0F);
  bool magnified = lambda < 0.0F;
  float zoom = max(-lambda, 0.0F);
  float k = floor(zoom);
  float d = floor(max(lambda, 0.0F));
  vec2 stA = st * exp2(k);
  vec2 stB = stA * mix(1.0F, 2.0F, magnified);
  float w = mix(max(lambda, 0.0F) - d, clamp((zoom - k - 0.5F) / kTamZoomBlend + 0.5F, 0.0F, 1.0F), magnified);
  // A level whose weight is 0 is not fetched: mix(x, y, a) = x (1 - a) + y a gives the other
  // sample's bits exactly whether the unused one is fetched or zero (and so does x + a (y - x)).
  vec4 a = vec4(0.0F);
  vec4 b = vec4(0.0F);
  if (w < 1.0F) a = textureLod(tam, vec3(stA, layer), d);
  if (w > 0.0F) b = textureLod(tam, vec3(stB, layer), mix(d + 1.0F, 0.0F, magnified));
  return mix(a, b, w);
}

// A texel's tone at f in [0, 1] of the way from its layer's lighter tone (R) to its darker (G):
// a stroke of the darker tone appears as f passes its threshold B (tonal_art_map.hpp), over a
// ramp kTamThresholdWidth wide, the thresholds mapped into [w / 2, 1 - w / 2] so every ramp ends
// within the layer (f = 0 is the lighter tone, f = 1 the darker, exactly); where A = 0 (the
// levels without strokes of their own, and blended towards them) the two tones blend linearly.
// A quarter of a tone: a stroke's ramp spans 0.03 of n.l at the default tone curve, narrow enough
// that strokes come whole, wide enough that their ends do not alias where the tone turns slowly.
const float kTamThresholdWidth = 0.25F;
float tamTexel(vec4 c, float f) {
  float t = mix(0.5F * kTamThresholdWidth, 1.0F - 0.5F * kTamThresholdWidth, c.z);
  float ramp = clamp((f - t) / kTamThresholdWidth + 0.5F, 0.0F, 1.0F);
  return mix(c.x, c.y, mix(f, ramp, c.w));
}

// The tone curve, as an illustrator hatches (Hertzmann and Zorin 2000: highlights white,
// midtones single hatching, shadows cross-hatching): bare paper where p >= paperAbove, then
// linear in p down to the darkest tone at p = 0; tones 1-3 (single hatching) take p from
// paperAbove to paperAbove / 2, tones 4-6 (cross-hatching) the rest. paperAbove = 1 is the map's
// plain ramp, x = (1 - p) kTamTones.
float tamTone(float p, float paperAbove) {
  return clamp((paperAbove - p) / paperAbove, 0.0F, 1.0F) * kTamTones;
}

vec4 tamFragment(Tam v, Tam dx, Tam dy, Uniforms u, Textures t, Fragment f) {
  float p = max(dot(normalize(v.normal), normalize(v.light)), 0.0F);
  float x = tamTone(p, u.paperAbove);
  // Bare paper (x = 0) is tone 0, white at every level (tonal_art_map.hpp): nothing to fetch.
  // The body computes every lane of a group when any needs it (style_math_wide.hpp), so `hatched`
  // and `split` select per lane.
  bool hatched = x > 0.0F;
  float m = 1.0F;
  if (hatched) {
    float layer = min(floor(x), kTamTones - 1.0F);
    float between = x - layer; // 0 .. 1 from the layer's lighter tone to its darker
    float h = tamTexel(tamSample(t.tam, v.st0, dx.st0, dy.st0, u.tamScale, layer), between);
    // Where the face has one chart (hatch.cpp gives its three sets the same values, so they
    // interpolate to the same bits) the blend would draw the same strokes three times: one sample.
    bool split = v.st0 != v.st1 || v.st1 != v.st2;
    if (split) {
      float b = tamTexel(tamSample(t.tam, v.st1, dx.st1, dy.st1, u.tamScale, layer), between);
      float c = tamTexel(tamSample(t.tam, v.st2, dx.st2, dy.st2, u.tamScale, layer), between);
      h = mix(h, v.weights.x * h + v.weights.y * b + v.weights.z * c, split);
    }
    m = mix(m, h, hatched);
  }
  return vec4(m, m, m, 1.0F);
}

// The diffuse term max(n . l, 0) as grey: what the pencil styles' tone is made from (a debug
// style; the hatching metrics compare hatching with it).
vec4 diffuseFragment(Lit v, Uniforms u, Textures t, Fragment f) {
  float p = max(dot(normalize(v.normal), normalize(v.light)), 0.0F);
  return vec4(p, p, p, 1.0F);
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

LitValue litValueVertex(Attributes a, Uniforms u) {
  Lit lit = litVertex(a, u);
  LitValue o;
  o.normal = lit.normal;
  o.light = lit.light;
  o.value = a.curvature;
  return o;
}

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
