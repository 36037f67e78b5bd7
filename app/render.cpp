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
  const shading::SceneOptions so = sceneOptions(o.scene);
  const auto path = preprocess::resolveMesh(o.scene.mesh);
  const preprocess::Mesh mesh = preprocess::readMesh(path);
  shading::Scene scene = shading::makeScene(mesh, so);
  if (o.scene.lineVisibility == "embree") (void)reference::applyEmbreeLineVisibility(scene);
  std::unique_ptr<reference::GlContext> gl;
  if (o.backend == "gl") gl = std::make_unique<reference::GlContext>();
  const auto t0 = std::chrono::steady_clock::now();
  const raster::Framebuffer fb = gl ? reference::renderGl(*gl, scene) : shading::renderCpu(scene);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  writeImage(o.out, fb);
  std::cerr << "nprt: rendered " << path.string() << " (" << mesh.triangles.size() << " triangles), style "
            << shading::styleName(scene.style) << ", " << scene.width << "x" << scene.height << ", backend "
            << o.backend << ", " << threads << " threads, " << ms << " ms -> " << o.out << '\n';
  return 0;
}

} // namespace nprt::app
