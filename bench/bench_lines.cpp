// nprt_bench_lines: what line drawings cost and how the three visibility methods agree.
//
// Cost (the horse by default, normalised to the unit sphere): the once-per-mesh preprocessing
// (curvature, its derivatives, feature edges, feature size, ridges and valleys) and, per new view
// (medians over an orbit of --frames eyes), the extraction of contours, suggestive contours and
// apparent ridges, Embree's ray-cast visibility of the view's segments (its BVH built once per
// mesh, as a viewer would keep it), and the vector drawing (chaining and QI) on 1 and all threads.
// Agreement: per line type on five meshes, the line pixels of a 640x480 render with depth-buffer
// visibility (CPU), with Embree's, and of OpenGL's render (llvmpipe, depth buffer), each pair's
// agreement (the share of either's pixels within one pixel of the other's) and IoU of the masks
// dilated by one pixel. Markdown on stdout; --json FILE keeps the numbers.

#include "nprt/core/parallel.hpp"
#include "nprt/preprocess/chains.hpp"
#include "nprt/preprocess/curvature_derivatives.hpp"
#include "nprt/preprocess/lines.hpp"
#include "nprt/preprocess/mesh_io.hpp"
#include "nprt/reference/embree_visibility.hpp"
#include "nprt/reference/gl_context.hpp"
#include "nprt/reference/gl_renderer.hpp"
#include "nprt/reference/line_drawing.hpp"
#include "nprt/reference/line_visibility.hpp"
#include "nprt/shading/scene.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <thread>

using namespace nprt;
using Json = nlohmann::ordered_json;
using preprocess::LineType;
using preprocess::LineTypeSet;

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

std::string fmt(double x, const char* f = "%.2f") {
  char b[32];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

/// Pixels the lines cover: black in a three-tone render (whose colours are never black).
std::vector<std::uint8_t> lineMask(const raster::Framebuffer& fb) {
  std::vector<std::uint8_t> m(fb.colours().size());
  for (std::size_t i = 0; i < m.size(); ++i) {
    const auto& c = fb.colours()[i];
    m[i] = c[0] == 0 && c[1] == 0 && c[2] == 0;
  }
  return m;
}

std::vector<std::uint8_t> dilated(const std::vector<std::uint8_t>& m, int w, int h) {
  std::vector<std::uint8_t> d(m.size(), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (m[static_cast<std::size_t>(y) * w + x])
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int u = x + dx, v = y + dy;
            if (u >= 0 && v >= 0 && u < w && v < h) d[static_cast<std::size_t>(v) * w + u] = 1;
          }
  return d;
}

struct Agreement {
  double agreement = 1, iou = 1;
  std::size_t a = 0, b = 0;
};

Agreement agree(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b, int w, int h) {
  const auto da = dilated(a, w, h), db = dilated(b, w, h);
  std::size_t na = 0, nb = 0, near = 0, inter = 0, uni = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    na += a[i], nb += b[i];
    near += (a[i] && db[i]) + (b[i] && da[i]);
    inter += da[i] && db[i], uni += da[i] || db[i];
  }
  Agreement r;
  r.a = na, r.b = nb;
  if (na + nb > 0) r.agreement = static_cast<double>(near) / static_cast<double>(na + nb);
  if (uni > 0) r.iou = static_cast<double>(inter) / static_cast<double>(uni);
  return r;
}

shading::SceneOptions optionsFor(const std::string& mesh, LineTypeSet lines, int w, int h, float az) {
  shading::SceneOptions o;
  o.width = w, o.height = h;
  o.style = shading::Style::ThreeTone;
  o.camera.azimuthDeg = az, o.camera.elevationDeg = 15;
  o.camera.up = mesh == "horse" ? shading::UpAxis::Z : shading::UpAxis::Y;
  o.lines = lines;
  return o;
}

/// One thread count's timings: once per mesh (curvature, derivatives, feature edges, the line mesh,
/// Embree's BVH), then per view of an orbit of `frames` eyes.
Json timeLines(const preprocess::Mesh& mesh, const std::string& meshName, const shading::Scene& base, int frames,
               int threads) {
  const std::vector<glm::vec3>& pos = base.positions;
  Json row;
  row["threads"] = threads;
  // Once per mesh.
  auto t0 = Clock::now();
  preprocess::MeshGeometry g(pos, mesh.triangles);
  const preprocess::Curvature c = preprocess::rusinkiewicz2004(g);
  row["curvature_ms"] = msSince(t0);
  t0 = Clock::now();
  const auto d = preprocess::curvatureDerivatives(g, c);
  row["derivatives_ms"] = msSince(t0);
  t0 = Clock::now();
  const preprocess::FeatureEdges e = preprocess::featureEdges(g);
  row["feature_edges_ms"] = msSince(t0);
  LineTypeSet all;
  for (int t = 0; t < preprocess::kLineTypeCount; ++t) all.add(static_cast<LineType>(t));
  t0 = Clock::now();
  const preprocess::LineMesh lm = preprocess::makeLineMesh(pos, mesh.triangles, all);
  row["line_mesh_ms"] = msSince(t0); // all of it again, with ridges and valleys
  t0 = Clock::now();
  const reference::EmbreeScene embree(base.positions, base.indices);
  row["embree_bvh_ms"] = msSince(t0);
  (void)d, (void)e;

  // Per view: an orbit of eyes.
  auto eyeAt = [&](int k) {
    shading::SceneOptions o = optionsFor(meshName, {}, 1920, 1080, 90.0F + 360.0F * k / frames);
    return shading::orbitCamera(o.camera, 1920.0F / 1080.0F);
  };
  auto perView = [&](LineTypeSet types, const char* key) {
    preprocess::LineMesh sub = lm;
    sub.types = types;
    preprocess::LineSegments s;
    std::vector<double> ms;
    std::size_t segments = 0;
    for (int k = 0; k <= frames; ++k) {
      const glm::vec3 eye = eyeAt(k).eye;
      const auto t = Clock::now();
      preprocess::extractLines(sub, eye, s);
      if (k > 0) ms.push_back(msSince(t)); // the first is a warm-up
      segments += s.size();
    }
    row[key] = median(ms);
    row[std::string(key) + "_segments"] = segments / (frames + 1);
  };
  perView(LineTypeSet{}.add(LineType::Contour), "contour_ms");
  perView(LineTypeSet{}.add(LineType::Suggestive), "suggestive_ms");
  perView(LineTypeSet{}.add(LineType::Contour).add(LineType::Suggestive), "contour_suggestive_ms");
  perView(LineTypeSet{}.add(LineType::ApparentRidge), "apparent_ms");
  perView(LineTypeSet{}.add(LineType::Silhouette), "silhouette_ms");

  // Visibility of contours and suggestive contours by ray casts, and the vector drawing.
  shading::SceneOptions o =
      optionsFor(meshName, LineTypeSet{}.add(LineType::Contour).add(LineType::Suggestive), 1920, 1080, 90);
  shading::Scene s = shading::makeScene(mesh, o);
  std::vector<double> extract, vis, draw;
  for (int k = 0; k <= frames; ++k) {
    auto t = Clock::now();
    shading::setCamera(s, eyeAt(k)); // extracts the lines for the eye
    const double e = msSince(t);
    t = Clock::now();
    shading::Scene copy = s;
    (void)reference::applyEmbreeLineVisibility(copy, embree);
    const double v = msSince(t);
    t = Clock::now();
    (void)reference::drawLines(s, {}, &embree);
    if (k > 0) extract.push_back(e), vis.push_back(v), draw.push_back(msSince(t));
  }
  row["new_view_lines_ms"] = median(extract); // setCamera: contours and suggestive contours
  row["embree_visibility_ms"] = median(vis);  // ray casts of the view's segments (BVH built once)
  row["drawing_ms"] = median(draw);           // chaining, QI, projection
  return row;
}

/// The timing tables.
void printTimings(const Json& timing, int frames) {
  std::cout << "Once per mesh (ms): curvature (rusinkiewicz2004), derivatives, feature edges; all of makeLineMesh "
               "(with ridges and valleys); Embree's BVH\n\n| threads | curvature | derivatives | feature edges | "
               "line mesh | BVH |\n|---|---|---|---|---|---|\n";
  for (const auto& r : timing)
    std::cout << "| " << r["threads"] << " | " << fmt(r["curvature_ms"]) << " | " << fmt(r["derivatives_ms"]) << " | "
              << fmt(r["feature_edges_ms"]) << " | " << fmt(r["line_mesh_ms"]) << " | " << fmt(r["embree_bvh_ms"])
              << " |\n";
  std::cout
      << "\nPer view (ms, median of " << frames
      << " views of an orbit, 1920x1080; the BVH built once)\n\n| "
         "threads | silhouette edges | contours | suggestive | contours + suggestive | apparent ridges | new view "
         "(setCamera: contours + suggestive) | + Embree visibility | SVG drawing (chains, QI) "
         "|\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : timing)
    std::cout << "| " << r["threads"] << " | " << fmt(r["silhouette_ms"]) << " | " << fmt(r["contour_ms"]) << " | "
              << fmt(r["suggestive_ms"]) << " | " << fmt(r["contour_suggestive_ms"]) << " | " << fmt(r["apparent_ms"])
              << " | " << fmt(r["new_view_lines_ms"]) << " | " << fmt(r["embree_visibility_ms"]) << " | "
              << fmt(r["drawing_ms"]) << " |\n";
}

/// Visibility, line pixels at 640x480: the depth test against Embree's ray casts and llvmpipe's
/// (unless noGl), per mesh of `meshesList` and line type, into json["agreement"].
void agreementTable(const std::string& meshesList, bool noGl, Json& json) {
  std::unique_ptr<reference::GlContext> gl;
  if (!noGl) try {
      gl = std::make_unique<reference::GlContext>();
    } catch (const std::exception& e) {
      std::cerr << "nprt_bench_lines: no OpenGL (" << e.what() << "): no GL column\n";
    }
  Json agreement = Json::array();
  std::cout << "\nVisibility, line pixels at 640x480 (view 60,15, width 2): agreement (share within 1 px) / IoU "
               "(dilated 1 px)\n\n| mesh | type | pixels (depth) | depth vs Embree | depth vs GL | Embree vs GL "
               "|\n|---|---|---|---|---|---|\n";
  std::size_t start = 0;
  while (start <= meshesList.size()) {
    const std::size_t end = std::min(meshesList.find(',', start), meshesList.size());
    const std::string name = meshesList.substr(start, end - start);
    start = end + 1;
    const preprocess::Mesh m = preprocess::readMesh(preprocess::resolveMesh(name));
    for (const LineType t : {LineType::Silhouette, LineType::Crease, LineType::Contour, LineType::Suggestive,
                             LineType::Ridge, LineType::Valley, LineType::ApparentRidge}) {
      const shading::Scene depth = shading::makeScene(m, optionsFor(name, LineTypeSet{}.add(t), 640, 480, 60));
      if (depth.lineSegments.size() == 0) continue;
      shading::Scene ray = depth;
      (void)reference::applyEmbreeLineVisibility(ray);
      const auto a = lineMask(shading::renderCpu(depth)), b = lineMask(shading::renderCpu(ray));
      const Agreement ab = agree(a, b, 640, 480);
      Json row{{"mesh", name},          {"type", preprocess::lineTypeName(t)},    {"pixels_depth", ab.a},
               {"pixels_embree", ab.b}, {"depth_embree_agreement", ab.agreement}, {"depth_embree_iou", ab.iou}};
      std::string glCells = "- | -";
      if (gl) {
        const auto c = lineMask(reference::renderGl(*gl, depth));
        const Agreement ac = agree(a, c, 640, 480), bc = agree(b, c, 640, 480);
        row["depth_gl_agreement"] = ac.agreement, row["depth_gl_iou"] = ac.iou;
        row["embree_gl_agreement"] = bc.agreement, row["embree_gl_iou"] = bc.iou;
        glCells = fmt(ac.agreement, "%.3f") + " / " + fmt(ac.iou, "%.3f") + " | " + fmt(bc.agreement, "%.3f") + " / " +
                  fmt(bc.iou, "%.3f");
      }
      std::cout << "| " << name << " | " << preprocess::lineTypeName(t) << " | " << ab.a << " | "
                << fmt(ab.agreement, "%.3f") << " / " << fmt(ab.iou, "%.3f") << " | " << glCells << " |\n";
      agreement.push_back(row);
    }
  }
  json["agreement"] = agreement;
  if (gl) {
    json["gl_renderer"] = gl->renderer();
    std::cout << "\nGL: " << gl->renderer() << "\n";
  }
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"nprt_bench_lines: line extraction and visibility, cost and agreement"};
  std::string meshName = "horse", jsonPath, meshesList = "horse,camel,bunny,fandisk,elephant-with-holes";
  int frames = 11, maxThreads = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  bool noGl = false, noAgreement = false;
  app.add_option("--mesh", meshName, "the mesh timed")->capture_default_str();
  app.add_option("--frames", frames, "views of the orbit timed (the median is reported)")->check(CLI::Range(1, 1000));
  app.add_option("--threads", maxThreads, "the most threads (runs 1 and this)")->check(CLI::Range(1, 256));
  app.add_option("--meshes", meshesList, "the meshes of the agreement table")->capture_default_str();
  app.add_flag("--no-gl", noGl, "no OpenGL column in the agreement table");
  app.add_flag("--no-agreement", noAgreement, "the timings only");
  app.add_option("--json", jsonPath, "write every number as JSON");
  CLI11_PARSE(app, argc, argv);

  Json json;
  json["mesh"] = meshName;
  const preprocess::Mesh mesh = preprocess::readMesh(preprocess::resolveMesh(meshName));
  // The normalised positions, as scenes have them.
  const shading::Scene base = shading::makeScene(mesh, optionsFor(meshName, {}, 64, 48, 90));
  std::string cpu = "unknown";
  {
    std::ifstream f("/proc/cpuinfo");
    for (std::string line; std::getline(f, line);)
      if (line.rfind("model name", 0) == 0) {
        cpu = line.substr(line.find(':') + 2);
        break;
      }
  }
  json["cpu_model"] = cpu;
  std::cout << "# Line drawings: " << meshName << " (" << mesh.triangles.size() << " triangles)\n\n"
            << "Machine: " << cpu << ", " << std::thread::hardware_concurrency()
            << " hardware threads; `nprt_bench_lines --frames " << frames << " --threads " << maxThreads
            << "` (bench/bench_lines.cpp). Curvature lines: rusinkiewicz2004 (Max 1999 normals) and its "
               "derivatives.\n\n";

  Json timing = Json::array();
  for (const int threads : {1, maxThreads}) {
    if (threads == 1 && maxThreads == 1 && !timing.empty()) break;
    parallel::withThreads(threads, [&] { timing.push_back(timeLines(mesh, meshName, base, frames, threads)); });
  }
  json["timing"] = timing;
  printTimings(timing, frames);
  if (!noAgreement) agreementTable(meshesList, noGl, json);
  if (!jsonPath.empty()) std::ofstream(jsonPath) << json.dump(2) << '\n';
  return 0;
}
