#include "nprt/shading/scene.hpp"

#include "nprt/core/cache.hpp"
#include "nprt/core/error.hpp"
#include "nprt/core/stages.hpp"
#include "nprt/preprocess/curvature.hpp"
#include "nprt/preprocess/direction_field.hpp"
#include "nprt/preprocess/feature_edges.hpp"
#include "nprt/preprocess/hatch_coordinates.hpp"
#include "nprt/preprocess/mesh.hpp"
#include "nprt/preprocess/normals.hpp"
#include "nprt/shading/hatch_texture.hpp"
#include "nprt/shading/tonal_art_map.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <optional>
#include <string>

namespace nprt::shading {

glm::vec3 lightEyeFrom(float azimuthDeg, float elevationDeg) {
  // A point far out in the given direction from the eye's line of sight, in eye space.
  const float az = glm::radians(azimuthDeg), el = glm::radians(elevationDeg);
  return 100.0F * glm::vec3(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
}

namespace {
constexpr std::string_view kHatchings[] = {"report", "tam"};
constexpr std::string_view kDirections[] = {"auto", "raw", "smooth", "global"};
template <class E, std::size_t N>
E parseName(const std::string_view (&names)[N], std::string_view name, const char* what) {
  for (std::size_t i = 0; i < N; ++i)
    if (names[i] == name) return static_cast<E>(i);
  std::string list;
  for (std::string_view n : names) list.append(list.empty() ? "" : " | ").append(n);
  throw UsageError(std::string("expected ") + what + " " + list + ", found '" + std::string(name) + "'");
}
} // namespace

std::string_view hatchingName(Hatching h) { return kHatchings[static_cast<std::size_t>(h)]; }
Hatching parseHatching(std::string_view name) { return parseName<Hatching>(kHatchings, name, "--hatching"); }
std::string_view directionsName(Directions d) { return kDirections[static_cast<std::size_t>(d)]; }
Directions parseDirections(std::string_view name) { return parseName<Directions>(kDirections, name, "--directions"); }

Style programStyle(const SceneOptions& o) {
  const bool tam = o.style == Style::PencilTam || (o.style == Style::Pencil && o.hatching == Hatching::Tam);
  return tam ? Style::PencilTam : o.style;
}

float Scene::tamScale() const {
  return tamTexture ? static_cast<float>(tamTexture->level(0).width * supersample) : 0.0F;
}

float lineWidthAt(float width, float scale, const Camera& camera) {
  if (!(scale > 0.0F)) return width;
  const float distance = glm::length(camera.eye);
  if (!(distance > 0.0F)) return width;
  return std::clamp(width * scale / distance, std::min(1.0F, width), width);
}

preprocess::LineTypeSet featureEdgeLines() {
  using preprocess::LineType;
  return preprocess::LineTypeSet{}.add(LineType::Silhouette).add(LineType::Boundary).add(LineType::Crease);
}

void updateLines(Scene& s) {
  s.linePoints.clear();
  s.lineSegments.clear();
  if (!s.lineSource) return;
  // The mesh is pushed back by glPolygonOffset(1.5 w, 1) for lines w pixels wide. The inner half
  // of a wide silhouette line lies over front faces that, near the contour, rise towards the eye
  // faster than one pixel's worth of slope: with factor 1 the depth test hid 19% of the horse's
  // line pixels that Embree's ray casts of the centre line see (IoU 0.815, camel 0.835); with
  // 1.5 w the two agree on 0.967 / 0.987 / 0.982 (horse, camel, fandisk; test_embree), and
  // factors above it start to show lines through thin parts.
  const float width = lineWidthAt(s.lineWidth, s.lineWidthScale, s.camera) * static_cast<float>(s.supersample);
  s.state.offsetFactor = 1.5F * width, s.state.offsetUnits = 1.0F;
  s.lineState.lineWidth = width;
  preprocess::extractLines(*s.lineSource, s.camera.viewpoint(), s.lineSegments);
  s.linePoints = s.lineSegments.points;
}

void setCamera(Scene& s, const Camera& camera) {
  s.camera = camera;
  updateLines(s);
}

namespace {

/// The curvature style's per-vertex values: the quantity of the normalised mesh's curvature taken
/// back to the mesh's units (the normalisation scales lengths by `scale`, so curvatures by
/// 1 / scale and the Gaussian by its square), over the range.
void setCurvature(Scene& s, const preprocess::Mesh& mesh, const SceneOptions& o, double scale) {
  const preprocess::Curvature c =
      preprocess::estimateCurvature(o.estimator, s.positions, mesh.triangles, o.estimatorOptions);
  std::vector<float> q(c.k1.size(), 0.0F), magnitudes;
  magnitudes.reserve(q.size());
  for (std::size_t v = 0; v < q.size(); ++v) {
    if (!c.valid[v]) continue;
    const double k1 = c.k1[v] * scale, k2 = c.k2[v] * scale;
    const double x = o.curvature == CurvatureQuantity::K1     ? k1
                     : o.curvature == CurvatureQuantity::K2   ? k2
                     : o.curvature == CurvatureQuantity::Mean ? 0.5 * (k1 + k2)
                                                              : k1 * k2;
    q[v] = static_cast<float>(x);
    magnitudes.push_back(std::abs(q[v]));
  }
  float range = o.curvatureRange;
  if (!(range > 0.0F) && !magnitudes.empty()) { // the 95th percentile: a few spikes do not wash the map out
    auto at = magnitudes.begin() + static_cast<std::ptrdiff_t>((magnitudes.size() - 1) * 95 / 100);
    std::nth_element(magnitudes.begin(), at, magnitudes.end());
    range = *at;
  }
  if (!(range > 0.0F)) range = 1.0F; // a flat mesh (or none valid): every value is 0
  for (float& x : q) x /= range;
  s.curvature = std::move(q);
  s.curvatureQuantity = o.curvature;
  s.curvatureRange = range;
}

} // namespace

namespace {
/// A mesh's positions and triangles into a cache key: what every cached product of it depends on.
cache::KeyBuilder& keyMesh(cache::KeyBuilder& k, const std::vector<glm::vec3>& positions,
                           const std::vector<preprocess::Triangle>& triangles) {
  return k.bytes(positions.data(), positions.size() * sizeof(glm::vec3))
      .bytes(triangles.data(), triangles.size() * sizeof(preprocess::Triangle));
}

template <class M> bool finiteMatrix(const M& m) {
  for (int c = 0; c < M::length(); ++c)
    for (int r = 0; r < M::col_type::length(); ++r)
      if (!std::isfinite(m[c][r])) return false;
  return true;
}
} // namespace

void checkSceneOptions(const SceneOptions& o) {
  auto in = [](const char* name, double v, double lo, double hi) {
    if (std::isfinite(v) && v >= lo && v <= hi) return;
    char text[160];
    std::snprintf(text, sizeof text, "%s: expected a finite number in [%g, %g], found %g", name, lo, hi, v);
    throw UsageError(text);
  };
  in("--width", o.width, 1, raster::kMaxFramebufferExtent);
  in("--height", o.height, 1, raster::kMaxFramebufferExtent);
  in("--supersample", o.supersample, 1, 4);
  if (o.samples != 1 && o.samples != 4)
    throw UsageError("--samples: expected 1 or 4 (GL_MAX_SAMPLES of llvmpipe), found " + std::to_string(o.samples));
  // The framebuffer's largest side (the rasterizer's fixed-point budget, setup.hpp) and the
  // widest line llvmpipe draws (GL_ALIASED_LINE_WIDTH_RANGE up to 255), so that both backends
  // draw every scene.
  if (std::max(o.width, o.height) * o.supersample > raster::kMaxFramebufferExtent)
    throw UsageError("--supersample " + std::to_string(o.supersample) + ": at most " +
                     std::to_string(raster::kMaxFramebufferExtent) + " samples across, found " +
                     std::to_string(std::max(o.width, o.height) * o.supersample));
  if (o.lineWidth * static_cast<float>(o.supersample) > 255.0F)
    throw UsageError("--line-width x --supersample: at most 255 samples wide, found " +
                     std::to_string(o.lineWidth * static_cast<float>(o.supersample)));
  in("--fov", o.camera.fovDeg, 1, 170);
  in("--distance", o.camera.distance, 0, 1e6);
  in("--ortho-height", o.camera.orthoHeight, 0, 1e6);
  in("--view (azimuth)", o.camera.azimuthDeg, -1e6, 1e6);
  in("--view (elevation)", o.camera.elevationDeg, -1e6, 1e6);
  in("--light (azimuth)", o.lightAzimuthDeg, -1e6, 1e6);
  in("--light (elevation)", o.lightElevationDeg, -1e6, 1e6);
  for (int k = 0; k < 3; ++k) in("--rotate", o.rotateDeg[k], -1e6, 1e6);
  if (o.background)
    for (int k = 0; k < 4; ++k) in("--background", (*o.background)[k], 0, 1);
  if (o.pose) {
    // A free camera farther than 1e6 unit-sphere radii sees nothing and its matrices lose every
    // digit; angles beyond 1e6 degrees have no fraction left in a float.
    for (int k = 0; k < 3; ++k) in("--pose (eye)", o.pose->eye[k], -1e6, 1e6);
    in("--pose (yaw)", o.pose->yawDeg, -1e6, 1e6);
    in("--pose (pitch)", o.pose->pitchDeg, -1e6, 1e6);
    in("--pose (spin)", o.pose->spinDeg, -1e6, 1e6);
  }
  in("--line-width", o.lineWidth, 1, 64);
  in("--line-width-scale", o.lineWidthScale, 0, 1e6);
  in("--crease-angle", o.lineThresholds.creaseDegrees, 0, 180);
  in("--suggestive-threshold", o.lineThresholds.suggestive, 0, 1e6);
  in("--ridge-threshold", o.lineThresholds.ridge, 0, 1e6);
  in("--apparent-threshold", o.lineThresholds.apparent, 0, 1e6);
  in("--hatch-scale", o.hatchScale, 0, 1e3);
  in("--curvature-range", o.curvatureRange, 0, 1e30);
  in("--paper-above", o.paperAbove, 0.05, 1);
  in("--paper (tooth)", o.paperTooth, 1, 32);
  in("--paper (depth)", o.paperDepth, 0, 1);
  if (o.pencilGrade < 0 || o.pencilGrade >= kPencilGrades)
    throw UsageError("--pencil: expected a grade 6H .. 8B, found index " + std::to_string(o.pencilGrade));
  const float aspect = static_cast<float>(o.width) / static_cast<float>(o.height);
  const Camera c = o.pose ? poseCamera(*o.pose, o.camera, aspect) : orbitCamera(o.camera, aspect);
  if (!finiteMatrix(c.view) || !finiteMatrix(c.projection))
    throw UsageError("the camera (--view, --distance, --pose, --fov) gives a matrix that is not finite");
}

namespace {
/// Feature edges as cache bytes, and back (nothing from bytes that are not such a record).
std::string edgeBytes(const preprocess::FeatureEdges& e) {
  return cache::PayloadWriter().array(e.vertices).array(e.faces).array(e.boundary).array(e.crease).bytes;
}
std::optional<preprocess::FeatureEdges> edgesOf(const std::string& bytes) {
  preprocess::FeatureEdges e;
  cache::PayloadReader r(bytes);
  const std::size_t n =
      r.array(e.vertices).array(e.faces).array(e.boundary).array(e.crease).ok() ? e.vertices.size() : 0;
  if (!r.complete() || e.faces.size() != n || e.boundary.size() != n || e.crease.size() != n) return std::nullopt;
  return e;
}

/// makeLineMesh's result. Its feature edges come from the disk cache when there and go into it
/// when made (core/cache.hpp: the connectivity and the crease test are most of the default line
/// set's making, and depend on the normalised mesh and the crease angle alone). The whole line
/// mesh is shared with the next scenes of the same normalised mesh and line options while the
/// cache keeps entries in memory (cache::keepInMemory: the batch worker, whose jobs of one mesh
/// then find it made; the last four kept).
std::shared_ptr<const preprocess::LineMesh> lineMeshFor(const std::vector<glm::vec3>& positions,
                                                        const std::vector<preprocess::Triangle>& triangles,
                                                        preprocess::LineTypeSet types,
                                                        const preprocess::LineThresholds& t) {
  auto make = [&] {
    if (!preprocess::needsFeatureEdges(types))
      return std::make_shared<const preprocess::LineMesh>(preprocess::makeLineMesh(positions, triangles, types, t));
    preprocess::checkThresholds(t); // before its value keys anything
    cache::KeyBuilder ek("edges");
    const cache::Key edgeKey = keyMesh(ek, positions, triangles).value(t.creaseDegrees).key();
    if (const auto bytes = cache::load("edges", edgeKey))
      if (const auto edges = edgesOf(*bytes))
        return std::make_shared<const preprocess::LineMesh>(
            preprocess::makeLineMesh(positions, triangles, types, t, &*edges));
    auto m = std::make_shared<const preprocess::LineMesh>(preprocess::makeLineMesh(positions, triangles, types, t));
    cache::store("edges", edgeKey, edgeBytes(m->edges));
    return m;
  };
  if (cache::inMemoryBytes() == 0) return make();
  cache::KeyBuilder k("lines");
  keyMesh(k, positions, triangles)
      .value(types.bits)
      .value(t.suggestive)
      .value(t.ridge)
      .value(t.apparent)
      .value(t.creaseDegrees)
      .value(t.contourTest);
  const cache::Key key = k.key();
  static std::mutex mutex;
  static std::vector<std::pair<cache::Key, std::shared_ptr<const preprocess::LineMesh>>> recent;
  {
    const std::lock_guard lock(mutex);
    for (const auto& [kk, m] : recent)
      if (kk == key) return m;
  }
  auto made = make();
  const std::lock_guard lock(mutex);
  recent.insert(recent.begin(), {key, made});
  if (recent.size() > 4) recent.pop_back();
  return made;
}
} // namespace

glm::mat3 modelRotation(const glm::vec3& degrees) {
  const glm::mat4 x = glm::rotate(glm::mat4(1.0F), glm::radians(degrees.x), glm::vec3(1, 0, 0));
  const glm::mat4 y = glm::rotate(glm::mat4(1.0F), glm::radians(degrees.y), glm::vec3(0, 1, 0));
  const glm::mat4 z = glm::rotate(glm::mat4(1.0F), glm::radians(degrees.z), glm::vec3(0, 0, 1));
  return glm::mat3(z * y * x);
}

namespace {

/// The hatch coordinates of every face (preprocess/hatch.hpp), from the cache on disk
/// (core/cache.hpp) where they were made before: the curvature estimate, the direction field's
/// solve and the offsets' are most of a pencil scene's making, and the coordinates depend only on
/// the normalised mesh and these options.
std::vector<preprocess::FaceHatch> faceHatch(const Scene& s, const preprocess::Mesh& mesh, const SceneOptions& o,
                                             bool tam) {
  std::vector<preprocess::FaceHatch> fh;
  const float hatchScale = o.hatchScale > 0.0F ? o.hatchScale : tam ? 3.0F : 1.0F;
  cache::KeyBuilder key("hatch");
  keyMesh(key, s.positions, mesh.triangles)
      .text(o.estimator)
      .value(o.estimatorOptions.normals)
      .value(o.estimatorOptions.rings)
      .value(o.estimatorOptions.degree)
      .value(o.directions)
      .value(hatchScale)
      .value(o.seed)
      .value(tam);
  const cache::Key hatchKey = key.key();
  if (const auto bytes = cache::load("hatch", hatchKey);
      bytes && bytes->size() == mesh.triangles.size() * sizeof(preprocess::FaceHatch)) {
    fh.resize(mesh.triangles.size());
    std::memcpy(fh.data(), bytes->data(), bytes->size());
    return fh;
  }
  const Stage computed("scene: hatching, computed (not cached)");
  Stage step("scene: hatching: curvature");
  preprocess::Curvature c = preprocess::estimateCurvature(o.estimator, s.positions, mesh.triangles, o.estimatorOptions);
  // auto: the report's own (raw) directions for its method, the global smoothest aligned field
  // for the map.
  const bool global = o.directions == Directions::Global || (o.directions == Directions::Auto && tam);
  step.next("scene: hatching: direction field");
  if (o.directions == Directions::Smooth) preprocess::smoothPrincipalDirections(s.positions, mesh.triangles, c);
  if (global) preprocess::globalPrincipalDirections(s.positions, mesh.triangles, c);
  step.next("scene: hatching: parametrisation");
  fh = tam ? preprocess::seamlessHatchCoordinates(s.positions, mesh.triangles, c.normal, c.t1, c.t2, hatchScale, o.seed)
           : preprocess::hatchCoordinates(s.positions, mesh.triangles, c.normal, c.t1, c.t2, hatchScale);
  step.stop();
  cache::store("hatch", hatchKey,
               {reinterpret_cast<const char*>(fh.data()), fh.size() * sizeof(preprocess::FaceHatch)});
  return fh;
}

/// The scene drawn per face corner, for coordinates that differ between a vertex's faces: corner
/// 3 f + k of face f has its position and normal, and fh[f]'s coordinates for corner k as the
/// corner's attributes (fh[f][3k + set]: corner k's six floats, in the order of Scene::hatch).
void toCorners(Scene& s, const preprocess::Mesh& mesh, std::vector<preprocess::FaceHatch> fh) {
  static_assert(sizeof(preprocess::FaceHatch) == 3 * sizeof(std::array<float, 6>));
  s.hatch.resize(3 * mesh.triangles.size());
  if (!fh.empty()) std::memcpy(s.hatch.data(), fh.data(), fh.size() * sizeof(preprocess::FaceHatch));
  fh = {};
  std::vector<glm::vec3> pos(3 * mesh.triangles.size()), nrm(3 * mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (std::size_t k = 0; k < 3; ++k) {
      pos[3 * f + k] = s.positions[mesh.triangles[f][k]];
      nrm[3 * f + k] = s.normals[mesh.triangles[f][k]];
    }
  s.meshPositions = std::move(s.positions);
  s.positions = std::move(pos);
  s.meshNormals = std::move(s.normals);
  s.normals = std::move(nrm);
  s.cornerVertex = std::move(s.indices);
  s.indices.resize(s.cornerVertex.size());
  for (std::size_t i = 0; i < s.indices.size(); ++i) s.indices[i] = static_cast<std::uint32_t>(i);
}

/// The pencil's texture and its sampler: the tonal art map (mipmapped, trilinear) or the report's
/// 3D texture of lines (linear).
void setHatchTexture(Scene& s, const SceneOptions& o, bool tam) {
  if (tam) {
    TamParams tp;
    tp.size = o.tamSize, tp.seed = o.seed;
    tp.grade = o.pencilGrade, tp.tooth = o.paperTooth, tp.toothDepth = o.paperDepth;
    s.tamTexture = tonalArtMapTexture(tp);
    s.tamSampler.minFilter = raster::Filter::LinearMipmapLinear;
    s.tamSampler.magFilter = raster::Filter::Linear;
    s.tamSampler.wrapS = s.tamSampler.wrapT = raster::Wrap::Repeat;
    s.tamSampler.wrapR = raster::Wrap::ClampToEdge; // the layer index: clamped by GL, not wrapped
  } else {
    s.hatchTexture = std::make_shared<raster::Texture>(makeHatchTexture({o.hatchSize, o.hatchLayers, o.seed}));
    s.hatchSampler.minFilter = s.hatchSampler.magFilter = raster::Filter::Linear;
    s.hatchSampler.wrapS = s.hatchSampler.wrapT = raster::Wrap::Repeat;
    s.hatchSampler.wrapR = raster::Wrap::ClampToEdge;
  }
}

} // namespace

void chooseView(const preprocess::Mesh& mesh, SceneOptions& o) {
  if (!o.camera.autoView) return;
  o.camera.autoView = false;
  if (o.pose) return;
  const Stage stage("scene: view chosen");
  // On disk (core/cache.hpp): the 24 renders are a few tens of ms on a 100k-triangle mesh, and
  // the choice depends on the mesh and the camera's lens, orientation and aspect alone.
  cache::KeyBuilder k("view");
  keyMesh(k, mesh.positions, mesh.triangles)
      .value(o.rotateDeg)
      .value(o.camera.up)
      .value(o.camera.distance)
      .value(o.camera.fovDeg)
      .value(o.camera.projection)
      .value(o.camera.orthoHeight)
      .value(o.width)
      .value(o.height);
  const cache::Key key = k.key();
  if (const auto bytes = cache::load("view", key); bytes && bytes->size() == sizeof(float)) {
    float az;
    std::memcpy(&az, bytes->data(), sizeof az);
    if (az >= 0.0F && az < 360.0F && std::fmod(az, 15.0F) == 0.0F) { // one of the azimuths tried
      o.camera.azimuthDeg = az;
      o.camera.elevationDeg = kAutoViewElevation;
      return;
    }
  }
  SceneOptions probe;
  probe.style = Style::Depth;
  probe.width = 160;
  probe.height = std::clamp(static_cast<int>(std::lround(160.0 * o.height / o.width)), 1, 1024);
  probe.camera = o.camera;
  probe.camera.elevationDeg = kAutoViewElevation;
  probe.rotateDeg = o.rotateDeg;
  Scene s = makeScene(mesh, probe);
  const float aspect = static_cast<float>(probe.width) / static_cast<float>(probe.height);
  std::size_t most = 0;
  float best = 0.0F;
  for (int k = 0; k < 24; ++k) {
    probe.camera.azimuthDeg = 15.0F * static_cast<float>(k);
    setCamera(s, orbitCamera(probe.camera, aspect));
    const raster::Framebuffer fb = renderCpu(s, PrimitiveIds::Drop);
    const auto& px = fb.colours();
    const auto covered =
        static_cast<std::size_t>(std::count_if(px.begin(), px.end(), [](const raster::Rgba8& c) { return c[3] != 0; }));
    if (covered > most) most = covered, best = probe.camera.azimuthDeg;
  }
  o.camera.azimuthDeg = best;
  o.camera.elevationDeg = kAutoViewElevation;
  cache::store("view", key, std::string(reinterpret_cast<const char*>(&best), sizeof best));
}

Scene makeScene(const preprocess::Mesh& mesh, const SceneOptions& options) {
  if (options.camera.autoView) {
    SceneOptions chosen = options;
    chooseView(mesh, chosen);
    return makeScene(mesh, chosen);
  }
  const SceneOptions& o = options;
  checkSceneOptions(o);
  Scene s;
  s.supersample = o.supersample;
  s.samples = o.samples;
  s.width = o.width * o.supersample;
  s.height = o.height * o.supersample;
  Stage stage("scene: normals");
  const preprocess::Normalisation normalisation = preprocess::unitSphereNormalisation(mesh.positions);
  s.positions = preprocess::applyNormalisation(mesh.positions, normalisation);
  if (o.rotateDeg != glm::vec3(0.0F)) { // no rotation: the positions' bits as they were
    const glm::mat3 r = modelRotation(o.rotateDeg);
    for (glm::vec3& p : s.positions) p = r * p;
  }
  s.normals = preprocess::vertexNormals(s.positions, mesh.triangles, preprocess::NormalWeighting::Area);
  s.indices.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles) s.indices.insert(s.indices.end(), t.begin(), t.end());
  const float aspect = static_cast<float>(o.width) / static_cast<float>(o.height);
  s.camera = o.pose ? poseCamera(*o.pose, o.camera, aspect) : orbitCamera(o.camera, aspect);
  s.style = programStyle(o);
  const bool tam = s.style == Style::PencilTam;
  s.state.cull = o.cull;
  // White paper for the NPR styles and behind the curvature style's colours and legend; the debug
  // styles' clear is transparent black.
  s.background = o.background                                                 ? *o.background
                 : styleInfo(o.style).npr() || styleInfo(o.style).curvature() ? glm::vec4(1.0F)
                                                                              : glm::vec4(0.0F);
  s.diffuse = o.diffuse;
  s.paperAbove = o.paperAbove;
  s.lightEye = lightEyeFrom(o.lightAzimuthDeg, o.lightElevationDeg);

  // Lines: feature edges of the normalised mesh; silhouettes for this eye (model = world here).
  stage.next("scene: lines");
  if (o.lines.any()) {
    s.lineSource = lineMeshFor(s.positions, mesh.triangles, o.lines, o.lineThresholds);
    s.lineWidth = o.lineWidth, s.lineWidthScale = o.lineWidthScale;
    s.lineState.depthFunc = raster::DepthFunc::LEqual;
    s.lineState.depthWrite = false;
    updateLines(s); // the segments, the width for this eye and the mesh's polygon offset
    s.lineColour = o.lineColour;
  }

  stage.next("scene: curvature style");
  if (styleInfo(o.style).curvature()) setCurvature(s, mesh, o, normalisation.scale);
  stage.next("scene: hatching");

  // Pencil: T1 (Taubin's by default, the report's choice), hatch coordinates per face corner, the texture.
  if (styleInfo(o.style).hatching()) {
    // Each array is sized once and each temporary freed as soon as it is used: at 6 M triangles
    // these are hundreds of megabytes each (docs/guides/reliability.md).
    toCorners(s, mesh, faceHatch(s, mesh, o, tam));
    setHatchTexture(s, o, tam);
  }
  return s;
}

} // namespace nprt::shading
