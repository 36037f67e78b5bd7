// The scene options of `render`, `compare` and `view`: declared for CLI11 and turned into
// shading::SceneOptions, every malformed value an nprt::Error (fuzzed by tests/fuzz/fuzz_scene_options.cpp).

#include "scene_args.hpp"

#include "cli_checks.hpp"

#include "nprt/core/error.hpp"
#include "nprt/core/suggest.hpp"
#include "nprt/shading/tonal_art_map.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>
#include <string>
#include <tuple>

namespace nprt::app {

void addEstimatorOptions(CLI::App* cmd, EstimatorArgs& e, const std::string& what, const char* autoMeans) {
  std::vector<std::string> names;
  std::string list;
  for (std::string_view n : preprocess::estimatorNames()) {
    names.emplace_back(n);
    list.append(list.empty() ? "" : " | ").append(n);
  }
  if (autoMeans) names.emplace_back("auto"), list.append(" | auto (").append(autoMeans).append(")");
  cmd->add_option("--estimator", e.name, what + "curvature estimator: " + list)
      ->check(oneOf(names))
      ->capture_default_str();
  cmd->add_option("--normals", e.normals,
                  what + "vertex normal weighting: area | angle | max1999 | auto (area for taubin1995, else max1999)")
      ->check(oneOf({"auto", "area", "angle", "max1999"}))
      ->capture_default_str();
  std::string ringed, jets; // the registry's estimators that read --rings, --degree
  for (const preprocess::EstimatorInfo& info : preprocess::estimators()) {
    if (info.usesRings) ringed.append(ringed.empty() ? "" : ", ").append(info.name);
    if (info.usesDegree) jets.append(jets.empty() ? "" : ", ").append(info.name);
  }
  cmd->add_option("--rings", e.rings, what + ringed + ": neighbourhood in rings of edges")
      ->check(CLI::Range(1, 8))
      ->capture_default_str();
  cmd->add_option("--degree", e.degree, what + jets + ": degree of the fitted jet")
      ->check(CLI::Range(2, 4))
      ->capture_default_str();
}

preprocess::EstimatorOptions estimatorOptions(const EstimatorArgs& e) {
  preprocess::EstimatorOptions o;
  o.normals =
      e.normals == "auto" ? preprocess::defaultNormalWeighting(e.name) : preprocess::parseNormalWeighting(e.normals);
  o.rings = e.rings;
  o.degree = e.degree;
  return o;
}

void addSceneOptions(CLI::App* cmd, SceneArgs& s) {
  cmd->add_option("--mesh", s.mesh, "mesh file, or a name looked up in NPRT_MODEL_PATH")->required();
  std::vector<std::string> styles;
  for (const shading::StyleInfo& i : shading::styles()) styles.emplace_back(i.name);
  cmd->add_option("--style", s.style, shading::styleList())->check(oneOf(styles))->capture_default_str();
  cmd->add_option("--width", s.width, "image width in pixels")->check(CLI::Range(1, 8192))->capture_default_str();
  cmd->add_option("--height", s.height, "image height in pixels")->check(CLI::Range(1, 8192))->capture_default_str();
  cmd->add_option("--supersample", s.supersample,
                  "N: render N x N samples a pixel and box-filter them in linear light (1 .. 4; lines and hatching "
                  "keep their width in pixels)")
      ->check(CLI::Range(1, 4))
      ->capture_default_str();
  cmd->add_option("--samples", s.samples,
                  "multisampling: 1, or 4 samples a pixel at GL's positions, coverage and depth per sample, "
                  "shaded once a pixel, resolved as glBlitFramebuffer does (both backends)")
      ->check(CLI::IsMember({1, 4}))
      ->capture_default_str();
  cmd->add_option("--view", s.view,
                  "AZ,EL: the eye's azimuth and elevation in degrees, or auto: elevation 10 and the azimuth (a "
                  "multiple of 15) whose view covers the most pixels (default: the mesh's sidecar NAME.nprt "
                  "says, else auto)");
  cmd->add_option("--pose", s.pose,
                  "EX,EY,EZ,YAW,PITCH,SPIN: a free camera (eye, yaw and pitch of the view direction, the model's "
                  "spin, degrees), as `nprt view` prints it; overrides --view and --distance");
  cmd->add_option("--distance", s.distance, "eye distance from the centre (unit-sphere model; 0: frame it)")
      ->check(finiteRange(0.0, 1e6));
  cmd->add_option("--fov", s.fov, "vertical field of view in degrees")
      ->check(finiteRange(1.0, 170.0))
      ->capture_default_str();
  cmd->add_option("--projection", s.projection, "perspective | ortho (orthographic: parallel view rays)")
      ->check(oneOf({"perspective", "ortho"}))
      ->capture_default_str();
  cmd->add_option("--ortho-height", s.orthoHeight,
                  "ortho: the view's height in model units (the model fills the unit sphere; 0: frame it, 2.2 "
                  "across the image's smaller side)")
      ->check(finiteRange(0.0, 1e6));
  cmd->add_option("--up", s.up,
                  "the model's up axis: x | y | z | -x | -y | -z (+x ... too; default: the mesh's sidecar NAME.nprt "
                  "says, else y; the horse's says z)")
      ->check(oneOf({"x", "y", "z", "+x", "+y", "+z", "-x", "-y", "-z"}));
  cmd->add_option("--rotate", s.rotate,
                  "RX,RY,RZ: turn the model about its centre by RX degrees about x, then RY about y, then RZ about "
                  "z (its own axes; before --up; default: the sidecar's, else none)");
  cmd->add_option("--background", s.background,
                  "none (transparent: the PNG's alpha is 0 where nothing is drawn) | #RRGGBB (default: white paper "
                  "for the drawing styles, transparent for the debug styles)");
  cmd->add_option("--cull", s.cull, "face culling: none | back")->check(oneOf({"none", "back"}))->capture_default_str();
  cmd->add_option("--light", s.light, "AZ,EL: light direction in degrees from the view direction")
      ->capture_default_str();
  std::string types;
  for (std::string_view n : preprocess::lineTypeNames()) types.append(types.empty() ? "" : ", ").append(n);
  cmd->add_option("--lines", s.lines,
                  "none, or a comma list of " + types +
                      " (auto: silhouette, boundary, crease for the NPR styles, none for the others)")
      ->capture_default_str();
  cmd->add_option("--suggestive-threshold", s.suggestiveThreshold,
                  "suggestive contours where Dw kr > this / feature size^2 (rtsc's sug_thresh; feature size: the "
                  "median edge length)")
      ->check(finiteRange(0.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--apparent-threshold", s.apparentThreshold,
                  "apparent ridges where q1 > this / feature size^2 (rtsc's ar_thresh)")
      ->check(finiteRange(0.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--contour-test", s.contourTest,
                  "contours: kr (only where the radial curvature kr > 0, rtsc's test; the rest is always hidden) | "
                  "none (the whole zero set of n.v)")
      ->check(oneOf({"kr", "none"}))
      ->capture_default_str();
  cmd->add_option("--ridge-threshold", s.ridgeThreshold,
                  "ridges and valleys where |k| > this / feature size (rtsc's rv_thresh)")
      ->check(finiteRange(0.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--line-width", s.lineWidth, "line width in pixels")
      ->check(finiteRange(1.0, 64.0))
      ->capture_default_str();
  cmd->add_option("--line-width-scale", s.lineWidthScale,
                  "0: lines --line-width pixels wide at any distance; D: --line-width x D / camera distance, at most "
                  "--line-width, at least 1 (3.66 is the default view's distance)")
      ->check(finiteRange(0.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--crease-angle", s.creaseAngle, "crease threshold: degrees between face normals")
      ->check(finiteRange(0.0, 180.0))
      ->capture_default_str();
  addNamedOption(cmd, "--line-visibility", s.lineVisibility,
                 "depth (depth buffer, both backends) | embree (ray casts)");
  cmd->add_option("--hatch-scale", s.hatchScale,
                  "pencil: texture repeats per unit length of the normalised model (0: 1 for report, as the report; "
                  "3 for tam)")
      ->check(finiteRange(0.0, 1e3))
      ->capture_default_str();
  cmd->add_option("--seed", s.seed, "pencil: seed of the hatch texture (report) or tonal art map and offsets (tam)")
      ->check(unsignedNumber())
      ->capture_default_str();
  cmd->add_option("--hatching", s.hatching,
                  "pencil: report (the report's method exactly: 3D texture of random lines, three sets averaged) | "
                  "tam (a mipmapped tonal art map, Praun et al. 2001: seamless, tone-continuous)")
      ->check(oneOf({"report", "tam"}))
      ->capture_default_str();
  cmd->add_option("--directions", s.directions,
                  "pencil: stroke directions raw (as estimated) | smooth (20 local line-field smoothing steps "
                  "weighted by |k1 - k2|, Hertzmann and Zorin 2000) | global (the smoothest line field aligned "
                  "with them, one sparse solve: Knoppel et al. 2013) | auto (raw for report, global for tam)")
      ->check(oneOf({"auto", "raw", "smooth", "global"}))
      ->capture_default_str();
  cmd->add_option("--tam-size", s.tamSize, "pencil, tam: texels per side of the tonal art map's finest level")
      ->check(oneOf({"64", "128", "256", "512", "1024"}))
      ->capture_default_str();
  cmd->add_option("--paper-above", s.paperAbove,
                  "pencil, tam: the tone curve: bare paper where n.l >= this, single hatching down to half of "
                  "it, cross-hatching below (1: the plain ramp, strokes wherever n.l < 1)")
      ->check(finiteRange(0.05, 1.0))
      ->capture_default_str();
  cmd->add_option("--pencil", s.pencil,
                  "pencil, tam: the grade the map's strokes are drawn with, 6H .. H, F, HB, B .. 8B (harder: "
                  "lighter and grainier; softer: darker and smoother)")
      ->capture_default_str();
  cmd->add_option("--paper", s.paper,
                  "pencil, tam: TOOTH,DEPTH of the paper under the strokes: its grain's size in texels of the "
                  "map (1 .. 32) and how deep its valleys lie below its peaks (0 smooth .. 1)")
      ->capture_default_str();
  addEstimatorOptions(cmd, s.estimator, "pencil, curvature: ",
                      "taubin1995 for the report's hatching, else quadric: docs/curvature/table.md");
  const auto quantities = shading::curvatureQuantityNames();
  cmd->add_option("--curvature", s.curvature, "curvature style: the quantity shown, k1 | k2 | mean | gaussian")
      ->check(oneOf(std::vector<std::string>(quantities.begin(), quantities.end())))
      ->capture_default_str();
  cmd->add_option("--curvature-range", s.curvatureRange,
                  "curvature style: the value at either end of the colour map, in the mesh's units (0: the 95th "
                  "percentile of |value|)")
      ->check(finiteRange(0.0, 1e30))
      ->capture_default_str();
}

namespace {
/// N comma-separated finite numbers, else a usage error `what: expected <expected>, found '...'`.
template <std::size_t N>
std::array<float, N> parseNumbers(const std::string& text, const char* what, const char* expected) {
  auto fail = [&] {
    throw UsageError(std::string(what).append(": expected ").append(expected).append(", found '").append(text) + "'");
  };
  std::array<float, N> v{};
  std::size_t start = 0;
  for (std::size_t i = 0; i < N; ++i) {
    const std::size_t end = i + 1 < N ? text.find(',', start) : text.size();
    if (end == std::string::npos) fail();
    const std::string_view part = std::string_view(text).substr(start, end - start);
    auto [p, ec] = std::from_chars(part.data(), part.data() + part.size(), v[i]);
    if (ec != std::errc() || p != part.data() + part.size() || !std::isfinite(v[i])) fail();
    start = end + 1;
  }
  return v;
}

std::pair<float, float> parsePair(const std::string& text, const char* what) {
  const auto v = parseNumbers<2>(text, what, "two numbers AZ,EL");
  return {v[0], v[1]};
}
} // namespace

shading::Pose parsePose(const std::string& text) {
  const auto v = parseNumbers<6>(text, "--pose", "six numbers EX,EY,EZ,YAW,PITCH,SPIN");
  return {{v[0], v[1], v[2]}, v[3], v[4], v[5]};
}

glm::vec3 parseRotation(const std::string& text) {
  const auto v = parseNumbers<3>(text, "--rotate", "three angles RX,RY,RZ in degrees");
  return {v[0], v[1], v[2]};
}

std::pair<float, float> parsePaper(const std::string& text) {
  const auto v = parseNumbers<2>(text, "--paper", "TOOTH,DEPTH (two numbers)");
  return {v[0], v[1]};
}

glm::vec4 parseBackground(const std::string& text) {
  if (text == "none") return glm::vec4(0.0F);
  const bool hex = text.size() == 7 && text[0] == '#' && std::all_of(text.begin() + 1, text.end(), [](char c) {
                     return std::isxdigit(static_cast<unsigned char>(c));
                   });
  if (!hex) throw UsageError("--background: expected none or #RRGGBB, found '" + text + "'");
  auto channel = [&](int k) { return static_cast<float>(std::stoi(text.substr(1 + 2 * k, 2), nullptr, 16)) / 255.0F; };
  return {channel(0), channel(1), channel(2), 1.0F};
}

EstimatorArgs sceneEstimator(const SceneArgs& a) {
  EstimatorArgs e = a.estimator;
  if (e.name == "auto") e.name = a.style == "pencil" && a.hatching == "report" ? "taubin1995" : "quadric";
  return e;
}

std::string viewText(const shading::CameraParams& c) {
  std::ostringstream s;
  s << c.azimuthDeg << ',' << c.elevationDeg;
  return s.str();
}

void applySidecar(const SceneArgs& a, const std::filesystem::path& mesh, shading::SceneOptions& o) {
  if (!a.up.empty() && !a.rotate.empty() && !a.view.empty()) return; // all given: the sidecar says nothing more
  const preprocess::MeshSidecar side = preprocess::readSidecar(mesh);
  const std::string up = a.up.empty() ? side.up : a.up;
  o.camera.up = shading::parseUpAxis(up).value_or(shading::UpAxis::Y);
  if (a.rotate.empty() && side.rotate) o.rotateDeg = {(*side.rotate)[0], (*side.rotate)[1], (*side.rotate)[2]};
  if (a.view.empty() && side.view) {
    std::tie(o.camera.azimuthDeg, o.camera.elevationDeg) = std::pair{(*side.view)[0], (*side.view)[1]};
    o.camera.autoView = false;
  }
}

shading::SceneOptions sceneOptions(const SceneArgs& a) {
  shading::SceneOptions o;
  o.width = a.width;
  o.height = a.height;
  o.style = shading::parseStyle(a.style);
  o.camera.autoView = a.view.empty() || a.view == "auto";
  if (!o.camera.autoView) std::tie(o.camera.azimuthDeg, o.camera.elevationDeg) = parsePair(a.view, "--view");
  std::tie(o.lightAzimuthDeg, o.lightElevationDeg) = parsePair(a.light, "--light");
  if (!a.pose.empty()) o.pose = parsePose(a.pose);
  o.camera.distance = a.distance;
  o.camera.fovDeg = a.fov;
  o.camera.projection = a.projection == "ortho" ? shading::Projection::Orthographic : shading::Projection::Perspective;
  o.camera.orthoHeight = a.orthoHeight;
  o.camera.up = shading::parseUpAxis(a.up).value_or(shading::UpAxis::Y);
  if (!a.rotate.empty()) o.rotateDeg = parseRotation(a.rotate);
  if (!a.background.empty()) o.background = parseBackground(a.background);
  o.cull = a.cull == "back" ? raster::CullMode::Back : raster::CullMode::None;
  o.lineWidth = a.lineWidth;
  o.lineWidthScale = a.lineWidthScale;
  o.lineThresholds.creaseDegrees = a.creaseAngle;
  o.lineThresholds.suggestive = a.suggestiveThreshold;
  o.lineThresholds.ridge = a.ridgeThreshold;
  o.lineThresholds.apparent = a.apparentThreshold;
  o.lineThresholds.contourTest = a.contourTest == "kr";
  if (!std::isfinite(a.suggestiveThreshold) || !std::isfinite(a.ridgeThreshold) || !std::isfinite(a.apparentThreshold))
    throw UsageError("--suggestive-threshold, --ridge-threshold, --apparent-threshold: expected finite numbers >= 0");
  o.hatchScale = a.hatchScale;
  o.seed = a.seed;
  o.hatching = shading::parseHatching(a.hatching);
  o.directions = shading::parseDirections(a.directions);
  o.tamSize = a.tamSize;
  o.paperAbove = a.paperAbove;
  o.supersample = a.supersample;
  o.samples = a.samples;
  o.pencilGrade = shading::parsePencilGrade(a.pencil);
  std::tie(o.paperTooth, o.paperDepth) = parsePaper(a.paper);
  const EstimatorArgs estimator = sceneEstimator(a);
  o.estimator = estimator.name;
  o.estimatorOptions = estimatorOptions(estimator);
  o.curvature = shading::parseCurvatureQuantity(a.curvature);
  o.curvatureRange = a.curvatureRange;
  const bool npr = shading::styleInfo(o.style).npr();
  const std::string lines = a.lines == "auto" ? (npr ? "silhouette,boundary,crease" : "none") : a.lines;
  if (lines != "none") {
    std::size_t start = 0;
    while (start <= lines.size()) {
      const std::size_t end = std::min(lines.find(',', start), lines.size());
      const std::string k = lines.substr(start, end - start);
      if (const auto t = preprocess::findLineType(k)) {
        o.lines.add(*t);
      } else {
        std::vector<std::string> names{"none"};
        std::string list;
        for (std::string_view n : preprocess::lineTypeNames()) {
          names.emplace_back(n);
          list.append(list.empty() ? "" : ", ").append(n);
        }
        throw UsageError("--lines: expected none or a comma list of " + list + ", found '" + k + "'" +
                         didYouMean(k, names));
      }
      start = end + 1;
    }
  }
  return o;
}

std::vector<std::string> ignoredOptions(const CLI::App& cmd, const EstimatorArgs& e) {
  std::vector<std::string> w;
  const preprocess::EstimatorInfo* info = nullptr;
  for (const preprocess::EstimatorInfo& i : preprocess::estimators())
    if (i.name == e.name) info = &i;
  if (!info) return w;
  if (cmd.count("--rings") && !info->usesRings) w.push_back("--rings does nothing for the estimator " + e.name);
  if (cmd.count("--degree") && !info->usesDegree) w.push_back("--degree does nothing for the estimator " + e.name);
  return w;
}

std::vector<std::string> ignoredOptions(const CLI::App& cmd, const SceneArgs& a) {
  // `lines` has no --style or --line-visibility: an option a command lacks was not given.
  auto given = [&](const char* o) {
    const CLI::Option* opt = cmd.get_option_no_throw(o);
    return opt && opt->count() > 0;
  };
  std::vector<std::string> w;
  const shading::Style style = shading::parseStyle(a.style);
  const shading::StyleInfo& info = shading::styleInfo(style);
  auto unread = [&](std::initializer_list<const char*> options, const char* readers) {
    for (const char* o : options)
      if (given(o)) w.push_back(std::string(o) + " does nothing for the style " + a.style + " (" + readers + ")");
  };
  if (info.estimatesCurvature())
    w = ignoredOptions(cmd, sceneEstimator(a));
  else
    unread({"--estimator", "--normals", "--rings", "--degree"}, "the pencil and curvature styles read it");
  if (!info.hatching())
    unread(
        {"--hatch-scale", "--seed", "--hatching", "--directions", "--tam-size", "--paper-above", "--pencil", "--paper"},
        "the pencil style reads it");
  else if (a.hatching == "report")
    unread({"--tam-size", "--paper-above", "--pencil", "--paper"}, "the pencil style's tam hatching reads it");
  if (!info.curvature()) unread({"--curvature", "--curvature-range"}, "the curvature style reads it");
  if (a.projection == "ortho" && given("--fov"))
    w.push_back("--fov does nothing with --projection ortho (--ortho-height sets its size)");
  if (a.projection != "ortho" && given("--ortho-height"))
    w.push_back("--ortho-height does nothing without --projection ortho");
  if (!a.pose.empty())
    for (const char* o : {"--view", "--distance"})
      if (given(o)) w.push_back(std::string(o) + " does nothing with --pose (the pose places the camera)");
  const bool npr = shading::styleInfo(style).npr();
  const std::string lines = a.lines == "auto" ? (npr ? "silhouette,boundary,crease" : "none") : a.lines;
  if (lines == "none")
    for (const char* o : {"--line-width", "--line-width-scale", "--line-visibility", "--crease-angle"})
      if (given(o))
        w.push_back(std::string(o) + " does nothing without lines (--lines " + a.lines +
                    (a.lines == "auto" ? ": none for the style " + a.style : "") + ")");
  if (lines != "none" && lines.find("crease") == std::string::npos && given("--crease-angle"))
    w.push_back("--crease-angle does nothing without crease lines (--lines " + a.lines + ")");
  if (lines.find("suggestive") == std::string::npos && given("--suggestive-threshold"))
    w.push_back("--suggestive-threshold does nothing without suggestive contours (--lines " + a.lines + ")");
  if (lines.find("apparent-ridge") == std::string::npos && given("--apparent-threshold"))
    w.push_back("--apparent-threshold does nothing without apparent ridges (--lines " + a.lines + ")");
  const bool ridges =
      lines.find("valley") != std::string::npos || ("," + lines + ",").find(",ridge,") != std::string::npos;
  if (!ridges && given("--ridge-threshold"))
    w.push_back("--ridge-threshold does nothing without ridges or valleys (--lines " + a.lines + ")");
  return w;
}

} // namespace nprt::app
