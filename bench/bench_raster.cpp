// Rasterizer benchmark: ms per frame of the horse (96,966 triangles) at 1920x1080, no culling, on
// 1 and all threads, for a depth-only pass, flat colour and normal shading. Median of repeated
// frames after a warm-up. Prints a table and writes it as JSON (--json FILE).
//
// Usage: nprt_bench_raster [--mesh FILE] [--frames N] [--json FILE]

#include "nprt/preprocess/mesh_io.hpp"
#include "nprt/shading/scene.hpp"

#include <nlohmann/json.hpp>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <thread>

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
  std::string meshName = "horse", jsonPath;
  int frames = 15;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--mesh"))
      meshName = argv[i + 1];
    else if (!std::strcmp(argv[i], "--frames"))
      frames = std::max(1, std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--json"))
      jsonPath = argv[i + 1];
  }
  const preprocess::Mesh mesh = preprocess::readMesh(preprocess::resolveMesh(meshName));
  const int maxThreads = static_cast<int>(std::thread::hardware_concurrency());
  nlohmann::ordered_json report;
  report["machine"] = cpuModel();
  report["mesh"] = meshName;
  report["triangles"] = mesh.triangles.size();
  report["size"] = "1920x1080";
  report["frames"] = frames;
  std::cout << "nprt raster benchmark: " << meshName << " (" << mesh.triangles.size() << " triangles), 1920x1080, "
            << "no culling, median of " << frames << " frames, " << cpuModel() << "\n\n";
  std::cout << "| pass | threads | CPU ms/frame |\n|---|---|---|\n";
  struct Pass {
    const char* name;
    shading::Style style;
    bool colour;
  };
  for (const Pass& p : {Pass{"depth-only", shading::Style::Flat, false}, Pass{"flat", shading::Style::Flat, true},
                        Pass{"normals", shading::Style::Normals, true}}) {
    shading::SceneOptions o;
    o.width = 1920, o.height = 1080;
    o.style = p.style;
    o.camera.up = shading::UpAxis::Z;
    o.camera.azimuthDeg = 90;
    shading::Scene scene = shading::makeScene(mesh, o);
    scene.state.colourWrite = p.colour;
    for (int threads : {1, maxThreads}) {
      tbb::task_arena arena(threads);
      raster::Framebuffer fb(o.width, o.height, raster::DepthFormat::D24, true);
      const double ms = medianMs(frames, [&] { arena.execute([&] { shading::renderCpu(scene, fb); }); });
      std::cout << "| " << p.name << " | " << threads << " | " << ms << " |\n";
      report["results"].push_back({{"pass", p.name}, {"threads", threads}, {"cpu_ms", ms}});
    }
  }
  if (!jsonPath.empty()) std::ofstream(jsonPath) << report.dump(2) << '\n';
  return 0;
}
