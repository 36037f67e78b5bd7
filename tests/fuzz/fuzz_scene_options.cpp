// libFuzzer harness for the scene options (tests/fuzz/README.md): the input is an argument list,
// one argument per line, given to `nprt render` through the command line's real parser
// (app/scene_args.cpp), then sceneOptions() and makeScene() on a small mesh with a boundary and a
// crease, and, for images of at most 64 x 64 pixels, a CPU render. A malformed value must end as
// a CLI11 parse error or an nprt::Error; anything else is a finding, as is a scene whose camera
// matrices are not finite or a render whose depth leaves [0, 1].

#include "scene_args.hpp"

#include "nprt/core/error.hpp"
#include "nprt/preprocess/mesh.hpp"
#include "nprt/shading/scene.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "fuzz_scene_options: %s\n", what);
  std::abort();
}

// An open box (five faces of a cube, two triangles each): boundaries, creases and silhouettes.
const nprt::preprocess::Mesh& openBox() {
  static const nprt::preprocess::Mesh mesh = [] {
    nprt::preprocess::Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    m.triangles = {{0, 2, 1}, {0, 3, 2}, {0, 1, 5}, {0, 5, 4}, {1, 2, 6},
                   {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
    m.inputFaces = m.triangles.size();
    m.source = "open box";
    return m;
  }();
  return mesh;
}

template <class M> bool finite(const M& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) return false;
  return true;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // CLI11 takes the arguments last first.
  std::vector<std::string> args;
  std::string current;
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == '\n') {
      args.push_back(current);
      current.clear();
    } else {
      current.push_back(static_cast<char>(data[i]));
    }
  }
  if (!current.empty()) args.push_back(current);
  args.insert(args.begin(), {"render", "--mesh", "box.off"});
  std::vector<std::string> reversed(args.rbegin(), args.rend());

  CLI::App app;
  nprt::app::SceneArgs sceneArgs;
  nprt::app::addSceneOptions(app.add_subcommand("render"), sceneArgs);
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError&) {
    return 0; // a usage error: `nprt` prints it and exits with 2
  }
  nprt::shading::Scene scene;
  try {
    scene = nprt::shading::makeScene(openBox(), nprt::app::sceneOptions(sceneArgs));
  } catch (const nprt::Error&) {
    return 0; // a malformed value, named
  }
  if (!finite(scene.camera.view) || !finite(scene.camera.projection)) finding("a camera matrix is not finite");
  if (scene.width * scene.height <= 64 * 64) {
    const nprt::raster::Framebuffer fb = nprt::shading::renderCpu(scene);
    for (int y = 0; y < fb.height(); ++y)
      for (int x = 0; x < fb.width(); ++x)
        if (const double z = fb.depth(x, y); !(z >= 0.0 && z <= 1.0)) finding("a depth outside [0, 1]");
  }
  return 0;
}
