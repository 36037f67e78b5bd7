// Rasterizer benchmark: ms per frame of the horse (96,966 triangles) at 1920x1080, no culling, on
// 1 and all threads, for a depth-only pass, flat colour and normal shading, beside llvmpipe on the
// same scenes in the same run (its peer: LP_NUM_THREADS=0, i.e. one thread, and = all cores).
// Median of repeated frames after a warm-up; GL frames end with glFinish. llvmpipe runs in child
// processes, forked before this process starts any thread, since LP_NUM_THREADS is read once.
// Prints a Markdown table and writes it as JSON (--json FILE).
//
// Usage: nprt_bench_raster [--mesh FILE] [--frames N] [--json FILE]

#include "nprt/preprocess/mesh_io.hpp"
#include "nprt/reference/gl_context.hpp"
#include "nprt/reference/gl_renderer.hpp"
#include "nprt/shading/scene.hpp"

#include <nlohmann/json.hpp>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

using namespace nprt;

namespace {
double medianMs(int frames, const std::function<void()>& f) {
  f(); // warm-up
  std::vector<double> ms;
  for (int i = 0; i < frames; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

std::string cpuModel() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}
} // namespace

int main(int argc, char** argv) {
  std::string meshName = "horse", jsonPath, only;
  int frames = 15;
  bool noGl = false;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--mesh"))
      meshName = argv[i + 1];
    else if (!std::strcmp(argv[i], "--frames"))
      frames = std::max(1, std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--json"))
      jsonPath = argv[i + 1];
    else if (!std::strcmp(argv[i], "--pass"))
      only = argv[i + 1];
    else if (!std::strcmp(argv[i], "--gl"))
      noGl = !std::strcmp(argv[i + 1], "no");
  }
  const preprocess::Mesh mesh = preprocess::readMesh(preprocess::resolveMesh(meshName));
  const int maxThreads = static_cast<int>(std::thread::hardware_concurrency());
  struct Pass {
    const char* name;
    shading::Style style;
    bool colour;
  };
  const Pass passes[] = {{"depth-only", shading::Style::Flat, false},
                         {"flat", shading::Style::Flat, true},
                         {"normals", shading::Style::Normals, true},
                         {"three-tone", shading::Style::ThreeTone, true},
                         {"pencil", shading::Style::Pencil, true}};
  auto sceneFor = [&](const Pass& p) {
    shading::SceneOptions o;
    o.width = 1920, o.height = 1080;
    o.style = p.style;
    o.camera.up = shading::UpAxis::Z;
    o.camera.azimuthDeg = 90;
    shading::Scene scene = shading::makeScene(mesh, o);
    scene.state.colourWrite = p.colour;
    return scene;
  };

  // llvmpipe first, in children: "pass threads ms" lines back through a pipe.
  std::map<std::pair<std::string, int>, double> glMs;
  std::string glRenderer = "none";
  for (int threads : {1, maxThreads}) {
    if (noGl) break;
    int fd[2];
    if (pipe(fd) != 0) break;
    const pid_t pid = fork();
    if (pid == 0) {
      close(fd[0]);
      setenv("LP_NUM_THREADS", threads == 1 ? "0" : std::to_string(threads).c_str(), 1);
      setenv("LP_PERF", "no_rast_linear", 1);
      std::ostringstream out;
      try {
        reference::GlContext gl;
        out << "renderer " << gl.renderer() << "\n";
        for (const Pass& p : passes) {
          reference::GlTiming t{frames, 0};
          (void)reference::renderGl(gl, sceneFor(p), &t);
          out << p.name << " " << t.medianMs << "\n";
        }
      } catch (const std::exception& e) {
        out << "error " << e.what() << "\n";
      }
      const std::string s = out.str();
      (void)!write(fd[1], s.data(), s.size());
      _exit(0);
    }
    close(fd[1]);
    std::string text;
    char buf[4096];
    ssize_t n;
    while ((n = read(fd[0], buf, sizeof buf)) > 0) text.append(buf, static_cast<std::size_t>(n));
    close(fd[0]);
    waitpid(pid, nullptr, 0);
    std::istringstream in(text);
    std::string key;
    while (in >> key) {
      if (key == "renderer" || key == "error") {
        std::getline(in, glRenderer);
        glRenderer.erase(0, 1);
        if (key == "error") std::cerr << "llvmpipe: " << glRenderer << "\n";
      } else {
        double ms = 0;
        in >> ms;
        glMs[{key, threads}] = ms;
      }
    }
  }
  nlohmann::ordered_json report;
  report["machine"] = cpuModel();
  report["mesh"] = meshName;
  report["triangles"] = mesh.triangles.size();
  report["size"] = "1920x1080";
  report["frames"] = frames;
  std::cout << "nprt raster benchmark: " << meshName << " (" << mesh.triangles.size() << " triangles), 1920x1080, "
            << "no culling, median of " << frames << " frames, " << cpuModel() << "\n\n";
  std::cout << "peer: " << glRenderer << " (LP_NUM_THREADS=0 for 1 thread)\n\n";
  report["peer"] = glRenderer;
  std::cout << "| pass | threads | nprt CPU ms/frame | llvmpipe ms/frame | llvmpipe / nprt |\n|---|---|---|---|---|\n";
  for (const Pass& p : passes) {
    if (!only.empty() && only != p.name) continue;
    const shading::Scene scene = sceneFor(p);
    for (int threads : {1, maxThreads}) {
      tbb::task_arena arena(threads);
      raster::Framebuffer fb(scene.width, scene.height, raster::DepthFormat::D24, true);
      const double ms = medianMs(frames, [&] { arena.execute([&] { shading::renderCpu(scene, fb); }); });
      raster::DrawStats st;
      for (int f = 0; f < frames; ++f) arena.execute([&] { shading::renderCpu(scene, fb, nullptr, &st); });
      std::printf("  vertex %.2f setup %.2f raster %.2f | frags %.0f passed %.0f shaded %.0f setUp %.0f binned %.0f\n",
                  st.vertexMs / frames, st.setupMs / frames, st.rasterMs / frames, double(st.fragments) / frames,
                  double(st.depthPassed) / frames, double(st.shaded) / frames, double(st.setUp) / frames,
                  double(st.binned) / frames);
      const auto it = glMs.find({p.name, threads});
      const double gl = it == glMs.end() ? 0.0 : it->second;
      std::cout << "| " << p.name << " | " << threads << " | " << ms << " | " << (gl > 0 ? std::to_string(gl) : "-")
                << " | " << (gl > 0 ? std::to_string(gl / ms) : "-") << " |\n";
      report["results"].push_back({{"pass", p.name}, {"threads", threads}, {"cpu_ms", ms}, {"llvmpipe_ms", gl}});
    }
  }
  if (!jsonPath.empty()) std::ofstream(jsonPath) << report.dump(2) << '\n';
  return 0;
}
