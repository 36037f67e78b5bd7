// `nprt curvature-bench`: the curvature study (study/curvature_study.hpp: every estimator
// configuration against exact curvature, CGAL's jet fitting as the peer) run and written out:
// results.csv, results.json, then table.md and the plots (error_vs_edge, error_vs_edge_jittered,
// error_vs_noise, speed, each .png and .svg, drawn by matplotlib: python/nprt/plots.py) from
// results.json as written, and horse_pencil_estimators.png (the pencil style with each estimator's T1, side
// by side).

#include "commands.hpp"
#include "nprt/imageio/image_io.hpp"
#include "system_info.hpp"

#include "nprt/core/allocator.hpp"
#include "nprt/core/error.hpp"
#include "nprt/core/progress.hpp"
#include "nprt/preprocess/mesh_io.hpp"
#include "nprt/study/curvature_study.hpp"
#include "nprt/study/montage.hpp"

#include <algorithm>
#include <cstdlib>
#include <iostream>

namespace nprt::app {

namespace {
using namespace preprocess;

// The configurations the montage shows: one of each estimator (Rusinkiewicz with Max's weights).
bool inMontage(const study::Configuration& e) {
  return e.label != "rusinkiewicz2004 (area)" && e.label != "rusinkiewicz2004 (angle)";
}

// The horse in the pencil style with each estimator's T1 (the visual consequence of the choice).
void writeHorseMontage(const std::filesystem::path& path, const std::vector<study::Configuration>& est, bool quick,
                       Progress& progress) {
  SceneArgs a;
  a.mesh = "horse";
  a.up = "z";
  a.view = "90,10";
  a.style = "pencil";
  a.distance = 1.5F; // the torso, where the strokes' directions show
  a.width = quick ? 240 : 480;
  a.height = quick ? 180 : 360;
  try {
    (void)resolveMesh(a.mesh);
  } catch (const Error&) {
    std::cerr << "nprt: curvature-bench: no horse mesh found (NPRT_MODEL_PATH); the side-by-side renders are skipped\n";
    return;
  }
  std::vector<raster::Framebuffer> images;
  std::vector<std::string> labels;
  for (const study::Configuration& e : est) {
    if (!inMontage(e)) continue;
    a.estimator.name = e.name;
    a.estimator.normals = normalWeightingName(e.options.normals);
    a.estimator.rings = e.options.rings;
    a.estimator.degree = e.options.degree;
    images.push_back(shading::renderCpu(loadScene(a).scene));
    labels.push_back(e.label);
    progress.step("the horse with " + e.label);
  }
  std::vector<study::Tile> tiles;
  for (std::size_t k = 0; k < images.size(); ++k) tiles.push_back({labels[k], &images[k]});
  study::writeMontage(
      path,
      "Pencil style, strokes along each estimator's T1 (horse, CPU renderer, view 90,10, distance 1.5, " +
          std::to_string(a.width) + "x" + std::to_string(a.height) + ")",
      tiles, 4);
}
// The plots, by matplotlib from results.json (python/nprt/plots.py, Debian's python3-matplotlib).
void drawPlots(const std::filesystem::path& dir, const std::string& machine) {
  const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string command = python + " " + shellQuoted(NPRT_SOURCE_DIR "/python/nprt/plots.py") + " curvature " +
                              shellQuoted(dir.string()) + " --machine " + shellQuoted(machine);
  if (std::system(command.c_str()) != 0)
    std::cerr << "nprt: warning: the plots were not drawn (" << command
              << " failed; scripts/setup installs python3-matplotlib)\n";
}
} // namespace

int runCurvatureBench(const CurvatureBenchOptions& o, int threads) {
  nprt::keepFreedHeap(); // the study times repeated estimates: their arrays reused, not faulted in afresh
  const std::vector<study::Configuration>& est = study::configurations();
  const auto montage = static_cast<std::size_t>(std::count_if(est.begin(), est.end(), inMontage));
  Progress progress("nprt: curvature-bench", study::stepCount(o.quick) + montage);
  const std::vector<study::Row> rows =
      study::run(o.quick, threads, [&](const std::string& what) { progress.step("meshes: " + what); });

  const std::filesystem::path dir = o.out;
  imageio::writeText(dir / "results.csv", study::toCsv(rows));
  imageio::writeText(dir / "results.json", study::toJson(rows));
  // Everything below is made from results.json as written, as anyone re-plotting it would.
  const std::vector<study::Row> read = study::readJson(dir / "results.json");
  drawPlots(dir, cpuModel() + ", " + study::threadsLabel(threads));
  writeHorseMontage(dir / "horse_pencil_estimators.png", est, o.quick, progress);
  const std::string md = study::tableMarkdown(read, cpuModel(), threads, o.quick);
  imageio::writeText(dir / "table.md", md);
  std::cout << md;
  return 0;
}

} // namespace nprt::app
