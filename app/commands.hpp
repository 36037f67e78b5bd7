#pragma once
// Subcommands of `nprt`: each has an options struct, filled by CLI11, and a run function.

#include "batch.hpp"
#include "scene_args.hpp"

#include "nprt/reference/line_drawing.hpp"
#include "nprt/reference/stroke_widths.hpp"
#include "nprt/shading/scene.hpp"

#include <CLI/CLI.hpp>

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace nprt::app {

struct InfoOptions {
  std::string mesh;
  bool json = false;
};

struct RenderOptions {
  SceneArgs scene;
  shading::Backend backend = shading::Backend::Cpu;
  std::string out;
  std::string debugPixel; ///< "X,Y" (image coordinates, top left origin): print that pixel's history
  bool legend = true;     ///< the curvature style's colour bar in the image
  std::string depthOut;   ///< the window depth as a float image too (.exr, .tif)
  int bitDepth = 8;       ///< 8 or 16 bits a sample in `out` (16: the supersample resolve's precision)
  // Many views of one scene in one process (render_sweep.cpp): numbered frames beside `out`.
  int turntable = 0;     ///< N > 0: N views evenly around the model from --view's azimuth
  std::string views;     ///< "AZ0:AZ1:STEP[,EL]": views at azimuths AZ0 <= az < AZ1
  std::string animation; ///< with a sweep: the frames as one animation too (.gif, .mp4, ...: ffmpeg)
  double fps = 24;       ///< its frame rate
};

/// "X,Y" -> (X, Y); throws nprt::Error otherwise.
std::pair<int, int> parsePixel(const std::string& text);
/// Throws nprt::Error unless (x, y) is a pixel of the scene's image.
void checkDebugPixel(const shading::Scene& scene, int x, int y);
/// Prints the history of image pixel (x, y) through the CPU pipeline (debug_pixel.cpp) and
/// checks that its replay ends as `full` (the CPU render of `scene`) has it; 1 if not.
int debugPixel(const shading::Scene& scene, const raster::Framebuffer& full, int x, int y);

/// compare --backends: the CPU image against OpenGL's or against Embree's ray casts.
enum class ComparePeer { Gl, Embree };
constexpr std::array<std::string_view, 2> namesOf(ComparePeer) { return {"cpu,gl", "cpu,embree"}; }

struct CompareOptions {
  SceneArgs scene;
  ComparePeer backends = ComparePeer::Gl;
  std::string out;
  long long failCoverage = -1;  ///< exit 3 when more pixels than this differ in primitive (-1: never)
  double failWithin1 = -1;      ///< exit 3 when fewer than this share of pixels are within 1 (-1: never)
  bool failUnexplained = false; ///< exit 3 when any pixel's primitive differs for no reason found
};

/// nprt lines --hidden: lines with QI > 0 left out, dashed or grey.
enum class HiddenLines { None, Dashed, Grey };
constexpr std::array<std::string_view, 3> namesOf(HiddenLines) { return {"none", "dashed", "grey"}; }
/// nprt lines --line-style: the line drawing's stroke-width model (reference/stroke_widths.hpp).
using reference::LineWidths;
/// nprt lines --fill: the raster style underneath (its style's name), the view map's regions
/// filled as vector paths (flat), or none.
enum class LinesFill { None, ThreeTone, Pencil, Flat };
constexpr std::array<std::string_view, 4> namesOf(LinesFill) { return {"none", "three-tone", "pencil", "flat"}; }
/// nprt lines --format: by --out's extension (.pdf: pdf, else svg), or as named.
enum class LinesFormat { Auto, Svg, Pdf };
constexpr std::array<std::string_view, 3> namesOf(LinesFormat) { return {"auto", "svg", "pdf"}; }

struct LinesOptions {
  SceneArgs scene;
  std::string out;
  HiddenLines hidden = HiddenLines::None;
  LinesFill fill = LinesFill::None;
  LineWidths lineStyle = LineWidths::Uniform;
  int smoothing = 1;
  LinesFormat format = LinesFormat::Auto;
  float taper = 0;    ///< pixels over which an open path's visible stroke narrows to 0 at its ends (0: none)
  bool check = false; ///< the view map's checks in the figures (reference/view_map.hpp)
};

struct TamOptions {
  std::string out;
  int size = 256;
  std::uint64_t seed = 1;
  std::string pencil = "2B";
  std::string paper = "4,0.5";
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
  shading::Backend backend = shading::Backend::Cpu;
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
  LinesOptions lines;
  CLI::App* linesCmd = nullptr;
  TamOptions tam;
  CLI::App* tamCmd = nullptr;
  BatchOptions batch;
  CLI::App* batchCmd = nullptr;
  int batchThreads = 0; ///< --threads as given (0: not given), passed on to every job
};

void addCommands(CLI::App& app, Commands& c);
int runCommand(const CLI::App& app, const Commands& c, int threads);

int runInfo(const InfoOptions& o);
/// `nprt info --json`'s object for a mesh read from `mesh` (a path, or null for arrays).
nlohmann::ordered_json meshInfoJson(const preprocess::Mesh& mesh, const std::string& name);
int runRender(const RenderOptions& o, int threads);

/// The views of --turntable or --views (render_sweep.cpp); no azimuths: one view, --view's.
struct Sweep {
  std::vector<float> azimuths;
  std::optional<float> elevation; ///< --views' EL, else --view's
};
/// Throws nprt::UsageError on a malformed or too long sweep; `azimuth`: --view's.
Sweep sweepOf(const RenderOptions& o, float azimuth);
/// Frame k of n beside `out`: NAME_0000.EXT, at least four digits.
std::filesystem::path framePath(const std::filesystem::path& out, std::size_t k, std::size_t n);
/// Renders every view of the sweep from one scene, each to its numbered frame.
int runRenderSweep(const RenderOptions& o, int threads);
int runCompare(const CompareOptions& o, int threads);
int runView(const ViewOptions& o, int threads);
int runCurvature(const CurvatureOptions& o);
int runTam(const TamOptions& o);
int runLines(const LinesOptions& o, int threads);
/// The options of `lines`: the scene's (less --style and --line-visibility) and its own.
void addLinesOptions(CLI::App* cmd, LinesOptions& o);
/// The scene `lines` renders: --lines auto made contour, suggestive, boundary, crease, the style the fill's.
SceneArgs linesSceneArgs(const LinesOptions& o);
int runCurvatureBench(const CurvatureBenchOptions& o, int threads);

/// The mesh found, read and made into a scene, with Embree line visibility when asked for.
struct LoadedScene {
  std::filesystem::path path;
  std::size_t triangles = 0;
  shading::Scene scene;
  shading::SceneOptions options; ///< what made it, the mesh's up axis and view resolved
  bool viewChosen = false;       ///< the view is the one --view auto chose
};
/// Refuses (nprt::Error, with the estimate) a mesh or render that would need more memory than
/// memoryBudget(); `framebuffers`: the images held at once (compare: 2); `imagePlugin`: the
/// command will open OpenImageIO (a format beyond PNG, the curvature legend's text).
LoadedScene loadScene(const SceneArgs& a, int framebuffers = 1, bool imagePlugin = false);

/// lines' work after loading: the drawing (kept in `drawing`), the file unless o.out is empty, and
/// the figures it prints.
nlohmann::ordered_json linesScene(const LinesOptions& o, LoadedScene& loaded, int threads,
                                  reference::LineDrawing& drawing);
/// compare's work after loading: the report (report.json's object, with its pixel list), the
/// files in o.out unless it is empty, the summary line on stderr; `status` 3 when a threshold failed.
nlohmann::ordered_json compareScene(const CompareOptions& o, LoadedScene& loaded, int threads, int& status);

/// --max-memory in bytes (main sets it; default: shading::availableMemory()); 0 = no limit.
std::uint64_t& memoryBudget();

/// The command line as given (main sets it), for the reports that name what made them.
std::string& commandLine();
/// Its arguments after `nprt`, unquoted.
std::vector<std::string>& commandArgs();
/// An argument as a shell reads it back: as is when plain, else in single quotes.
std::string shellQuoted(const std::string& a);

} // namespace nprt::app
