#pragma once
// The styles, one line each. A style's math (its vertex and fragment functions and the varyings
// between them) is in glsl/styles.glsl, compiled by both backends; this table names it and says
// what the style needs of the scene. Adding a style = a vertex/fragment pair in styles.glsl (or a
// fragment function over an existing vertex stage) plus one line here.
//
//   X(Enum, command-line name, varyings struct, vertex function, fragment function, flags)
// The vertex function is `<vertex>Vertex(Attributes, Uniforms) -> <varyings>`, the fragment
// function `<fragment>Fragment(<varyings>, Uniforms, Textures, Fragment) -> vec4`.
// Flags: kNpr (white background, feature lines by default), kHatching (per-vertex curvature,
// hatch coordinates per face corner and the hatch texture: the report's pencil style), kCurvature
// (a per-vertex curvature, Attributes::curvature, and a legend beside the image).

#include <span>
#include <string_view>

#define NPRT_STYLES(X)                                                                                                 \
  X(Normals, "normals", Lit, lit, normals, 0)                                                                          \
  X(Depth, "depth", Lit, lit, depth, 0)                                                                                \
  X(PrimitiveId, "primid", Lit, lit, primitiveId, 0)                                                                   \
  X(Flat, "flat", Lit, lit, flat, 0)                                                                                   \
  X(ThreeTone, "three-tone", Lit, lit, threeTone, kNpr)                                                                \
  X(Pencil, "pencil", Pencil, pencil, pencil, kNpr | kHatching)                                                        \
  X(Gooch, "gooch", Lit, lit, gooch, kNpr)                                                                             \
  X(Curvature, "curvature", LitValue, litValue, curvature, kCurvature)

namespace nprt::shading {

inline constexpr unsigned kNpr = 1, kHatching = 2, kCurvature = 4;

#define NPRT_STYLE_ENUM(e, name, varyings, vertex, fragment, flags) e,
enum class Style { NPRT_STYLES(NPRT_STYLE_ENUM) };
#undef NPRT_STYLE_ENUM

struct StyleInfo {
  Style style;
  std::string_view name;     ///< on the command line
  std::string_view varyings; ///< the varyings struct in styles.glsl
  std::string_view vertex;   ///< <vertex>Vertex in styles.glsl
  std::string_view fragment; ///< <fragment>Fragment in styles.glsl
  unsigned flags;
  bool npr() const { return flags & kNpr; }
  bool hatching() const { return flags & kHatching; }
  bool curvature() const { return flags & kCurvature; }
  /// Reads a per-vertex curvature estimate (--estimator and its options).
  bool estimatesCurvature() const { return flags & (kHatching | kCurvature); }
};

/// Every style, in the table's order (the viewer's R key cycles through them in this order).
std::span<const StyleInfo> styles();
const StyleInfo& styleInfo(Style s);
std::string_view styleName(Style s);
/// Throws nprt::Error naming the styles on an unknown name.
Style parseStyle(std::string_view name);
/// "normals | depth | ...", for help texts and messages.
std::string styleList();

} // namespace nprt::shading
