// `nprt compare`: the same scene through two backends (cpu and gl, or cpu and embree), pictures
// of both and of their difference, and the figures as JSON and as an HTML page
// (compare_report.hpp).

#include "commands.hpp"
#include "compare_report.hpp"
#include "embree_plugin.hpp"
#include "gl_plugin.hpp"
#include "nprt/imageio/image_io.hpp"
#include "system_info.hpp"

#include "nprt/core/error.hpp"
#include "nprt/core/names.hpp"
#include "nprt/preprocess/mesh_io.hpp"
#include "nprt/raster/trace.hpp"
#include "nprt/reference/compare.hpp"
#include "nprt/reference/embree_visibility.hpp"
#include "nprt/reference/explain.hpp"
#include "nprt/reference/line_visibility.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <string_view>

namespace nprt::app {

namespace {
std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

nlohmann::ordered_json idJson(std::uint32_t id) {
  return id == raster::kNoPrimitive ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(id);
}

// Every scene option as given, and the up axis and view as used (--up, else the mesh's sidecar,
// else y; --view, else the sidecar's, else the one auto chose).
nlohmann::ordered_json sceneJson(const SceneArgs& a, const LoadedScene& loaded) {
  const shading::Scene& scene = loaded.scene;
  const std::filesystem::path& mesh = loaded.path;
  nlohmann::ordered_json s;
  s["mesh"] = mesh.string();
  s["style"] = a.style;
  s["width"] = a.width;
  s["height"] = a.height;
  s["supersample"] = a.supersample;
  s["samples"] = a.samples;
  s["view"] = a.view.empty() || a.view == "auto" ? viewText(loaded.options.camera) : a.view;
  s["pose"] = a.pose;
  s["distance"] = a.distance;
  s["fov"] = a.fov;
  s["projection"] = a.projection;
  s["ortho_height"] = a.orthoHeight;
  shading::SceneOptions o = sceneOptions(a);
  applySidecar(a, mesh, o);
  s["up"] = std::string(shading::upAxisName(o.camera.up));
  s["rotate"] = {o.rotateDeg.x, o.rotateDeg.y, o.rotateDeg.z};
  s["cull"] = a.cull;
  s["light"] = a.light;
  s["lines"] = a.lines;
  s["line_width"] = a.lineWidth;
  s["crease_angle"] = a.creaseAngle;
  s["line_visibility"] = nameOf(a.lineVisibility);
  s["hatch_scale"] = a.hatchScale;
  s["seed"] = a.seed;
  s["hatching"] = a.hatching;
  s["directions"] = a.directions;
  s["pencil"] = a.pencil;
  s["paper"] = a.paper;
  s["estimator"] = sceneEstimator(a).name;
  s["normals"] = a.estimator.normals;
  s["rings"] = a.estimator.rings;
  s["degree"] = a.estimator.degree;
  s["triangles"] = scene.indices.size() / 3;
  return s;
}

} // namespace

namespace {

/// The pixels where both backends show the same primitive and the colours differ by one unit,
/// with their reasons (docs/guides/usage.md): llvmpipe's 8.8 fixed-point texture filter
/// (GL-RULES.md: its default path for RGBA8 textures, off under GALLIVM_PERF=no_aos_sampling) in
/// a style that samples a texture; else, for at most kTraced of them traced on the CPU (evenly
/// spread), a differing channel whose float value lies within kTie of a rounding boundary (k + 1/2
/// units: one float ulp of the shader's arithmetic, which llvmpipe's compiler orders its own way,
/// decides it); the traced rest unexplained.
struct UnitDifferences {
  static constexpr std::size_t kTraced = 32;
  static constexpr double kTie = 0.01;
  std::size_t pixels = 0, textureFilter = 0, traced = 0, roundingTie = 0, unexplained = 0;
};

/// The two images of one compare run, and the mismatches between them, classified.
struct Comparison {
  std::string nameB; ///< "gl" or "embree"
  std::unique_ptr<GlBackend> gl;
  raster::Framebuffer a{1, 1}, b{1, 1}; ///< cpu's, and the other backend's
  std::vector<raster::Rgba8> diff;
  reference::CompareMetrics m;
  std::vector<reference::PixelMismatch> mismatches;
  reference::MismatchCounts why;
  UnitDifferences unit;
  /// Multisampled: per sample, pixels covered by one backend only, and covered by both by
  /// different primitives.
  std::vector<std::size_t> sampleCoverageMismatch, samplePrimIdMismatch;
};

double share(std::size_t n, std::size_t of) { return of ? static_cast<double>(n) / static_cast<double>(of) : 1.0; }

/// Whether the last fragment the CPU kept at GL pixel (x, y) (a triangle's) has, in a channel where
/// the two images differ, a value within kTie of a rounding boundary.
/// `replay`: the traced draws' framebuffer, reused from pixel to pixel (a trace touches its pixel alone).
bool roundingTie(const shading::Scene& scene, raster::Framebuffer& replay, int x, int y, const raster::Rgba8& a,
                 const raster::Rgba8& b) {
  raster::PixelTrace trace;
  trace.x = x, trace.y = y;
  shading::renderCpu(scene, replay, &trace);
  const raster::TracedFragment* last = nullptr;
  for (const raster::TracedFragment& f : trace.fragments)
    if (f.kept) last = &f;
  if (!last || last->line) return false;
  for (int k = 0; k < 4; ++k) {
    if (a[static_cast<std::size_t>(k)] == b[static_cast<std::size_t>(k)]) continue;
    const double v = std::clamp(static_cast<double>(last->shaded[k]), 0.0, 1.0) * 255.0;
    if (std::abs(v - std::floor(v) - 0.5) < UnitDifferences::kTie) return true;
  }
  return false;
}

UnitDifferences unitDifferences(const shading::Scene& scene, const raster::Framebuffer& a, const raster::Framebuffer& b,
                                const std::string& renderer) {
  UnitDifferences u;
  std::vector<std::size_t> at; // pixel indices, bottom row first
  for (std::size_t i = 0; i < a.colours().size(); ++i) {
    const raster::Rgba8 ca = a.colours()[i], cb = b.colours()[i];
    int most = 0;
    for (std::size_t k = 0; k < 4; ++k) most = std::max(most, std::abs(int(ca[k]) - int(cb[k])));
    if (most == 1 && a.primitiveIdStorage()[i] == b.primitiveIdStorage()[i]) at.push_back(i);
  }
  u.pixels = at.size();
  const char* perf = std::getenv("GALLIVM_PERF");
  const bool aos = renderer.find("llvmpipe") != std::string::npos &&
                   !(perf && std::string_view(perf).find("no_aos_sampling") != std::string_view::npos);
  if (aos && (scene.hatchTexture || scene.tamTexture)) {
    u.textureFilter = u.pixels;
    return u;
  }
  if (scene.samples > 1) return u; // a trace follows one sample a pixel: none traced
  u.traced = std::min(at.size(), UnitDifferences::kTraced);
  raster::Framebuffer replay(scene.width, scene.height, raster::DepthFormat::D24, true);
  for (std::size_t t = 0; t < u.traced; ++t) {
    const std::size_t i = at[t * at.size() / u.traced];
    const int x = static_cast<int>(i % static_cast<std::size_t>(a.width())),
              y = static_cast<int>(i / static_cast<std::size_t>(a.width()));
    ++(roundingTie(scene, replay, x, y, a.colours()[i], b.colours()[i]) ? u.roundingTie : u.unexplained);
  }
  return u;
}

Comparison compareBackends(LoadedScene& loaded, bool embree) {
  const shading::Scene& scene = loaded.scene;
  Comparison c;
  c.nameB = embree ? "embree" : "gl";
  if (!embree) c.gl = std::make_unique<GlBackend>(); // fails first, with its reason, before any work
  c.a = shading::renderCpu(scene);
  const std::vector<glm::vec3> window = reference::windowSpaceVertices(scene);
  c.b = embree ? EmbreeBackend(window, scene.indices).primitiveIdImage(scene.width, scene.height) : c.gl->render(scene);
  if (embree) // colour the ray-cast ids as the primid style does, so the colour figures mean the same
    for (std::size_t i = 0; i < c.b.colours().size(); ++i) {
      const std::uint32_t id = c.b.primitiveIdStorage()[i];
      c.b.colours()[i] = id == raster::kNoPrimitive ? c.a.colours()[0] : shading::primitiveIdRgba8(id);
    }
  c.m = reference::compareImages(c.a, c.b, &c.diff);
  // Tolerances. Embree: its float edge tests at window coordinates below 2^13 px err by far less
  // than 1e-3 px. GL: llvmpipe's vertex shader rounds the last bit of a clip coordinate its own
  // way now and then (fused multiply-adds), which moves a snapped vertex, and so an edge, by one
  // 1/256-pixel step; its float depth planes err by up to ~1e-5 in depth.
  const double edgeTol = embree ? 1e-3 : 1.0 / 256 + 1e-4;
  // The lines alone (the mesh's indices set aside for it): where they cover a pixel, the lines decide it.
  std::optional<raster::Framebuffer> lineCover;
  if (!scene.linePoints.empty()) {
    std::vector<std::uint32_t> meshIndices;
    std::swap(meshIndices, loaded.scene.indices);
    lineCover = shading::renderCpu(loaded.scene);
    std::swap(meshIndices, loaded.scene.indices);
  }
  c.mismatches = reference::classifyMismatches(window, scene.indices, c.a, c.b, edgeTol, embree ? 1e-6 : 1e-5,
                                               lineCover ? &*lineCover : nullptr,
                                               static_cast<int>(std::ceil(scene.lineState.lineWidth)));
  for (const reference::PixelMismatch& p : c.mismatches)
    ++(p.why == reference::Mismatch::Edge       ? c.why.edge
       : p.why == reference::Mismatch::DepthTie ? c.why.depthTie
       : p.why == reference::Mismatch::Line     ? c.why.line
                                                : c.why.unexplained);
  if (c.gl) c.unit = unitDifferences(scene, c.a, c.b, c.gl->renderer());
  if (c.gl && scene.samples > 1) {
    const std::vector<raster::Framebuffer> a = shading::renderCpuSamples(scene), b = c.gl->renderSamples(scene);
    for (std::size_t k = 0; k < a.size() && k < b.size(); ++k) {
      const reference::CompareMetrics m = reference::compareImages(a[k], b[k]);
      c.sampleCoverageMismatch.push_back(m.coverageMismatch);
      c.samplePrimIdMismatch.push_back(m.primIdMismatch);
    }
  }
  return c;
}

/// report.json without its pixel list: docs/guides/usage.md defines every key.
nlohmann::ordered_json reportJson(const CompareOptions& o, const LoadedScene& loaded, const Comparison& c,
                                  int threads) {
  const reference::CompareMetrics& m = c.m;
  const std::string& nameB = c.nameB;
  nlohmann::ordered_json j;
  j["command"] = commandLine();
  j["backends"] = {"cpu", nameB};
  j["scene"] = sceneJson(o.scene, loaded);
  j["width"] = m.width;
  j["height"] = m.height;
  j["pixels"] = m.pixels;
  j["covered_cpu"] = m.coveredA;
  j["covered_" + nameB] = m.coveredB;
  j["identical_pixels"] = m.identicalPixels;
  j["identical_share"] = share(m.identicalPixels, m.pixels);
  j["within1_pixels"] = m.within1Pixels;
  j["within1_share"] = share(m.within1Pixels, m.pixels);
  j["within2_pixels"] = m.within2Pixels;
  j["max_channel_diff"] = m.maxChannelDiff;
  j["psnr_db"] = std::isfinite(m.psnrDb) ? nlohmann::ordered_json(m.psnrDb) : nlohmann::ordered_json("inf");
  // mismatch_pixels = coverage_mismatch + primid_mismatch = mismatch_at_edge + mismatch_depth_tie +
  // mismatch_line + mismatch_unexplained.
  j["mismatch_pixels"] = c.mismatches.size();
  j["coverage_mismatch"] = m.coverageMismatch;
  j["primid_mismatch"] = m.primIdMismatch;
  j["primid_agreement"] = share(m.coveredA - m.primIdMismatch, m.coveredA);
  j["mismatch_at_edge"] = c.why.edge;
  j["mismatch_depth_tie"] = c.why.depthTie;
  j["mismatch_line"] = c.why.line;
  j["mismatch_unexplained"] = c.why.unexplained;
  if (c.gl) {
    // unit_pixels = unit_texture_filter + the pixels traced or not; unit_traced = unit_rounding_tie
    // + unit_unexplained.
    j["unit_pixels"] = c.unit.pixels;
    j["unit_texture_filter"] = c.unit.textureFilter;
    j["unit_traced"] = c.unit.traced;
    j["unit_rounding_tie"] = c.unit.roundingTie;
    j["unit_unexplained"] = c.unit.unexplained;
    if (!c.sampleCoverageMismatch.empty()) {
      j["sample_coverage_mismatch"] = c.sampleCoverageMismatch;
      j["sample_primid_mismatch"] = c.samplePrimIdMismatch;
    }
    j["depth_mismatch"] = m.depthMismatch;
    j["depth_max_steps"] = m.depthMaxSteps;
    j["gl_renderer"] = c.gl->renderer();
    j["gl_version"] = c.gl->version();
    j["gl_platform"] = c.gl->platform();
  }
  j["cpu_model"] = cpuModel();
  j["threads"] = threads;
  j["style"] = std::string(shading::styleName(loaded.scene.style));
  j["mesh"] = loaded.path.string();
  j["view"] = j["scene"]["view"]; // as used
  j["cull"] = o.scene.cull;
  j["LP_NUM_THREADS"] = env("LP_NUM_THREADS");
  j["GALLIVM_PERF"] = env("GALLIVM_PERF");
  j["LP_PERF"] = env("LP_PERF");
  return j;
}

/// Every mismatched pixel, in image coordinates (origin top left, as --debug-pixel takes them), at
/// most kListed of them (mismatch_pixels counts them all).
nlohmann::ordered_json mismatchList(const Comparison& c) {
  constexpr std::size_t kListed = 10000;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < std::min(c.mismatches.size(), kListed); ++k) {
    const reference::PixelMismatch& p = c.mismatches[k];
    const raster::Rgba8 ca = c.a.colour(p.x, p.y), cb = c.b.colour(p.x, p.y);
    nlohmann::ordered_json r;
    r["x"] = p.x;
    r["y"] = c.m.height - 1 - p.y;
    r["cpu"] = {ca[0], ca[1], ca[2], ca[3]};
    r[c.nameB] = {cb[0], cb[1], cb[2], cb[3]};
    r["cpu_primitive"] = idJson(p.idA);
    r[c.nameB + "_primitive"] = idJson(p.idB);
    r["class"] = reference::mismatchName(p.why);
    list.push_back(std::move(r));
  }
  return list;
}

/// One line on stderr, and the thresholds: 3 when the comparison ran and failed them, else 0.
int summarise(const CompareOptions& o, const Comparison& c) {
  const reference::CompareMetrics& m = c.m;
  std::ostringstream line;
  line << std::fixed << std::setprecision(4) << "nprt: compare: cpu vs " << c.nameB << ", " << m.width << "x"
       << m.height << ": " << 100 * share(m.identicalPixels, m.pixels) << "% identical, "
       << 100 * share(m.within1Pixels, m.pixels) << "% within 1; " << c.mismatches.size()
       << " pixels differ in primitive (" << c.why.edge << " at an edge, " << c.why.depthTie << " depth ties, "
       << c.why.line << " line pixels, " << c.why.unexplained << " unexplained)";
  if (c.gl)
    line << "; " << c.unit.pixels << " one unit apart (" << c.unit.textureFilter
         << " llvmpipe's fixed-point texture filter; of " << c.unit.traced << " traced, " << c.unit.roundingTie
         << " rounding ties, " << c.unit.unexplained << " unexplained)";
  if (!o.out.empty()) line << " -> " << o.out;
  std::cerr << line.str() << '\n';
  int status = 0;
  if (o.failCoverage >= 0 && c.mismatches.size() > static_cast<std::size_t>(o.failCoverage)) {
    std::cerr << "nprt: compare: " << c.mismatches.size() << " pixels differ in primitive, more than --fail-coverage "
              << o.failCoverage << '\n';
    status = 3;
  }
  if (o.failWithin1 >= 0 && share(m.within1Pixels, m.pixels) < o.failWithin1) {
    std::cerr << "nprt: compare: within 1 on a share of " << share(m.within1Pixels, m.pixels)
              << ", less than --fail-within1 " << o.failWithin1 << '\n';
    status = 3;
  }
  if (o.failUnexplained && c.why.unexplained > 0) {
    std::cerr << "nprt: compare: " << c.why.unexplained << " pixels differ in primitive for no reason found "
              << "(--fail-unexplained)\n";
    status = 3;
  }
  if (o.failUnexplained && c.unit.unexplained > 0) {
    std::cerr << "nprt: compare: " << c.unit.unexplained << " traced pixels one unit apart for no reason found "
              << "(--fail-unexplained)\n";
    status = 3;
  }
  return status;
}

} // namespace

nlohmann::ordered_json compareScene(const CompareOptions& o, LoadedScene& loaded, int threads, int& status) {
  const bool embree = o.backends == ComparePeer::Embree;
  if (embree && loaded.scene.style != shading::Style::PrimitiveId)
    throw nprt::UsageError("--backends cpu,embree needs --style primid");
  const Comparison c = compareBackends(loaded, embree);
  nlohmann::ordered_json j = reportJson(o, loaded, c, threads);
  nlohmann::ordered_json list = mismatchList(c);
  j["mismatches_listed"] = list.size();
  j["mismatches"] = std::move(list);
  if (!o.out.empty()) {
    const std::filesystem::path dir = o.out;
    imageio::writeImage(dir / "cpu.png", c.a);
    imageio::writeImage(dir / (c.nameB + ".png"), c.b);
    imageio::writeImage(dir / "diff.png", c.m.width, c.m.height, c.diff);
    imageio::writeImage(dir / "overlay.png", c.m.width, c.m.height, overlayImage(c.a, c.b, c.mismatches));
    imageio::writeText(dir / "report.json", j.dump(2) + "\n");
    imageio::writeText(dir / "report.html", compareHtml(j, c.nameB, debugPixelCommand(commandArgs(), !embree)));
  }
  status = summarise(o, c);
  return j;
}

int runCompare(const CompareOptions& o, int threads) {
  LoadedScene loaded = loadScene(o.scene, 2);
  int status = 0;
  nlohmann::ordered_json j = compareScene(o, loaded, threads, status);
  j.erase("mismatches_listed"); // stdout: the report without the pixel list
  j.erase("mismatches");
  std::cout << j.dump() << '\n';
  return status;
}

} // namespace nprt::app
