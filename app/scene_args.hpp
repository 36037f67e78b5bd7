#pragma once
// The scene's command-line options (render, compare, view), apart from the commands that use them,
// so that the option fuzzer (tests/fuzz) runs the real parser without the rest of the app.

#include "nprt/preprocess/mesh_io.hpp"
#include "nprt/shading/scene.hpp"

#include <CLI/CLI.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace nprt::app {

/// --line-visibility: the lines hidden where the depth buffer says (both backends), or by rays.
enum class LineVisibility { Depth, Embree };
constexpr std::array<std::string_view, 2> namesOf(LineVisibility) { return {"depth", "embree"}; }

/// A curvature estimator and its parameters (`render --style pencil`, `curvature`).
struct EstimatorArgs {
  std::string name = "taubin1995";
  std::string normals = "auto"; ///< area | angle | max1999 | auto (area for Taubin, else Max 1999)
  int rings = 2, degree = 2;
};
/// `autoMeans`: the scene's --estimator also takes auto, resolved by sceneEstimator (its help).
void addEstimatorOptions(CLI::App* cmd, EstimatorArgs& e, const std::string& what, const char* autoMeans = nullptr);
preprocess::EstimatorOptions estimatorOptions(const EstimatorArgs& e);

/// What `render`, `compare` and `view` share: the scene.
struct SceneArgs {
  std::string mesh;
  std::string style = "normals";
  int width = 800, height = 600;
  int supersample = 1;
  int samples = 1;
  std::string view; ///< "AZ,EL" or "auto"; empty: the mesh's sidecar, else auto
  std::string pose; ///< "EX,EY,EZ,YAW,PITCH,SPIN": a free camera (the viewer prints it), overrides --view
  float distance = 0, fov = 35;
  std::string projection = "perspective"; ///< perspective | ortho
  float orthoHeight = 0;                  ///< ortho: the view's height in model units; 0: frame the model
  std::string up;         ///< "x", "-y", ... (shading::parseUpAxis); empty: the mesh's sidecar, else "y"
  std::string rotate;     ///< "RX,RY,RZ" degrees; empty: the mesh's sidecar, else none
  std::string background; ///< "none" | "#RRGGBB"; empty: the style's own
  std::string cull = "none";
  std::string light = "-30,30";
  std::string lines = "auto";
  float lineWidth = 2.0F;
  float lineWidthScale = 0.0F;
  float creaseAngle = preprocess::kDefaultCreaseDegrees;
  float suggestiveThreshold = 0.01F, ridgeThreshold = 0.1F, apparentThreshold = 0.1F; ///< rtsc's (lines.hpp)
  std::string contourTest = "kr";
  float hatchScale = 0.0F;
  std::uint64_t seed = 1;
  std::string hatching = "tam";
  std::string directions = "auto";
  int tamSize = 256;
  float paperAbove = 0.75F;
  std::string pencil = "2B";
  std::string paper = "4,0.5";
  LineVisibility lineVisibility = LineVisibility::Depth;
  /// auto: the report's taubin1995 for its hatching, else the study's choice (sceneEstimator)
  EstimatorArgs estimator{"auto"};
  std::string curvature = "mean"; ///< the curvature style's quantity
  float curvatureRange = 0.0F;    ///< its colour map's range; 0: automatic
};

/// "EX,EY,EZ,YAW,PITCH,SPIN" -> a pose; throws nprt::Error otherwise.
shading::Pose parsePose(const std::string& text);
/// "RX,RY,RZ" -> degrees; throws nprt::Error otherwise.
glm::vec3 parseRotation(const std::string& text);
/// "none" -> transparent black, "#RRGGBB" -> that colour, opaque; throws nprt::UsageError otherwise.
glm::vec4 parseBackground(const std::string& text);
/// "TOOTH,DEPTH" -> the paper's tooth (texels) and depth; throws nprt::UsageError otherwise (the
/// ranges are checked where the map is made).
std::pair<float, float> parsePaper(const std::string& text);

/// The scene options from the command line; throws nprt::Error on a malformed value.
shading::SceneOptions sceneOptions(const SceneArgs& a);
/// The scene's estimator with auto resolved: taubin1995 for the report's hatching (the report's
/// own), quadric for the tonal art map and the curvature style (the curvature study's most
/// accurate directions and curvatures of the fast estimators: docs/curvature/table.md).
EstimatorArgs sceneEstimator(const SceneArgs& a);
/// "AZ,EL" of a camera, as --view takes it.
std::string viewText(const shading::CameraParams& c);
/// What the mesh's sidecar (preprocess::readSidecar) says where the command line does not: the up
/// axis (else y) and the rotation (else none).
void applySidecar(const SceneArgs& a, const std::filesystem::path& mesh, shading::SceneOptions& o);

/// --mesh, --style, --width ... on `cmd`, into `s`.
void addSceneOptions(CLI::App* cmd, SceneArgs& s);

/// The options given on `cmd` that the chosen style, estimator or camera never reads, each as
/// a warning line ("--degree does nothing for the estimator taubin1995"): the command still runs.
std::vector<std::string> ignoredOptions(const CLI::App& cmd, const SceneArgs& a);
std::vector<std::string> ignoredOptions(const CLI::App& cmd, const EstimatorArgs& e);

} // namespace nprt::app
