// `nprt view`: the interactive viewer (viewer/), started with `nprt render`'s scene options.

#include "commands.hpp"
#include "gl_plugin.hpp"

#include "nprt/core/error.hpp"
#include "nprt/preprocess/mesh_io.hpp"
#include "nprt/viewer/viewer.hpp"

namespace nprt::app {

int runView(const ViewOptions& o, int threads) {
  viewer::ViewerOptions v;
  v.scene = sceneOptions(o.scene);
  if (v.scene.supersample != 1)
    throw UsageError("--supersample: the viewer renders at the window's size (--samples 4 multisamples)");
  v.mesh = preprocess::resolveMesh(o.scene.mesh);
  applySidecar(o.scene, v.mesh, v.scene);
  v.embreeLines = o.scene.lineVisibility == LineVisibility::Embree;
  v.backend = o.backend;
  v.replay = o.replay, v.record = o.record, v.frames = o.frames, v.outDir = o.outDir;
  v.threads = threads;
  return runViewerPlugin(v);
}

} // namespace nprt::app
