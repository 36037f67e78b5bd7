#pragma once
// Subcommands of `nprt`: each has an options struct, filled by CLI11, and a run function.

#include "nprt/shading/scene.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <string>

namespace nprt::app {

struct InfoOptions {
  std::string mesh;
  bool json = false;
};

/// A curvature estimator and its parameters (`render --style pencil`, `curvature`).
struct EstimatorArgs {
  std::string name = "taubin1995";
  std::string normals = "auto"; ///< area | angle | max1999 | auto (area for Taubin, else Max 1999)
  int rings = 2, degree = 2;
};
void addEstimatorOptions(CLI::App* cmd, EstimatorArgs& e, const std::string& what);
preprocess::EstimatorOptions estimatorOptions(const EstimatorArgs& e);

/// What `render` and `compare` share: the scene.
struct SceneArgs {
  std::string mesh;
  std::string style = "normals";
  int width = 800, height = 600;
  std::string view = "0,0";
  std::string pose; ///< "EX,EY,EZ,YAW,PITCH,SPIN": a free camera (the viewer prints it), overrides --view
  float distance = 0, fov = 35;
  std::string up = "y";
  std::string cull = "none";
  std::string light = "-30,30";
  std::string lines = "auto";
  float lineWidth = 2.0F;
  float creaseAngle = 40.0F;
  float hatchScale = 1.0F;
  std::uint64_t seed = 1;
  std::string lineVisibility = "depth";
  EstimatorArgs estimator;
};

struct RenderOptions {
  SceneArgs scene;
  std::string backend = "cpu";
  std::string out;
  std::string debugPixel; ///< "X,Y" (image coordinates, top left origin): print that pixel's history
};

/// "X,Y" -> (X, Y); throws nprt::Error otherwise.
std::pair<int, int> parsePixel(const std::string& text);
/// Throws nprt::Error unless (x, y) is a pixel of the scene's image.
void checkDebugPixel(const shading::Scene& scene, int x, int y);
/// Prints the history of image pixel (x, y) through the CPU pipeline (debug_pixel.cpp) and
/// checks that its replay ends as `full` (the CPU render of `scene`) has it; 1 if not.
int debugPixel(const shading::Scene& scene, const raster::Framebuffer& full, int x, int y);

struct CompareOptions {
  SceneArgs scene;
  std::string backends = "cpu,gl";
  std::string out;
};

struct CurvatureOptions {
  std::string mesh;
  EstimatorArgs estimator;
  std::string out;
};

struct CurvatureBenchOptions {
  bool quick = false;
  std::string out;
};

struct ViewOptions {
  SceneArgs scene;
  std::string backend = "cpu";
  std::string replay, record, outDir;
  int frames = 0;
};

struct Commands {
  InfoOptions info;
  RenderOptions render;
  CompareOptions compare;
  CurvatureOptions curvature;
  CLI::App* curvatureCmd = nullptr;
  CurvatureBenchOptions curvatureBench;
  CLI::App* curvatureBenchCmd = nullptr;
  CLI::App* infoCmd = nullptr;
  CLI::App* renderCmd = nullptr;
  CLI::App* compareCmd = nullptr;
  ViewOptions view;
  CLI::App* viewCmd = nullptr;
};

void addCommands(CLI::App& app, Commands& c);
int runCommand(const CLI::App& app, const Commands& c, int threads);

int runInfo(const InfoOptions& o);
int runRender(const RenderOptions& o, int threads);
int runCompare(const CompareOptions& o, int threads);
int runView(const ViewOptions& o, int threads);
int runCurvature(const CurvatureOptions& o);
int runCurvatureBench(const CurvatureBenchOptions& o, int threads);

/// "EX,EY,EZ,YAW,PITCH,SPIN" -> a pose; throws nprt::Error otherwise.
shading::Pose parsePose(const std::string& text);

/// The scene options from the command line; throws nprt::Error on a malformed value.
shading::SceneOptions sceneOptions(const SceneArgs& a);

/// The mesh found, read and made into a scene, with Embree line visibility when asked for.
struct LoadedScene {
  std::filesystem::path path;
  std::size_t triangles = 0;
  shading::Scene scene;
};
LoadedScene loadScene(const SceneArgs& a);

} // namespace nprt::app
