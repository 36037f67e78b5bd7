// `nprt render`: one style, one backend, one image.

#include "commands.hpp"
#include "image_io.hpp"

#include "nprt/preprocess/mesh_io.hpp"
#include "nprt/reference/gl_context.hpp"
#include "nprt/reference/gl_renderer.hpp"
#include "nprt/reference/line_visibility.hpp"

#include <chrono>
#include <iostream>
#include <memory>

namespace nprt::app {

int runRender(const RenderOptions& o, int threads) {
  const LoadedScene loaded = loadScene(o.scene);
  const shading::Scene& scene = loaded.scene;
  const auto& path = loaded.path;
  std::unique_ptr<reference::GlContext> gl;
  if (o.backend == "gl") gl = std::make_unique<reference::GlContext>();
  const auto t0 = std::chrono::steady_clock::now();
  const raster::Framebuffer fb = gl ? reference::renderGl(*gl, scene) : shading::renderCpu(scene);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  writeImage(o.out, fb);
  std::cerr << "nprt: rendered " << path.string() << " (" << loaded.triangles << " triangles), style "
            << shading::styleName(scene.style) << ", " << scene.width << "x" << scene.height << ", backend "
            << o.backend << ", " << threads << " threads, " << ms << " ms -> " << o.out << '\n';
  return 0;
}

} // namespace nprt::app
