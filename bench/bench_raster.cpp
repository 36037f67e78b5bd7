// nprt_bench_raster: the CPU rasterizer's frame time beside llvmpipe's, measured in the same run.
//
// The horse (96,966 triangles) at 1920x1080 from the side, for the passes depth-only, flat,
// normals, three-tone, pencil and pencil+lines (the view's line extraction included: silhouettes
// for the eye, as a viewer pays it; preprocessing excluded), culling off and on, on 1 and all
// threads; llvmpipe renders the same scenes (shading::Scene) in child processes, forked before
// this process starts a thread (LP_NUM_THREADS is read once), with its default texture path and
// with GALLIVM_PERF=no_aos_sampling (the exact one the cross-check uses). Then, for the CPU
// pipeline: the stage breakdown at one thread, throughput, the scene's preprocessing per stage,
// the limit on paper (bytes, texel fetches, flops; the machine's measured memory bandwidth), and
// with --curves the frame time against triangle count (the horse subdivided) and resolution.
// Frame times are medians of --frames frames after a warm-up; GL frames end with glFinish.
// Markdown on stdout; --json FILE keeps every number (python/nprt/plots.py draws the curves).

#include "nprt/preprocess/connectivity.hpp"
#include "nprt/preprocess/curvature.hpp"
#include "nprt/preprocess/feature_edges.hpp"
#include "nprt/preprocess/hatch_coordinates.hpp"
#include "nprt/preprocess/mesh_io.hpp"
#include "nprt/preprocess/normals.hpp"
#include "nprt/raster/setup.hpp"
#include "nprt/raster/simd.hpp"
#include "nprt/reference/embree_visibility.hpp"
#include "nprt/reference/gl_context.hpp"
#include "nprt/reference/gl_renderer.hpp"
#include "nprt/reference/line_visibility.hpp"
#include "nprt/shading/scene.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

using namespace nprt;
using Json = nlohmann::ordered_json;

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

double medianMs(int frames, const std::function<void()>& f) {
  f(); // warm-up
  std::vector<double> ms;
  for (int i = 0; i < frames; ++i) {
    const auto t0 = Clock::now();
    f();
    ms.push_back(msSince(t0));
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

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

struct Pass {
  std::string name;
  shading::Style style;
  bool colour, lines;
};

const std::vector<Pass>& allPasses() {
  static const std::vector<Pass> p = {
      {"depth-only", shading::Style::Flat, false, false},    {"flat", shading::Style::Flat, true, false},
      {"normals", shading::Style::Normals, true, false},     {"three-tone", shading::Style::ThreeTone, true, false},
      {"pencil", shading::Style::Pencil, true, false},       {"pencil+lines", shading::Style::Pencil, true, true},
      {"pencil-tam", shading::Style::PencilTam, true, false}};
  return p;
}

struct Setting {
  int width, height;
  raster::CullMode cull;
  int samples = 1; ///< multisampling (SceneOptions::samples)
};

shading::Scene sceneFor(const preprocess::Mesh& mesh, const Pass& p, const Setting& s) {
  shading::SceneOptions o;
  o.width = s.width, o.height = s.height;
  o.style = p.style;
  o.hatching = shading::Hatching::Report; // "pencil" is the report's method; "pencil-tam" names its style
  o.cull = s.cull;
  o.samples = s.samples;
  o.camera.up = shading::UpAxis::Z;
  o.camera.azimuthDeg = 90, o.camera.elevationDeg = 10;
  if (p.lines) o.lines = shading::featureEdgeLines();
  shading::Scene scene = shading::makeScene(mesh, o);
  scene.state.colourWrite = p.colour;
  return scene;
}

/// Every vertex of every triangle once, edges split at their midpoints (1 triangle -> 4).
preprocess::Mesh subdivide(const preprocess::Mesh& m) {
  preprocess::Mesh out;
  out.positions = m.positions;
  std::map<std::pair<preprocess::Index, preprocess::Index>, preprocess::Index> mid;
  auto midpoint = [&](preprocess::Index a, preprocess::Index b) {
    const auto key = std::minmax(a, b);
    auto [it, fresh] = mid.try_emplace({key.first, key.second}, static_cast<preprocess::Index>(out.positions.size()));
    if (fresh) out.positions.push_back(0.5F * (m.positions[a] + m.positions[b]));
    return it->second;
  };
  for (const auto& t : m.triangles) {
    const preprocess::Index ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
    out.triangles.push_back({t[0], ab, ca});
    out.triangles.push_back({ab, t[1], bc});
    out.triangles.push_back({ca, bc, t[2]});
    out.triangles.push_back({ab, bc, ca});
  }
  return out;
}

/// Sustained write and read bandwidth over a 512 MiB buffer, GB/s: the best of three passes.
std::pair<double, double> memoryBandwidth(int threads) {
  static std::vector<std::uint64_t> buf(std::size_t{64} << 20);
  tbb::task_arena arena(threads);
  std::atomic<std::uint64_t> sink{0};
  auto best = [&](auto&& block) {
    double ms = 1e9;
    for (int rep = 0; rep < 3; ++rep) {
      const auto t0 = Clock::now();
      arena.execute(
          [&] { tbb::parallel_for(tbb::blocked_range<std::size_t>(0, buf.size(), std::size_t{1} << 16), block); });
      ms = std::min(ms, msSince(t0));
    }
    return static_cast<double>(buf.size() * sizeof(buf[0])) / (ms * 1e6);
  };
  const double write = best([&](const tbb::blocked_range<std::size_t>& r) {
    std::fill(buf.begin() + static_cast<std::ptrdiff_t>(r.begin()), buf.begin() + static_cast<std::ptrdiff_t>(r.end()),
              r.begin());
  });
  const double read = best([&](const tbb::blocked_range<std::size_t>& r) {
    std::uint64_t s = 0;
    for (std::size_t i = r.begin(); i != r.end(); ++i) s += buf[i];
    sink += s;
  });
  return {write, read};
}

std::string key(const Pass& p, const Setting& s) {
  return p.name + "/" + std::to_string(int(s.cull)) + "/" + std::to_string(s.width) + "x" + std::to_string(s.height) +
         (s.samples > 1 ? "/s" + std::to_string(s.samples) : std::string());
}

/// llvmpipe's median ms per (pass, cull, size, samples) in a child process: LP_NUM_THREADS and GALLIVM_PERF
/// are read once per process, so each setting gets its own.
std::map<std::string, double> llvmpipeRun(const preprocess::Mesh& mesh, const std::vector<Pass>& passes,
                                          const std::vector<Setting>& settings, int threads, const char* gallivm,
                                          int frames, std::string& renderer) {
  std::map<std::string, double> out;
  int fd[2];
  if (pipe(fd) != 0) return out;
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    setenv("LP_NUM_THREADS", threads == 1 ? "0" : std::to_string(threads).c_str(), 1);
    setenv("LP_PERF", "no_rast_linear", 1);
    if (*gallivm)
      setenv("GALLIVM_PERF", gallivm, 1);
    else
      unsetenv("GALLIVM_PERF");
    std::ostringstream o;
    try {
      reference::GlContext gl;
      o << "renderer " << gl.renderer() << "\n";
      // A first frame untimed: llvmpipe compiles its shaders and starts its threads on it.
      if (!settings.empty() && !passes.empty()) (void)reference::renderGl(gl, sceneFor(mesh, passes[0], settings[0]));
      for (const Setting& s : settings)
        for (const Pass& p : passes) {
          reference::GlTiming t{frames, 0};
          (void)reference::renderGl(gl, sceneFor(mesh, p, s), &t);
          o << key(p, s) << " " << t.medianMs << "\n";
        }
    } catch (const std::exception& e) {
      o << "error " << e.what() << "\n";
    }
    const std::string text = o.str();
    (void)!write(fd[1], text.data(), text.size());
    _exit(0);
  }
  close(fd[1]);
  std::string text;
  char b[4096];
  ssize_t n;
  while ((n = read(fd[0], b, sizeof b)) > 0) text.append(b, static_cast<std::size_t>(n));
  close(fd[0]);
  waitpid(pid, nullptr, 0);
  std::istringstream in(text);
  std::string key;
  while (in >> key) {
    if (key == "renderer" || key == "error") {
      std::string rest;
      std::getline(in, rest);
      if (key == "error")
        std::cerr << "llvmpipe: " << rest << "\n";
      else
        renderer = rest.substr(1);
    } else {
      in >> out[key];
    }
  }
  return out;
}

/// One CPU frame of a pass: the render, and for pass+lines the view's line extraction first.
void cpuFrame(shading::Scene& scene, raster::Framebuffer& fb, const Pass& p, raster::DrawStats* stats) {
  if (p.lines) shading::updateLines(scene);
  shading::renderCpu(scene, fb, nullptr, stats);
}

/// The bench's settings (its command line) and what follows from them.
struct Bench {
  std::string meshName = "horse", jsonPath, size = "1920x1080", passList, sampleList = "1";
  int frames = 15, maxThreads = static_cast<int>(std::thread::hardware_concurrency()), subdivisions = 0;
  int breakdownThreads = 1;
  bool curves = false, noGl = false;
  int w = 0, h = 0;
  std::vector<Pass> passes;
  preprocess::Mesh mesh;
  std::vector<int> threadCounts;
  std::vector<Setting> settings;
  std::vector<preprocess::Mesh> levels; ///< the curves' triangle counts: the mesh subdivided
  std::vector<std::pair<int, int>> resolutions = {{512, 512},   {1024, 768},  {1280, 720},
                                                  {1920, 1080}, {2560, 1440}, {3840, 2160}};
  std::map<std::string, std::map<std::string, double>> gl; ///< "<threads>/<gallivm>" -> key -> ms
  std::string glRenderer = "none";
  Json report;
  double bwWriteN = 0;

  struct StageRow {
    std::string pass;
    int samples = 1;
    std::string label() const { return samples > 1 ? pass + " (" + std::to_string(samples) + " samples)" : pass; }
    raster::DrawStats stats;
    double ms = 0, linesMs = 0;
    std::size_t pixels = 0, setupBytes = 0, vertexBytes = 0;
  };
  std::deque<StageRow> stages; // DrawStats holds atomics: built in place

  void addOptions(CLI::App& app) {
    app.add_option("--mesh", meshName, "mesh file, or a name looked up in NPRT_MODEL_PATH (up axis z)")
        ->capture_default_str();
    app.add_option("--size", size, "WxH of the frames")->capture_default_str();
    app.add_option("--frames", frames, "frames per median (after one warm-up)")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    app.add_option("--threads", maxThreads, "the most threads (runs 1 and this)")
        ->check(CLI::Range(1, 256))
        ->capture_default_str();
    app.add_option("--passes", passList, "comma list of passes (default: all seven)");
    app.add_option("--samples", sampleList, "comma list of sample counts, 1 and 4 (4: multisampled, resolved)")
        ->capture_default_str();
    app.add_option("--subdivide", subdivisions,
                   "split every triangle in 4 this many times first (2: the horse's 1.55 M)")
        ->check(CLI::Range(0, 4))
        ->capture_default_str();
    app.add_option("--breakdown-threads", breakdownThreads,
                   "threads of the stage breakdown (its vertex and setup columns are wall times, the "
                   "rasterization's parts are summed over the threads)")
        ->check(CLI::Range(1, 256))
        ->capture_default_str();
    app.add_flag("--curves", curves, "also ms vs triangles (subdivided mesh) and vs resolution");
    app.add_flag("--no-gl", noGl, "skip llvmpipe");
    app.add_option("--json", jsonPath, "write every number as JSON");
    app.footer("Examples:\n  nprt_bench_raster --frames 21 --json docs/bench.json\n  nprt_bench_raster --passes pencil "
               "--no-gl --threads 2\n  scripts/bench   # docs/bench.md and docs/guides/speed.md's table");
  }

  /// The settings checked and what follows from them; false (with the error printed) when bad.
  bool prepare() {
    if (std::sscanf(size.c_str(), "%dx%d", &w, &h) != 2 || w < 1 || h < 1 || w > 8192 || h > 8192) {
      std::cerr << "nprt_bench_raster: error: --size: expected WxH, found '" << size << "'\n";
      return false;
    }
    for (const Pass& p : allPasses())
      if (passList.empty() || ("," + passList + ",").find("," + p.name + ",") != std::string::npos) passes.push_back(p);
    if (passes.empty()) {
      std::cerr
          << "nprt_bench_raster: error: --passes: none of depth-only, flat, normals, three-tone, pencil, pencil-tam, "
             "pencil+lines\n";
      return false;
    }
    mesh = preprocess::readMesh(preprocess::resolveMesh(meshName));
    for (int k = 0; k < subdivisions; ++k) mesh = subdivide(mesh);
    threadCounts = maxThreads > 1 ? std::vector<int>{1, maxThreads} : std::vector<int>{1};
    for (const std::string& n : {std::string("1"), std::string("4")})
      if (("," + sampleList + ",").find("," + n + ",") != std::string::npos)
        for (const raster::CullMode c : {raster::CullMode::None, raster::CullMode::Back})
          settings.push_back({w, h, c, std::stoi(n)});
    if (settings.empty()) {
      std::cerr << "nprt_bench_raster: error: --samples: expected a comma list of 1 and 4, found '" << sampleList
                << "'\n";
      return false;
    }
    // Curves: triangle counts (the mesh subdivided) and resolutions, pencil and flat, all threads.
    levels = {mesh};
    if (curves)
      while (levels.back().triangles.size() < 1'000'000) levels.push_back(subdivide(levels.back()));
    return true;
  }

  /// llvmpipe's frames, in children (first: no thread of ours exists yet).
  void runLlvmpipe() {
    if (!noGl) {
      for (int t : threadCounts)
        for (const char* g : {"", "no_aos_sampling"})
          gl[std::to_string(t) + "/" + g] = llvmpipeRun(mesh, passes, settings, t, g, frames, glRenderer);
      if (curves) {
        const std::vector<Pass> pencil = {allPasses()[4]};
        for (std::size_t l = 1; l < levels.size(); ++l)
          for (auto& [k, v] :
               llvmpipeRun(levels[l], pencil, {settings[0]}, maxThreads, "", std::max(3, frames / 3), glRenderer))
            gl["curve/" + std::to_string(l)][k] = v;
        std::vector<Setting> res;
        for (auto [rw, rh] : resolutions) res.push_back({rw, rh, raster::CullMode::None});
        for (auto& [k, v] : llvmpipeRun(mesh, pencil, res, maxThreads, "", std::max(3, frames / 3), glRenderer))
          gl["curve/res"][k] = v;
      }
    }
  }

  double glMs(int threads, const char* g, const std::string& k) {
    const auto& m = gl[std::to_string(threads) + "/" + g];
    const auto it = m.find(k);
    return it == m.end() ? 0.0 : it->second;
  }

  /// The report's header: the machine, the mesh, the settings, the peer.
  void printHeader() {
    report["machine"] = {{"cpu", cpuModel()}, {"cores", std::thread::hardware_concurrency()}};
    report["mesh"] = meshName;
    report["subdivisions"] = subdivisions;
    report["triangles"] = mesh.triangles.size();
    report["size"] = size;
    report["frames"] = frames;
    report["breakdown_threads"] = breakdownThreads;
    report["peer"] = glRenderer;
    report["simd"] = std::string(raster::simdName());
    const auto [bwWrite1, bwRead1] = memoryBandwidth(1);
    const auto [bwWriteAll, bwReadN] = memoryBandwidth(maxThreads);
    bwWriteN = bwWriteAll;
    report["memory_gb_s"] = {
        {"write_1", bwWrite1}, {"read_1", bwRead1}, {"write_all", bwWriteN}, {"read_all", bwReadN}};

    std::cout << "nprt raster benchmark: " << meshName
              << (subdivisions ? " subdivided " + std::to_string(subdivisions) + " times" : std::string()) << " ("
              << mesh.triangles.size() << " triangles), " << size << ", side view, median of " << frames
              << " frames\n\n"
              << "machine: " << cpuModel() << ", " << std::thread::hardware_concurrency() << " cores; memory "
              << fmt("%.1f", bwWrite1) << " GB/s write, " << fmt("%.1f", bwRead1) << " GB/s read on 1 thread, "
              << fmt("%.1f", bwWriteN) << " / " << fmt("%.1f", bwReadN) << " on " << maxThreads << "\n"
              << "nprt: CPU backend, " << raster::simdName() << " path\n"
              << "peer: " << glRenderer
              << " (LP_NUM_THREADS=0 for 1 thread; LP_PERF=no_rast_linear; default texture path, and "
                 "GALLIVM_PERF=no_aos_sampling)\n\n";
  }

  /// The main table: nprt and llvmpipe per pass, cull mode and thread count; and the stage
  /// breakdown's frames.
  void mainTable() {
    std::cout << "| pass | cull | samples | threads | nprt ms | llvmpipe ms | llvmpipe no_aos ms | llvmpipe / nprt |\n"
                 "|---|---|---|---|---|---|---|---|\n";
    for (const Setting& s : settings)
      for (const Pass& p : passes) {
        shading::Scene scene = sceneFor(mesh, p, s);
        raster::Framebuffer fb(scene.width, scene.height, raster::DepthFormat::D24, true);
        for (int t : threadCounts) {
          tbb::task_arena arena(t);
          const double ms = medianMs(frames, [&] { arena.execute([&] { cpuFrame(scene, fb, p, nullptr); }); });
          const double def = glMs(t, "", key(p, s)), noAos = glMs(t, "no_aos_sampling", key(p, s));
          std::cout << "| " << p.name << " | " << (s.cull == raster::CullMode::Back ? "back" : "none") << " | "
                    << s.samples << " | " << t << " | " << fmt("%.2f", ms) << " | "
                    << (def > 0 ? fmt("%.2f", def) : "-") << " | " << (noAos > 0 ? fmt("%.2f", noAos) : "-") << " | "
                    << (def > 0 ? fmt("%.2f", def / ms) : "-") << " |\n";
          Json row = {
              {"pass", p.name}, {"threads", t}, {"cpu_ms", ms}, {"llvmpipe_ms", def}, {"llvmpipe_no_aos_ms", noAos}};
          if (s.cull == raster::CullMode::Back) row["cull"] = "back";
          if (s.samples > 1) row["samples"] = s.samples;
          report["results"].push_back(row);
        }
        if (s.cull != raster::CullMode::None) continue;
        // The stage breakdown, at one thread unless --breakdown-threads says otherwise.
        tbb::task_arena one(breakdownThreads);
        StageRow& r = stages.emplace_back();
        r.pass = p.name, r.samples = s.samples;
        r.pixels = static_cast<std::size_t>(scene.width) * scene.height;
        for (int f = 0; f < frames; ++f)
          one.execute([&] {
            const auto t0 = Clock::now();
            if (p.lines) shading::updateLines(scene);
            r.linesMs += msSince(t0);
            shading::renderCpu(scene, fb, nullptr, &r.stats);
            r.ms += msSince(t0);
          });
        r.linesMs /= frames, r.ms /= frames;
        const bool tam = p.style == shading::Style::PencilTam, pencil = p.style == shading::Style::Pencil;
        // Per record, written and read back: its coverage half and its interpolation line (setup.hpp);
        // a deferred record (all but the clipped triangles') has no planes.
        constexpr std::size_t kRecordBytes = 3 * 64;
        static_assert(sizeof(raster::SetupTriangle<12>) == kRecordBytes);
        r.setupBytes = kRecordBytes * r.stats.setUp / static_cast<std::size_t>(frames);
        // The vertex stage's output: per vertex, or for a hatching style per mesh vertex (the corners
        // share them; draw.hpp).
        const std::size_t varyings = tam ? 15 : pencil ? 12 : 6;
        const std::size_t vertices = scene.meshPositions.empty() ? scene.positions.size() : scene.meshPositions.size();
        r.vertexBytes = (16 + 4 * varyings + sizeof(raster::ProjectedVertex) + 4) * vertices;
      }
  }

  /// Stage breakdown and throughput.
  void printStages() {
    std::cout << "\nStage breakdown at " << breakdownThreads << (breakdownThreads == 1 ? " thread" : " threads")
              << ", mean ms per frame (clear, coverage+depth, planes and shading are the rasterization stage's parts, "
                 "timed per tile"
              << (breakdownThreads == 1 ? "" : " and summed over the threads; vertex, setup and frame are wall times")
              << "):\n\n"
                 "| pass | view lines | vertex | clip+setup+bin | clear | coverage+depth | planes | shading | frame | "
                 "Mtriangles/s | Mfragments/s | shaded / pixel | shaded / depth-passed |\n"
                 "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (StageRow& r : stages) {
      const double n = frames, st = static_cast<double>(r.stats.setUp) / n, frags = double(r.stats.fragments) / n;
      const double shaded = double(r.stats.shaded) / n;
      const double clear = double(r.stats.clearNs) / n / 1e6, cov = double(r.stats.coverageNs) / n / 1e6,
                   planes = double(r.stats.planesNs) / n / 1e6, shade = double(r.stats.shadingNs) / n / 1e6;
      std::cout << "| " << r.label() << " | " << fmt("%.2f", r.linesMs) << " | " << fmt("%.2f", r.stats.vertexMs / n)
                << " | " << fmt("%.2f", r.stats.setupMs / n) << " | " << fmt("%.2f", clear) << " | " << fmt("%.2f", cov)
                << " | " << fmt("%.2f", planes) << " | " << fmt("%.2f", shade) << " | " << fmt("%.2f", r.ms) << " | "
                << fmt("%.1f", double(r.stats.primitives) / n / (r.ms * 1e3)) << " | "
                << fmt("%.1f", frags / (r.ms * 1e3)) << " | " << fmt("%.3f", shaded / double(r.pixels)) << " | "
                << fmt("%.2f", shaded / std::max(1.0, double(r.stats.depthPassed) / n)) << " |\n";
      report["stages"].push_back({{"pass", r.label()},
                                  {"lines_ms", r.linesMs},
                                  {"vertex_ms", r.stats.vertexMs / n},
                                  {"setup_ms", r.stats.setupMs / n},
                                  {"clear_ms", clear},
                                  {"coverage_ms", cov},
                                  {"planes_ms", planes},
                                  {"shading_ms", shade},
                                  {"frame_ms", r.ms},
                                  {"primitives", double(r.stats.primitives) / n},
                                  {"set_up", st},
                                  {"fragments", frags},
                                  {"depth_passed", double(r.stats.depthPassed) / n},
                                  {"shaded", shaded},
                                  {"setup_bytes", r.setupBytes},
                                  {"vertex_bytes", r.vertexBytes}});
    }
  }

  /// The limit on paper.
  void printOnPaper() {
    std::cout << "\nOn paper (per frame; the bandwidth figures above are this machine's):\n\n"
                 "| pass | framebuffer bytes | setup records bytes | vertex bytes | at write bandwidth, all threads | "
                 "texel fetches / shaded | flops / shaded (counted in the source) |\n|---|---|---|---|---|---|---|\n";
    for (const StageRow& r : stages) {
      // RGBA8 + D24 + primitive id, each once a sample
      const double fbBytes = 12.0 * static_cast<double>(r.pixels) * r.samples;
      const double total = fbBytes + 2.0 * double(r.setupBytes) + 2.0 * double(r.vertexBytes); // written and read back
      const bool pencil = r.pass.rfind("pencil", 0) == 0;
      // Interpolation: 24 + 4 per varying (visibility.hpp, interpolate); colour conversion 16.
      // Styles: flat 0, normals 15, three-tone 30, pencil 30 + 3 x 62 per trilinear sample.
      const int varyings = pencil ? 12 : 6;
      const int style = r.pass == "flat"         ? 0
                        : r.pass == "normals"    ? 15
                        : r.pass == "three-tone" ? 30
                        : pencil                 ? 216
                                                 : 0;
      const int flops = r.pass == "depth-only" ? 0 : 24 + 4 * varyings + 16 + style;
      // Trilinear samples of 8 texels, three per fragment; the tonal art map's one where the face
      // has one chart (styles.glsl's tamFragment), three elsewhere.
      const std::string fetches = r.pass.rfind("pencil-tam", 0) == 0 ? "8-24" : pencil ? "24" : "0";
      std::cout << "| " << r.label() << " | " << fmt("%.1f MB", fbBytes / 1e6) << " | "
                << fmt("%.1f MB", double(r.setupBytes) / 1e6) << " | " << fmt("%.1f MB", double(r.vertexBytes) / 1e6)
                << " | " << fmt("%.2f ms", total / (bwWriteN * 1e6)) << " | " << fetches << " | " << flops << " |\n";
    }
  }

  /// Preprocessing per stage (once per mesh, or per estimator; the viewer pays it on a mesh change).
  void preprocessing() {
    {
      const auto t0 = Clock::now();
      preprocess::Mesh m = preprocess::readMesh(preprocess::resolveMesh(meshName));
      const double load = msSince(t0);
      for (int k = 0; k < subdivisions; ++k) m = subdivide(m); // not timed: the bench's own mesh
      auto t = Clock::now();
      const auto pos = preprocess::applyNormalisation(m.positions, preprocess::unitSphereNormalisation(m.positions));
      const preprocess::Connectivity conn(pos.size(), m.triangles);
      const double connectivity = msSince(t);
      t = Clock::now();
      const auto normals = preprocess::vertexNormals(pos, m.triangles, preprocess::NormalWeighting::Area);
      const double normalsMs = msSince(t);
      t = Clock::now();
      const preprocess::Curvature c = preprocess::estimateCurvature("taubin1995", pos, m.triangles, {});
      const double curvature = msSince(t);
      t = Clock::now();
      const auto hatch = preprocess::hatchCoordinates(pos, m.triangles, c.normal, c.t1, c.t2, 1.0F);
      const double hatchMs = msSince(t);
      t = Clock::now();
      const auto fe = preprocess::featureEdges(pos, m.triangles);
      const double edges = msSince(t);
      shading::Scene lines = sceneFor(m, allPasses()[5], settings[0]);
      t = Clock::now();
      const reference::EmbreeScene bvh(lines.lineSource->positions, lines.indices);
      const double bvhMs = msSince(t);
      t = Clock::now();
      (void)reference::applyEmbreeLineVisibility(lines);
      const double lineVis = msSince(t);
      std::cout << "\nPreprocessing (" << maxThreads << " threads, ms): load " << fmt("%.1f", load) << ", connectivity "
                << fmt("%.1f", connectivity) << ", normals " << fmt("%.1f", normalsMs) << ", curvature (taubin1995) "
                << fmt("%.1f", curvature) << ", hatch coordinates " << fmt("%.1f", hatchMs) << ", feature edges "
                << fmt("%.1f", edges) << ", Embree BVH " << fmt("%.1f", bvhMs) << ", line visibility (Embree, BVH "
                << "included) " << fmt("%.1f", lineVis) << "\n";
      report["preprocess_ms"] = {
          {"load", load},     {"connectivity", connectivity}, {"normals", normalsMs}, {"curvature", curvature},
          {"hatch", hatchMs}, {"feature_edges", edges},       {"bvh", bvhMs},         {"line_visibility", lineVis}};
      (void)hatch, (void)fe, (void)normals;
    }
  }

  /// ms per frame against triangle count and resolution.
  void printCurves() {
    {
      std::cout
          << "\nms per frame, " << maxThreads << " threads, against triangle count (" << size
          << ") and resolution (the horse):\n\n| triangles | flat | pencil | llvmpipe pencil |\n|---|---|---|---|\n";
      tbb::task_arena arena(maxThreads);
      for (std::size_t l = 0; l < levels.size(); ++l) {
        Json row = {{"triangles", levels[l].triangles.size()}};
        for (const Pass* p : {&allPasses()[1], &allPasses()[4]}) {
          shading::Scene scene = sceneFor(levels[l], *p, settings[0]);
          raster::Framebuffer fb(scene.width, scene.height, raster::DepthFormat::D24, true);
          row[p->name] =
              medianMs(std::max(3, frames / 3), [&] { arena.execute([&] { cpuFrame(scene, fb, *p, nullptr); }); });
        }
        const double glp = l == 0 ? glMs(maxThreads, "", key(allPasses()[4], settings[0]))
                                  : gl["curve/" + std::to_string(l)][key(allPasses()[4], settings[0])];
        row["llvmpipe_pencil"] = glp;
        std::cout << "| " << levels[l].triangles.size() << " | " << fmt("%.2f", row["flat"].get<double>()) << " | "
                  << fmt("%.2f", row["pencil"].get<double>()) << " | " << (glp > 0 ? fmt("%.2f", glp) : "-") << " |\n";
        report["curve_triangles"].push_back(row);
      }
      std::cout << "\n| resolution | flat | pencil | llvmpipe pencil |\n|---|---|---|---|\n";
      for (auto [rw, rh] : resolutions) {
        const Setting s{rw, rh, raster::CullMode::None};
        Json row = {{"width", rw}, {"height", rh}};
        for (const Pass* p : {&allPasses()[1], &allPasses()[4]}) {
          shading::Scene scene = sceneFor(mesh, *p, s);
          raster::Framebuffer fb(scene.width, scene.height, raster::DepthFormat::D24, true);
          row[p->name] =
              medianMs(std::max(3, frames / 3), [&] { arena.execute([&] { cpuFrame(scene, fb, *p, nullptr); }); });
        }
        const double glp = gl["curve/res"][key(allPasses()[4], s)];
        row["llvmpipe_pencil"] = glp;
        std::cout << "| " << rw << "x" << rh << " | " << fmt("%.2f", row["flat"].get<double>()) << " | "
                  << fmt("%.2f", row["pencil"].get<double>()) << " | " << (glp > 0 ? fmt("%.2f", glp) : "-") << " |\n";
        report["curve_resolution"].push_back(row);
      }
    }
  }
};

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"nprt_bench_raster: the CPU rasterizer's frame time beside llvmpipe's, in the same run"};
  Bench b;
  b.addOptions(app);
  CLI11_PARSE(app, argc, argv);
  if (!b.prepare()) return 2;
  b.runLlvmpipe();
  b.printHeader();
  b.mainTable();
  b.printStages();
  b.printOnPaper();
  b.preprocessing();
  if (b.curves) b.printCurves();
  if (!b.jsonPath.empty()) {
    std::ofstream f(b.jsonPath);
    f << b.report.dump(2) << '\n';
    if (!f.flush()) {
      std::cerr << "nprt_bench_raster: error: " << b.jsonPath << ": cannot write\n";
      return 1;
    }
  }
  return 0;
}
