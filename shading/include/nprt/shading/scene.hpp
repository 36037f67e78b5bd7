#pragma once
// A Scene is everything both backends need to render one image: mesh buffers (already normalised
// to the unit sphere), camera, style and its parameters, fixed-function state. Both backends take
// the same Scene, so the cross-check compares like with like.

#include "nprt/preprocess/curvature.hpp"
#include "nprt/preprocess/feature_edges.hpp"
#include "nprt/preprocess/lines.hpp"
#include "nprt/preprocess/mesh.hpp"
#include "nprt/raster/framebuffer.hpp"
#include "nprt/raster/state.hpp"
#include "nprt/raster/stats.hpp"
#include "nprt/raster/texture.hpp"
#include "nprt/shading/camera.hpp"
#include "nprt/shading/styles.hpp"

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <array>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace nprt::preprocess {
struct Mesh;
}

namespace nprt::shading {

/// What the curvature style shows (styles.glsl, curvatureFragment).
enum class CurvatureQuantity { K1, K2, Mean, Gaussian };
std::string_view curvatureQuantityName(CurvatureQuantity q); ///< "k1", "k2", "mean", "gaussian"
std::span<const std::string_view> curvatureQuantityNames();  ///< all four, in the enum's order
/// Throws nprt::Error naming the quantities on an unknown name.
CurvatureQuantity parseCurvatureQuantity(std::string_view name);

/// The curvature style's colour map at x in [-1, 1] (clamped), unlit: styles.glsl's
/// divergingColour compiled as C++, for legends.
glm::vec3 divergingColour(float x);

/// How the pencil style hatches: the report's method exactly (its 3D texture of random lines, the
/// three coordinate sets averaged), or a tonal art map (tonal_art_map.hpp, styles.glsl's
/// tamFragment: mipmapped, tone-continuous, the sets blended by barycentric weights and offset).
enum class Hatching { Report, Tam };
/// Principal directions for the strokes: as estimated, or smoothed as a line field
/// (preprocess/direction_field.hpp); Auto is raw for the report's method, smooth for the TAM.
enum class Directions { Auto, Raw, Smooth, Global };
std::string_view hatchingName(Hatching h); ///< "report", "tam"
Hatching parseHatching(std::string_view name);
std::string_view directionsName(Directions d); ///< "auto", "raw", "smooth", "global"
Directions parseDirections(std::string_view name);

struct SceneOptions {
  int width = 800, height = 600;
  /// Rendered at N x N samples a pixel (N x the width and height, lines N x as wide, the tonal
  /// art map's level of detail the final image's) and resolved by resolveSupersample: 1 .. 4.
  int supersample = 1;
  /// Multisampling (GL 4.6 §14.3.1): 1, or 4 samples a pixel at raster::kSamplePositions4,
  /// coverage and depth per sample, each fragment shaded once at its pixel's centre, resolved by
  /// resolveMultisample (supersample.hpp).
  int samples = 1;
  CameraParams camera;
  /// When set, the camera is this free pose (the viewer's; `render --pose`) rather than the orbit
  /// camera of `camera` (whose up axis and field of view still apply).
  std::optional<Pose> pose;
  /// The model turned about its centre before anything else (--rotate RX,RY,RZ, degrees): about
  /// x by RX, then about y by RY, then about z by RZ, the mesh's own fixed axes (R = Rz Ry Rx).
  glm::vec3 rotateDeg{0.0F};
  /// The clear colour, RGBA in [0, 1] (--background none | #RRGGBB); unset: the style's own (white
  /// paper for the NPR and curvature styles, transparent black for the debug styles).
  std::optional<glm::vec4> background;
  Style style = Style::Normals;
  raster::CullMode cull = raster::CullMode::None;
  glm::vec3 diffuse{0.85F, 0.55F, 0.25F}; ///< material colour (a warm diffuse, as in the report)
  /// Light direction in eye space as azimuth, elevation (degrees) from the view direction.
  float lightAzimuthDeg = -30.0F, lightElevationDeg = 30.0F;
  // Lines drawn over the style: which types (preprocess/lines.hpp), their thresholds (the crease
  // angle among them), how wide, what colour.
  preprocess::LineTypeSet lines;
  preprocess::LineThresholds lineThresholds;
  float lineWidth = 2.0F;
  /// 0: lines lineWidth pixels wide at any distance. Else the width is lineWidth times
  /// (lineWidthScale / camera distance), at most lineWidth and at least 1 pixel (a far object is
  /// not drowned by its outlines); the orbit camera's default distance makes 3.66 the natural value.
  float lineWidthScale = 0.0F;
  glm::vec3 lineColour{0.0F};
  // Pencil: texture repeats per unit length of the normalised model (0: 1 for the report's
  // method, as the report; 3 for the tonal art map: level 0 at about one texel a pixel in the
  // close view, level 1-2 at the default distance, where its strokes are then ~2.4 pixels wide),
  // and the hatch texture.
  float hatchScale = 0.0F;
  std::string estimator = "taubin1995"; ///< principal directions for the strokes (the report: Taubin)
  /// Its normals, rings and degree: area normals by default, the report's (and Taubin's) choice;
  /// the other estimators want Max 1999 (preprocess::defaultNormalWeighting).
  preprocess::EstimatorOptions estimatorOptions{preprocess::NormalWeighting::Area};
  std::uint64_t seed = 1;
  int hatchSize = 512, hatchLayers = 6;
  Hatching hatching = Hatching::Tam;
  Directions directions = Directions::Auto;
  int tamSize = 256; ///< the tonal art map's finest level (TamParams::size)
  /// The tonal art map's tone curve (styles.glsl tamTone): bare paper where n.l >= this, single
  /// hatching down to half of it, cross-hatching below; 1 is the plain ramp x = (1 - n.l) 6.
  float paperAbove = 0.75F;
  /// The tonal art map's graphite (TamParams): the pencil's grade (2B), the paper's tooth in
  /// texels of the map's finest level, and its depth.
  int pencilGrade = 9;
  float paperTooth = 4.0F, paperDepth = 0.5F;
  // Curvature style: which quantity (of `estimator`), and the value at either end of the colour
  // map, in the mesh's own units; 0: the 95th percentile of |value| over the valid vertices.
  CurvatureQuantity curvature = CurvatureQuantity::Mean;
  float curvatureRange = 0.0F;
};

/// The program of the table (styles.hpp) the options draw: Style::PencilTam for the pencil style
/// with Hatching::Tam (or asked for by that entry), else the style itself.
Style programStyle(const SceneOptions& options);

/// The lines' width in pixels for a camera: `width`, or with a scale D > 0, width x D / the
/// eye's distance from the model's centre, clamped to [min(1, width), width]
/// (SceneOptions::lineWidthScale).
float lineWidthAt(float width, float scale, const Camera& camera);

/// SceneOptions::rotateDeg's matrix, Rz Ry Rx.
glm::mat3 modelRotation(const glm::vec3& degrees);

/// The silhouette, boundary and crease edges: the report's lines, and `--lines auto` for the NPR styles.
preprocess::LineTypeSet featureEdgeLines();

/// A small sphere where the light is (the viewer shows one, as the report's `lights` and `sphere`
/// modules do): model-space triangles drawn by both backends after the lines, depth-tested, in one
/// flat colour.
struct Marker {
  std::vector<glm::vec3> positions;
  std::vector<std::uint32_t> indices;
  glm::vec3 colour{1.0F, 0.85F, 0.2F};
};

struct Scene {
  int width = 0, height = 0;          ///< the framebuffer's: SceneOptions' times supersample
  int supersample = 1;                ///< SceneOptions::supersample
  int samples = 1;                    ///< SceneOptions::samples
  std::vector<glm::vec3> positions;   ///< #V, model space = the unit-sphere-normalised mesh
  std::vector<glm::vec3> normals;     ///< #V unit vertex normals (area-weighted)
  std::vector<std::uint32_t> indices; ///< 3 #F
  Camera camera;
  Style style = Style::Normals;
  raster::DrawState state;
  glm::vec4 background{0.0F};
  glm::vec3 diffuse{1.0F};
  glm::vec3 lightEye{0.0F, 0.0F, 1.0F}; ///< GL_LIGHT0's position in eye space (a point light, w = 1)

  // Pencil: the vertices are per face corner (3 per face, indices 0 .. 3F - 1, so primitive ids
  // are still face indices), each with the face's three hatch coordinate sets at that corner.
  std::vector<std::array<float, 6>> hatch; ///< #V (s0, t0, s1, t1, s2, t2)
  /// The mesh's own vertices' positions and normals and each corner's vertex (3 #F): positions[i]
  /// is meshPositions[cornerVertex[i]], the same floats, and likewise the normals, so the CPU
  /// backend runs the vertex stage's shared part once per mesh vertex.
  std::vector<glm::vec3> meshPositions, meshNormals;
  std::vector<std::uint32_t> cornerVertex;
  std::shared_ptr<const raster::Texture> hatchTexture;
  raster::Sampler hatchSampler;
  // Tonal art map hatching (Style::PencilTam): the map, LINEAR_MIPMAP_LINEAR and REPEAT.
  std::shared_ptr<const raster::Texture> tamTexture;
  /// styles.glsl's u.tamScale: the map's texels per repeat of the hatch coordinates as its level
  /// of detail counts them, its finest level's size times supersample (so the level chosen is the
  /// final image's, and strokes keep their width in it); 0 without a map.
  float tamScale() const;
  raster::Sampler tamSampler;
  float paperAbove = 0.75F; ///< its tone curve (SceneOptions::paperAbove)

  // Curvature style: per vertex, the quantity over `curvatureRange` (-1 and 1 are the colour map's
  // ends; 0 where the estimate is invalid); the range is in the mesh's own units (1/length, or
  // 1/length^2 for the Gaussian curvature), for the legend.
  std::vector<float> curvature;
  CurvatureQuantity curvatureQuantity = CurvatureQuantity::Mean;
  float curvatureRange = 0.0F;

  // Lines, drawn after the mesh: 2 model-space points per segment. Visibility by the depth buffer:
  // the mesh is drawn with polygon offset (1.5 x line width, 1) and the lines with LEQUAL, no depth writes (as
  // rtsc does); reference/line_visibility.hpp offers Embree ray casts instead.
  std::vector<glm::vec3> linePoints;
  /// What the lines are found on (the normalised mesh, found once); null when the scene has none.
  /// updateLines() extracts them for scene.camera into lineSegments (types and chaining keys) and
  /// linePoints (what both backends draw).
  std::shared_ptr<const preprocess::LineMesh> lineSource;
  preprocess::LineSegments lineSegments;
  raster::DrawState lineState;
  glm::vec3 lineColour{0.0F};
  /// SceneOptions' lineWidth and lineWidthScale: updateLines sets lineState.lineWidth (and the
  /// mesh's polygon offset) for each new eye from them (lineWidthAt).
  float lineWidth = 2.0F, lineWidthScale = 0.0F;

  std::optional<Marker> marker; ///< drawn last when set
};

/// Every number of `options` finite and in the range the command line documents, and the camera
/// it makes finite: the one check that the CLI, the viewer, the sidecar and Python all pass
/// through (makeScene calls it). Throws nprt::UsageError naming the option and the value.
void checkSceneOptions(const SceneOptions& options);

/// `--view auto` (options.camera.autoView) resolved: the elevation kAutoViewElevation, and of the
/// azimuths 0, 15, ..., 345 degrees the one whose view of the mesh covers the most pixels (a
/// depth-only render at a small size, the options' aspect, occlusion included; the first of
/// equals), the view that shows most of the model (the view study, docs/view-study.md). Options
/// without autoView, or with a pose, are left as they are; the flag is cleared.
inline constexpr float kAutoViewElevation = 10.0F;
void chooseView(const preprocess::Mesh& mesh, SceneOptions& options);

/// The scene of a mesh; checkSceneOptions first (and chooseView on a copy of `options`).
Scene makeScene(const preprocess::Mesh& mesh, const SceneOptions& options);

/// GL_LIGHT0's eye-space position for a light at azimuth, elevation (degrees) from the view
/// direction (SceneOptions::lightAzimuthDeg): makeScene's, and the viewer's as the light is dragged.
glm::vec3 lightEyeFrom(float azimuthDeg, float elevationDeg);

/// The line segments for the scene's eye (silhouettes, contours and suggestive contours change
/// with it; boundaries, creases, ridges and valleys do not), and the lines' width for it: what a
/// new view costs besides the render itself. Ray-cast line visibility
/// (reference/line_visibility.hpp), if wanted, is applied after this.
void updateLines(Scene& scene);
/// A new camera (a new view of the same scene): sets it and updates the lines.
void setCamera(Scene& scene, const Camera& camera);

/// The primid style's colour of a primitive id, as unorm8 (the id + 1 in RGB).
raster::Rgba8 primitiveIdRgba8(std::uint32_t id);

/// Which renderer draws a scene: the CPU pipeline, or OpenGL (reference/gl_renderer.hpp).
enum class Backend { Cpu, Gl };
constexpr std::array<std::string_view, 2> namesOf(Backend) { return {"cpu", "gl"}; }

/// Which buffers a render keeps beyond colour and depth.
enum class PrimitiveIds { Keep, Drop };

/// Renders with the CPU rasterizer: colour, D24 depth and (unless dropped: a command that only
/// writes the image saves their memory, whose first touch is a good part of its time) primitive ids.
raster::Framebuffer renderCpu(const Scene& scene, PrimitiveIds ids = PrimitiveIds::Keep);
/// The same into an existing framebuffer of the scene's size (cleared first). With a trace, only
/// its pixel is rendered, every fragment there recorded (raster/trace.hpp): the same values at
/// that pixel as the full render.
/// With stats, the draws' counters and stage times are added to it (raster/stats.hpp).
/// With scene.samples > 1, the resolve of renderCpuSamples (no trace).
void renderCpu(const Scene& scene, raster::Framebuffer& fb, raster::PixelTrace* trace = nullptr,
               raster::DrawStats* stats = nullptr);
/// A multisampled scene's samples (scene.samples == 4): framebuffer k the frame rasterized at
/// raster::kSamplePositions4[k] (coverage, depth and the depth test there), every fragment shaded
/// at its pixel's centre, as GL does without sample shading; resolveMultisample makes the image.
std::vector<raster::Framebuffer> renderCpuSamples(const Scene& scene, PrimitiveIds ids = PrimitiveIds::Keep);

} // namespace nprt::shading
