// `nprt render`: one style, one backend, one image (many views: render_sweep.cpp).

#include "commands.hpp"
#include "gl_plugin.hpp"
#include "legend.hpp"
#include "nprt/imageio/image_io.hpp"

#include "nprt/preprocess/mesh_io.hpp"
#include "nprt/raster/simd.hpp"
#include "nprt/reference/line_visibility.hpp"
#include "nprt/shading/supersample.hpp"

#include "nprt/core/error.hpp"
#include "nprt/core/names.hpp"
#include "nprt/core/stages.hpp"

#include <chrono>
#include <iostream>
#include <memory>
#include <utility>

namespace nprt::app {

int runRender(const RenderOptions& o, int threads) {
  if (o.bitDepth == 16 && o.legend && o.scene.style == "curvature")
    throw UsageError("--bit-depth 16: the curvature legend is drawn at 8 bits (add --no-legend)");
  // Checked here, before anything is read; the sweep's azimuths follow the view the scene is given.
  if (!sweepOf(o, 0.0F).azimuths.empty()) return runRenderSweep(o, threads);
  const bool legend = o.legend && o.scene.style == "curvature";
  const LoadedScene loaded = loadScene(o.scene, 1, legend || imageio::needsImagePlugin(o.out) || !o.depthOut.empty());
  const shading::Scene& scene = loaded.scene;
  const auto& path = loaded.path;
  // Parsed first, so that a malformed value fails before the render.
  const std::pair<int, int> pixel = o.debugPixel.empty() ? std::pair{0, 0} : parsePixel(o.debugPixel);
  if (!o.debugPixel.empty() && (scene.supersample > 1 || scene.samples > 1))
    throw UsageError(std::string("--debug-pixel traces one sample a pixel: not with ") +
                     (scene.samples > 1 ? "--samples 4" : "--supersample"));
  if (!o.debugPixel.empty()) checkDebugPixel(scene, pixel.first, pixel.second); // before anything is written
  std::unique_ptr<GlBackend> gl;
  if (o.backend == shading::Backend::Gl) gl = std::make_unique<GlBackend>();
  const auto t0 = std::chrono::steady_clock::now();
  Stage stage("render");
  raster::Framebuffer samples =
      gl ? gl->render(scene)
         : shading::renderCpu(scene, o.debugPixel.empty() ? shading::PrimitiveIds::Drop : shading::PrimitiveIds::Keep);
  shading::straightenAlpha(samples, scene.samples, scene.background);
  std::vector<raster::Rgba16> wide; // --bit-depth 16: resolved from the samples before they are moved on
  if (o.bitDepth == 16) wide = shading::resolveSupersample16(samples, scene.supersample);
  const raster::Framebuffer fb = shading::resolveSupersample(std::move(samples), scene.supersample);
  stage.stop();
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (o.bitDepth == 16) {
    imageio::writeImage16(o.out, fb.width(), fb.height(), wide);
  } else if (shading::styleInfo(scene.style).curvature() && o.legend) { // the traced pixel is checked against fb
    imageio::writeImage(o.out, fb.width(), fb.height(), withCurvatureLegend(fb, scene));
  } else {
    imageio::writeImage(o.out, fb);
  }
  if (!o.depthOut.empty()) imageio::writeDepth(o.depthOut, fb);
  std::cerr << "nprt: rendered " << path.string() << " (" << loaded.triangles << " triangles), style "
            << shading::styleName(scene.style) << ", " << fb.width() << "x" << fb.height()
            << (scene.supersample > 1 ? " (" + std::to_string(scene.supersample) + "x" +
                                            std::to_string(scene.supersample) + " samples a pixel)"
                                      : std::string())
            << (scene.samples > 1 ? ", " + std::to_string(scene.samples) + "x multisampled" : std::string())
            << ", backend " << nameOf(o.backend)
            << (o.backend == shading::Backend::Cpu ? std::string(" (") + std::string(raster::simdName()) + ")"
                                                   : std::string())
            << ", " << threads << " threads, " << ms << " ms"
            << (loaded.viewChosen ? ", view " + viewText(loaded.options.camera) + " (auto)" : std::string()) << " -> "
            << o.out << '\n';
  if (o.debugPixel.empty()) return 0;
  // The trace is the CPU pipeline's; with --backend gl, GL's pixel is printed beside it.
  const int status = debugPixel(scene, gl ? shading::renderCpu(scene) : fb, pixel.first, pixel.second);
  if (gl) {
    const raster::Rgba8 c = fb.colours()[fb.index(pixel.first, scene.height - 1 - pixel.second)];
    std::cout << "gl: colour (" << int(c[0]) << ", " << int(c[1]) << ", " << int(c[2]) << ", " << int(c[3]) << ")\n";
  }
  return status;
}

} // namespace nprt::app
