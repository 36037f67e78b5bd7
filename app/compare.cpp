// `nprt compare`: the same scene through two backends (cpu and gl, or cpu and embree), pictures
// of both and of their difference, and the figures as JSON and as an HTML page.

#include "commands.hpp"
#include "image_io.hpp"
#include "system_info.hpp"

#include "nprt/core/error.hpp"
#include "nprt/preprocess/mesh_io.hpp"
#include "nprt/reference/compare.hpp"
#include "nprt/reference/embree_visibility.hpp"
#include "nprt/reference/explain.hpp"
#include "nprt/reference/gl_context.hpp"
#include "nprt/reference/gl_renderer.hpp"
#include "nprt/reference/line_visibility.hpp"

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

namespace nprt::app {

namespace {
std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

std::string percent(std::size_t n, std::size_t of) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(4) << (of ? 100.0 * static_cast<double>(n) / static_cast<double>(of) : 100.0)
    << "%";
  return s.str();
}

std::string html(const nlohmann::ordered_json& j, const std::string& nameB) {
  std::ostringstream h;
  h << "<!doctype html><html><head><meta charset=\"utf-8\"><title>nprt compare</title><style>"
       "body{font-family:sans-serif;margin:2em}img{max-width:32%;image-rendering:pixelated;border:1px solid #ccc}"
       "td,th{padding:2px 8px;text-align:left}</style></head><body><h1>nprt compare: cpu vs "
    << nameB << "</h1><p><img src=\"cpu.png\" title=\"cpu\"> <img src=\"" << nameB << ".png\" title=\"" << nameB
    << "\"> <img src=\"diff.png\" title=\"diff\"></p><p>cpu, " << nameB
    << ", and their largest channel difference (black: equal; blue 1 to red 8 or more; magenta: covered by one only)."
       "</p><table>";
  for (const auto& [k, v] : j.items())
    h << "<tr><th>" << k << "</th><td>" << (v.is_string() ? v.get<std::string>() : v.dump()) << "</td></tr>";
  h << "</table></body></html>\n";
  return h.str();
}
} // namespace

int runCompare(const CompareOptions& o, int threads) {
  const LoadedScene loaded = loadScene(o.scene, 2);
  const shading::Scene& scene = loaded.scene;
  const auto& path = loaded.path;
  if (o.backends != "cpu,gl" && o.backends != "cpu,embree")
    throw nprt::UsageError("--backends: expected cpu,gl or cpu,embree, found '" + o.backends + "'");
  const bool embree = o.backends == "cpu,embree";
  if (embree && scene.style != shading::Style::PrimitiveId)
    throw nprt::UsageError("--backends cpu,embree needs --style primid");
  std::unique_ptr<reference::GlContext> gl;
  if (!embree) gl = std::make_unique<reference::GlContext>(); // fails first, with its reason, before any work
  const raster::Framebuffer a = shading::renderCpu(scene);
  const std::vector<glm::vec3> window = reference::windowSpaceVertices(scene);
  raster::Framebuffer b =
      embree ? reference::EmbreeScene(window, scene.indices).primitiveIdImage(scene.width, scene.height)
             : reference::renderGl(*gl, scene);
  if (embree) // colour the ray-cast ids as the primid style does, so the colour figures mean the same
    for (std::size_t i = 0; i < b.colours().size(); ++i) {
      const std::uint32_t id = b.primitiveIdStorage()[i];
      b.colours()[i] = id == raster::kNoPrimitive ? a.colours()[0] : shading::primitiveIdRgba8(id);
    }
  std::vector<raster::Rgba8> diff;
  const reference::CompareMetrics m = reference::compareImages(a, b, &diff);
  // Tolerances. Embree: its float edge tests at window coordinates below 2^13 px err by far less
  // than 1e-3 px. GL: llvmpipe's vertex shader rounds the last bit of a clip coordinate its own
  // way now and then (fused multiply-adds), which moves a snapped vertex, and so an edge, by one
  // 1/256-pixel step; its float depth planes err by up to ~1e-5 in depth.
  const double edgeTol = embree ? 1e-3 : 1.0 / 256 + 1e-4;
  const reference::MismatchCounts why =
      reference::explainMismatches(window, scene.indices, a, b, edgeTol, embree ? 1e-6 : 1e-5);
  const std::string nameB = embree ? "embree" : "gl";

  nlohmann::ordered_json j;
  j["width"] = m.width;
  j["height"] = m.height;
  j["pixels"] = m.pixels;
  j["covered_cpu"] = m.coveredA;
  j["covered_" + nameB] = m.coveredB;
  j["coverage_mismatch"] = m.coverageMismatch;
  j["identical_pixels"] = m.identicalPixels;
  j["identical_share"] = percent(m.identicalPixels, m.pixels);
  j["within1_pixels"] = m.within1Pixels;
  j["within1_share"] = percent(m.within1Pixels, m.pixels);
  j["within2_pixels"] = m.within2Pixels;
  j["max_channel_diff"] = m.maxChannelDiff;
  j["psnr_db"] = std::isfinite(m.psnrDb) ? nlohmann::ordered_json(m.psnrDb) : nlohmann::ordered_json("inf");
  j["primid_mismatch"] = m.primIdMismatch;
  j["primid_agreement"] = percent(m.coveredA - m.primIdMismatch, m.coveredA);
  j["mismatch_at_edge"] = why.edge;
  j["mismatch_depth_tie"] = why.depthTie;
  j["mismatch_unexplained"] = why.unexplained;
  if (!embree) {
    j["depth_mismatch"] = m.depthMismatch;
    j["gl_renderer"] = gl->renderer();
    j["gl_version"] = gl->version();
    j["gl_platform"] = gl->platform();
  }
  j["cpu_model"] = cpuModel();
  j["threads"] = threads;
  j["style"] = std::string(shading::styleName(scene.style));
  j["mesh"] = path.string();
  j["view"] = o.scene.view;
  j["cull"] = o.scene.cull;
  j["LP_NUM_THREADS"] = env("LP_NUM_THREADS");
  j["GALLIVM_PERF"] = env("GALLIVM_PERF");
  j["LP_PERF"] = env("LP_PERF");

  const std::filesystem::path dir = o.out;
  writeImage(dir / "cpu.png", a);
  writeImage(dir / (nameB + ".png"), b);
  writeImage(dir / "diff.png", m.width, m.height, diff);
  writeText(dir / "report.json", j.dump(2) + "\n");
  writeText(dir / "report.html", html(j, nameB));
  std::cout << j.dump() << '\n';
  return 0;
}

} // namespace nprt::app
