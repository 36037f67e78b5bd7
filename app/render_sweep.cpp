// `nprt render --turntable N` and `--views AZ0:AZ1:STEP[,EL]`: many views of one scene in one
// process. The mesh is read and every preprocessing product (normals, curvature, directions,
// hatch coordinates, the tonal art map, the line mesh) made once; each view only sets the camera
// (shading::setCamera: the view-dependent lines with it) and renders, so frame k is the image that
// `nprt render --view AZ_k,EL` gives, byte for byte (tested), at the cost of the frame alone.

#include "commands.hpp"
#include "embree_plugin.hpp"
#include "gl_plugin.hpp"
#include "legend.hpp"
#include "nprt/imageio/image_io.hpp"

#include "nprt/core/error.hpp"
#include "nprt/core/names.hpp"
#include "nprt/raster/simd.hpp"
#include "nprt/reference/embree_visibility.hpp"
#include "nprt/reference/line_visibility.hpp"
#include "nprt/shading/camera.hpp"
#include "nprt/shading/supersample.hpp"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <future>
#include <iostream>
#include <memory>
#include <optional>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace nprt::app {

namespace {
constexpr std::size_t kMaxViews = 100000;

/// A whole finite number, or nothing.
std::optional<double> number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// ffmpeg's path on PATH, or empty.
std::string findOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (std::size_t start = 0; start <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, end - start);
    const std::string file = (dir.empty() ? std::string(".") : dir) + "/" + name;
    struct stat st {};
    if (::stat(file.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(file.c_str(), X_OK) == 0) return file;
    start = end + 1;
  }
  return {};
}

/// The frames piped to ffmpeg as raw RGBA, encoded into a sibling temporary and renamed over
/// `path` when ffmpeg succeeds; on any failure the temporary is removed and `path` is untouched.
class Animation {
public:
  Animation(const std::filesystem::path& path, int width, int height, double fps) : path_(path) {
    const std::string ffmpeg = findOnPath("ffmpeg");
    if (ffmpeg.empty())
      throw FileError(path.string(), 0, "--animation needs ffmpeg on PATH (Debian: apt-get install ffmpeg)");
    std::string name = ".";
    name.append(path.stem().string())
        .append(".tmp")
        .append(std::to_string(::getpid()))
        .append(path.extension().string());
    tmp_ = path;
    tmp_.replace_filename(name);
    // GIF: a palette made from all the frames (palettegen) rather than a fixed one; video: 4:2:0
    // as players expect, the size padded to even. The frames are bottom row first: vflip.
    std::string ext = path.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const std::string filter = ext == ".gif" ? "vflip,split[a][b];[a]palettegen=stats_mode=full[p];[b][p]paletteuse"
                                             : "vflip,pad=ceil(iw/2)*2:ceil(ih/2)*2";
    const std::string codec = ext == ".gif" ? "" : " -pix_fmt yuv420p";
    char rate[32];
    std::snprintf(rate, sizeof rate, "%.6g", fps);
    const std::string cmd = shellQuoted(ffmpeg) + " -nostdin -loglevel error -y -f rawvideo -pix_fmt rgba -s " +
                            std::to_string(width) + "x" + std::to_string(height) + " -r " + rate + " -i - -vf " +
                            shellQuoted(filter) + codec + " " + shellQuoted(tmp_.string());
    std::signal(SIGPIPE, SIG_IGN); // ffmpeg failing mid-stream is an error to report, not a kill
    pipe_ = ::popen(cmd.c_str(), "w");
    if (!pipe_) throw FileError(path.string(), 0, "cannot start ffmpeg");
  }
  Animation(const Animation&) = delete;
  Animation& operator=(const Animation&) = delete;
  ~Animation() {
    if (!pipe_) return;
    ::pclose(pipe_);
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
  void add(const std::vector<raster::Rgba8>& pixels) {
    const std::size_t n = pixels.size() * sizeof(raster::Rgba8);
    if (std::fwrite(pixels.data(), 1, n, pipe_) != n) fail("ffmpeg stopped reading the frames");
  }
  void finish() {
    const int status = ::pclose(pipe_);
    pipe_ = nullptr;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) fail("ffmpeg failed (see its message above)");
    std::error_code ec;
    std::filesystem::rename(tmp_, path_, ec);
    if (ec) fail("cannot write: " + ec.message());
  }

private:
  [[noreturn]] void fail(const std::string& what) {
    if (pipe_) ::pclose(pipe_);
    pipe_ = nullptr;
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
    throw FileError(path_.string(), 0, what);
  }
  std::filesystem::path path_, tmp_;
  FILE* pipe_ = nullptr;
};
} // namespace

Sweep sweepOf(const RenderOptions& o, float azimuth) {
  Sweep s;
  if (o.turntable > 0 && !o.views.empty()) throw UsageError("--turntable and --views: give one of them");
  if (o.turntable > 0) {
    if (static_cast<std::size_t>(o.turntable) > kMaxViews) throw UsageError("--turntable: at most 100000 views");
    for (int k = 0; k < o.turntable; ++k) s.azimuths.push_back(static_cast<float>(azimuth + 360.0 * k / o.turntable));
  } else if (!o.views.empty()) {
    const std::string bad = "--views: expected AZ0:AZ1:STEP[,EL] (degrees; AZ0 < AZ1, STEP > 0, at most 100000 "
                            "views), got '" +
                            o.views + "'";
    const std::size_t comma = o.views.find(',');
    const std::string range = o.views.substr(0, comma);
    const std::size_t c1 = range.find(':'), c2 = c1 == std::string::npos ? c1 : range.find(':', c1 + 1);
    if (c2 == std::string::npos) throw UsageError(bad);
    const auto a0 = number(range.substr(0, c1)), a1 = number(range.substr(c1 + 1, c2 - c1 - 1)),
               step = number(range.substr(c2 + 1));
    if (!a0 || !a1 || !step || *step <= 0 || *a1 <= *a0 || (*a1 - *a0) / *step > kMaxViews) throw UsageError(bad);
    if (comma != std::string::npos) {
      const auto el = number(o.views.substr(comma + 1));
      if (!el || std::abs(*el) > 90) throw UsageError(bad);
      s.elevation = static_cast<float>(*el);
    }
    for (std::size_t k = 0; *a0 + static_cast<double>(k) * *step < *a1; ++k)
      s.azimuths.push_back(static_cast<float>(*a0 + static_cast<double>(k) * *step));
  }
  if (s.azimuths.empty() && !o.animation.empty()) throw UsageError("--animation: needs --turntable or --views");
  return s;
}

std::filesystem::path framePath(const std::filesystem::path& out, std::size_t k, std::size_t n) {
  std::string digits = std::to_string(k);
  const std::size_t width = std::max<std::size_t>(4, std::to_string(n - 1).size());
  digits.insert(0, width - digits.size(), '0');
  std::filesystem::path p = out;
  p.replace_filename(out.stem().string().append("_").append(digits).append(out.extension().string()));
  return p;
}

int runRenderSweep(const RenderOptions& o, int threads) {
  if (!o.debugPixel.empty()) throw UsageError("--debug-pixel: one view only, not with --turntable or --views");
  if (!o.scene.pose.empty()) throw UsageError("--pose: a free camera is one view, not with --turntable or --views");
  const bool legend = o.legend && o.scene.style == "curvature";
  const std::size_t inFlight = std::max(1U, std::thread::hardware_concurrency());
  // --max-memory: the frames being written are images held at once too (below).
  LoadedScene loaded = loadScene(o.scene, 1 + static_cast<int>(inFlight),
                                 legend || imageio::needsImagePlugin(o.out) || !o.depthOut.empty());
  shading::Scene& scene = loaded.scene;
  // A turntable starts from the view the mesh was given (--view auto: the one chosen for it).
  const Sweep sweep = sweepOf(o, loaded.options.camera.azimuthDeg);
  std::unique_ptr<GlBackend> gl;
  if (o.backend == shading::Backend::Gl) gl = std::make_unique<GlBackend>();
  std::unique_ptr<EmbreeBackend> embree;
  if (o.scene.lineVisibility == LineVisibility::Embree)
    embree = std::make_unique<EmbreeBackend>(scene.positions, scene.indices);
  std::optional<Animation> animation;
  const int frameWidth = scene.width / scene.supersample, frameHeight = scene.height / scene.supersample;
  if (!o.animation.empty()) animation.emplace(o.animation, frameWidth, frameHeight, o.fps);
  shading::CameraParams params = loaded.options.camera;
  if (sweep.elevation) params.elevationDeg = *sweep.elevation;
  const float aspect = static_cast<float>(scene.width) / static_cast<float>(scene.height);
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const std::size_t n = sweep.azimuths.size();
  const auto t0 = std::chrono::steady_clock::now();
  std::deque<std::future<void>> writes;
  for (std::size_t k = 0; k < n; ++k) {
    params.azimuthDeg = sweep.azimuths[k];
    shading::setCamera(scene, shading::orbitCamera(params, aspect));
    if (embree) embree->applyLineVisibility(scene);
    raster::Framebuffer samples = gl ? gl->render(scene) : shading::renderCpu(scene, shading::PrimitiveIds::Drop);
    shading::straightenAlpha(samples, scene.samples, scene.background);
    std::vector<raster::Rgba16> wide; // --bit-depth 16
    if (o.bitDepth == 16) wide = shading::resolveSupersample16(samples, scene.supersample);
    const raster::Framebuffer fb = shading::resolveSupersample(std::move(samples), scene.supersample);
    std::vector<raster::Rgba8> colours = legend ? withCurvatureLegend(fb, scene) : fb.colours();
    if (animation) animation->add(colours);
    if (!o.depthOut.empty()) imageio::writeDepth(framePath(o.depthOut, k, n), fb); // numbered as the frames
    // A frame's encoding takes longer than its render (at 1080p about 13 ms against a three-tone
    // frame's 4, on two threads): frames are encoded and written while the next ones render, at most one per core
    // at once (each holds its image).
    writes.push_back(std::async(std::launch::async, [path = framePath(o.out, k, n), w = fb.width(), h = fb.height(),
                                                     c = std::move(colours), c16 = std::move(wide)] {
      if (c16.empty())
        imageio::writeImage(path, w, h, c);
      else
        imageio::writeImage16(path, w, h, c16);
    }));
    while (writes.size() > inFlight) {
      writes.front().get(); // rethrows a failed write
      writes.pop_front();
    }
    if (tty) std::cerr << "\rnprt: frame " << k + 1 << "/" << n << std::flush;
  }
  for (auto& w : writes) w.get();
  if (animation) animation->finish();
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (tty) std::cerr << '\n';
  std::cerr << "nprt: rendered " << loaded.path.string() << " (" << loaded.triangles << " triangles), style "
            << shading::styleName(scene.style) << ", " << frameWidth << "x" << frameHeight
            << (scene.samples > 1 ? ", " + std::to_string(scene.samples) + "x multisampled" : std::string())
            << ", backend " << nameOf(o.backend)
            << (o.backend == shading::Backend::Cpu ? std::string(" (") + std::string(raster::simdName()) + ")"
                                                   : std::string())
            << ", " << threads << " threads, " << n << " views in " << ms << " ms (" << ms / static_cast<double>(n)
            << " ms a view, images written) -> " << framePath(o.out, 0, n).string() << " .. "
            << framePath(o.out, n - 1, n).string() << (o.animation.empty() ? "" : ", " + o.animation) << '\n';
  return 0;
}

} // namespace nprt::app
