// `nprt curvature-bench`: every estimator on every test surface, family and resolution, against
// the exact curvature (CURVATURE.md, "Metrics"), CGAL's jet fitting among them as the peer.
// Writes results.csv, results.json, table.md, the plots error_vs_edge.png (regular and jittered
// torus), error_vs_noise.png, speed.png, and horse_pencil_estimators.png (the pencil style with
// each estimator's T1, side by side).
//   k1, k2: RMS of (estimate - truth) over interior vertices / the surface's scale (1/r for
//           sphere, cylinder and torus; RMS |k| over interior vertices for the others); the
//           boundary's k1 RMS separately;
//   T1:     angle to the true direction modulo 180 degrees: median, 95th percentile and share
//           above 10 degrees, where |k1 - k2| > 5% of the scale (not at or near umbilics);
//   speed:  vertices per second on 1 and on all threads (median of 3 runs, normals included),
//           on the finest regular torus, and as a ratio to CGAL's d = 2 jet.

#include "commands.hpp"
#include "image_io.hpp"
#include "plot.hpp"
#include "system_info.hpp"

#include "nprt/core/error.hpp"
#include "nprt/core/parallel.hpp"
#include "nprt/preprocess/curvature.hpp"
#include "nprt/preprocess/mesh_io.hpp"
#include "nprt/preprocess/surfaces.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>

namespace nprt::app {

namespace {
using namespace preprocess;
using Json = nlohmann::ordered_json;

struct Estimator {
  std::string label; ///< unique: name and parameters
  std::string name;
  EstimatorOptions options;
};

std::vector<Estimator> estimators() {
  using W = NormalWeighting;
  return {{"taubin1995 (area)", "taubin1995", {W::Area}},
          {"rusinkiewicz2004 (area)", "rusinkiewicz2004", {W::Area}},
          {"rusinkiewicz2004 (angle)", "rusinkiewicz2004", {W::Angle}},
          {"rusinkiewicz2004 (max1999)", "rusinkiewicz2004", {W::Max1999}},
          {"meyer2003 (max1999)", "meyer2003", {W::Max1999}},
          {"quadric 2-ring", "quadric", {W::Max1999, 2}},
          {"normal-cycle 1-ring", "normal-cycle", {W::Max1999, 1}},
          {"cgal-jet d2 2-ring", "cgal-jet", {W::Max1999, 2, 2}},
          {"cgal-jet d4 3-ring", "cgal-jet", {W::Max1999, 3, 4}}};
}
constexpr const char* kPeer = "cgal-jet d2 2-ring";

// Families: the three samplings, and normal noise (on the regular mesh) at 0.1%, 1%, 10% of the
// mean edge length.
struct Family {
  std::string name;
  Sampling sampling;
  double noise;
};
const std::vector<Family>& families() {
  static const std::vector<Family> f = {{"regular", Sampling::Regular, 0},     {"jittered", Sampling::Jittered, 0},
                                        {"irregular", Sampling::Irregular, 0}, {"noise 0.1%", Sampling::Regular, 0.001},
                                        {"noise 1%", Sampling::Regular, 0.01}, {"noise 10%", Sampling::Regular, 0.1}};
  return f;
}

double verticesPerSecond(const Estimator& e, const TestSurface& t, int threads) {
  std::vector<double> s;
  for (int r = 0; r < 3; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    parallel::withThreads(threads,
                          [&] { (void)estimateCurvature(e.name, t.mesh.positions, t.mesh.triangles, e.options); });
    s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(s.begin(), s.end());
  return static_cast<double>(t.mesh.positions.size()) / s[1];
}

const Json* find(const Json& results, const std::string& estimator, const std::string& surface,
                 const std::string& family, int level) {
  for (const Json& r : results)
    if (r["estimator"] == estimator && r["surface"] == surface && r["family"] == family && r["level"] == level)
      return &r;
  return nullptr;
}

std::string fixed(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

// Three significant digits: errors span 1e-5 .. 10.
std::string sig(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}
// T1 only where directions are defined (not on the all-umbilic sphere).
std::string angle(const Json& r, const char* key) {
  return r["direction_samples"].get<std::size_t>() > 0 ? fixed(r[key].get<double>(), 2) : "-";
}

std::string tableMarkdown(const Json& results, const std::vector<Estimator>& est, int finest, int threads, bool quick) {
  std::ostringstream md;
  md << "# Curvature estimators against exact curvature\n\n"
     << "`nprt curvature-bench" << (quick ? " --quick" : "") << "` on " << cpuModel() << ", " << threads
     << " threads.\n\n"
     << "k1, k2: RMS error over interior vertices divided by the surface's scale (1/r for the sphere, cylinder "
        "and torus, RMS |k| over interior vertices for the ellipsoid and the Monge patches). T1: degrees modulo 180, "
        "where |k1 - k2| > 5% of the scale. Surfaces: sphere r = 1, ellipsoid (2, 1.5, 1), open cylinder r = 1, "
        "h = 4, torus R = 3, r = 1, hyperbolic paraboloid z = (x^2 - y^2)/2 and monkey saddle z = x^3 - 3xy^2 over "
        "[-1, 1]^2. Families: regular grid or subdivision; jittered, every vertex moved on the surface by up to "
        "0.3 grid steps; irregular, as many random points Delaunay-triangulated (CGAL); noise along the normal "
        "x mean edge length. Seeded: the same tables on every run.\n";
  // The headline: CURVATURE.md's reference case.
  const std::string headline = "torus";
  const Json* head = find(results, est[0].label, headline, "jittered", finest);
  md << "\n## Headline: the jittered torus, " << (head ? (*head)["vertices"].get<std::size_t>() : 0)
     << " vertices (CURVATURE.md's case; 12,288 at the full run's finest level)\n\n"
     << "| estimator | k1 RMS | k2 RMS | T1 median | T1 p95 | T1 > 10 deg | M vertices/s, 1 thread | x " << kPeer
     << " |\n|---|---|---|---|---|---|---|---|\n";
  double peer = 0;
  for (const Json& r : results)
    if (r["estimator"] == kPeer && r["vertices_per_s_1"].get<double>() > 0) peer = r["vertices_per_s_1"].get<double>();
  for (const Estimator& e : est) {
    const Json* r = find(results, e.label, headline, "jittered", finest);
    double speed = 0;
    for (const Json& s : results)
      if (s["estimator"] == e.label && s["vertices_per_s_1"].get<double>() > 0)
        speed = s["vertices_per_s_1"].get<double>();
    if (!r) continue;
    md << "| " << e.label << " | " << sig((*r)["k1_rms"]) << " | " << sig((*r)["k2_rms"]) << " | "
       << angle(*r, "t1_median_deg") << " | " << angle(*r, "t1_p95_deg") << " | "
       << fixed(100 * (*r)["t1_above10"].get<double>(), 1) << "% | " << fixed(speed / 1e6, 3) << " | "
       << (peer > 0 ? fixed(speed / peer, 1) : "-") << " |\n";
  }
  // Per surface: estimators x families at the finest level.
  for (std::string_view surface : testSurfaceNames()) {
    const Json* any = find(results, est[0].label, std::string(surface), "regular", finest);
    if (!any) continue;
    md << "\n## " << surface << ", " << (*any)["vertices"].get<std::size_t>() << " vertices (scale "
       << fixed((*any)["curvature_scale"], 3) << "): k1 RMS / T1 median (degrees)\n\n| estimator |";
    for (const Family& f : families()) md << ' ' << f.name << " |";
    md << " boundary k1 (regular) |\n|---|";
    for (std::size_t k = 0; k <= families().size(); ++k) md << "---|";
    md << '\n';
    for (const Estimator& e : est) {
      md << "| " << e.label << " |";
      for (const Family& f : families()) {
        const Json* r = find(results, e.label, std::string(surface), f.name, finest);
        md << ' ' << (r ? sig((*r)["k1_rms"]) + " / " + angle(*r, "t1_median_deg") : "-") << " |";
      }
      const Json* r = find(results, e.label, std::string(surface), "regular", finest);
      md << ' ' << (r && (*r)["boundary_vertices"].get<std::size_t>() > 0 ? sig((*r)["k1_rms_boundary"]) : "-")
         << " |\n";
    }
  }
  // Convergence: the k1 error's fall when the edge halves, regular and jittered.
  for (const char* family : {"regular", "jittered"}) {
    md << "\n## Convergence, " << family << ": k1 RMS at the finest level (its fall over the last halving)\n\n"
       << "| estimator |";
    for (std::string_view s : testSurfaceNames()) md << ' ' << s << " |";
    md << "\n|---|";
    for (std::size_t k = 0; k < testSurfaceNames().size(); ++k) md << "---|";
    md << '\n';
    for (const Estimator& e : est) {
      md << "| " << e.label << " |";
      for (std::string_view s : testSurfaceNames()) {
        const Json* a = find(results, e.label, std::string(s), family, finest - 1);
        const Json* b = find(results, e.label, std::string(s), family, finest);
        if (!a || !b) {
          md << " - |";
          continue;
        }
        const double ka = (*a)["k1_rms"], kb = (*b)["k1_rms"];
        // Below 1e-5 the estimate is exact up to float rounding: no ratio.
        md << ' ' << sig(kb) << (kb > 1e-5 ? " (" + fixed(ka / kb, 1) + "x)" : " (exact)") << " |";
      }
      md << '\n';
    }
  }
  md << "\n## Speed (finest regular torus, normals included, median of 3)\n\n| estimator | M vertices/s, 1 thread | "
        "M vertices/s, "
     << threads << " threads | x " << kPeer << " (1 thread) |\n|---|---|---|---|\n";
  for (const Json& r : results)
    if (r["vertices_per_s_1"].get<double>() > 0)
      md << "| " << r["estimator"].get<std::string>() << " | " << fixed(r["vertices_per_s_1"].get<double>() / 1e6, 3)
         << " | " << fixed(r["vertices_per_s_all"].get<double>() / 1e6, 3) << " | "
         << (peer > 0 ? fixed(r["vertices_per_s_1"].get<double>() / peer, 1) : "-") << " |\n";
  return md.str();
}

// The horse in the pencil style with each estimator's T1 (the visual consequence of the choice).
void writeHorseMontage(const std::filesystem::path& path, const std::vector<Estimator>& est, bool quick) {
  SceneArgs a;
  a.mesh = "horse";
  a.up = "z";
  a.view = "90,10";
  a.style = "pencil";
  a.distance = 1.5F; // the torso, where the strokes' directions show
  a.width = quick ? 240 : 480;
  a.height = quick ? 180 : 360;
  try {
    (void)resolveMesh(a.mesh);
  } catch (const Error&) {
    std::cerr << "nprt: curvature-bench: no horse mesh found (NPRT_MODEL_PATH); the side-by-side renders are skipped\n";
    return;
  }
  std::vector<raster::Framebuffer> images;
  std::vector<std::string> labels;
  for (const Estimator& e : est) {
    if (e.label == "rusinkiewicz2004 (area)" || e.label == "rusinkiewicz2004 (angle)") continue; // one of each
    a.estimator.name = e.name;
    a.estimator.normals = normalWeightingName(e.options.normals);
    a.estimator.rings = e.options.rings;
    a.estimator.degree = e.options.degree;
    images.push_back(shading::renderCpu(loadScene(a).scene));
    labels.push_back(e.label);
  }
  std::vector<Tile> tiles;
  for (std::size_t k = 0; k < images.size(); ++k) tiles.push_back({labels[k], &images[k]});
  writeMontage(path,
               "Pencil style, strokes along each estimator's T1 (horse, CPU renderer, view 90,10, distance 1.5, " +
                   std::to_string(a.width) + "x" + std::to_string(a.height) + ")",
               tiles, 4);
}
} // namespace

int runCurvatureBench(const CurvatureBenchOptions& o, int threads) {
  const std::vector<Estimator> est = estimators();
  const int levels = o.quick ? 2 : 3, finest = levels - 1;
  Json results = Json::array();
  std::string csv = "estimator,name,normals,rings,degree,surface,family,level,vertices,mean_edge,curvature_scale,"
                    "k1_rms,k2_rms,k1_rms_boundary,t1_median_deg,t1_p95_deg,t1_above10,direction_samples,invalid,"
                    "vertices_per_s_1,vertices_per_s_all\n";
  std::size_t done = 0;
  const std::size_t total = testSurfaceNames().size() * families().size() * static_cast<std::size_t>(levels);
  const auto start = std::chrono::steady_clock::now();
  for (std::string_view surface : testSurfaceNames())
    for (int level = 0; level < levels; ++level)
      for (const Family& f : families()) {
        TestSurface t = testSurface(surface, level, f.sampling, 7);
        if (f.noise > 0) addNormalNoise(t, f.noise, 11);
        std::size_t boundary = 0;
        for (auto b : t.boundary) boundary += b;
        for (const Estimator& e : est) {
          const Curvature k = estimateCurvature(e.name, t.mesh.positions, t.mesh.triangles, e.options);
          const CurvatureError m = curvatureError(t, k);
          double v1 = 0, vn = 0; // speed once per estimator, on the finest regular torus
          if (surface == "torus" && f.name == "regular" && level == finest) {
            v1 = verticesPerSecond(e, t, 1);
            vn = verticesPerSecond(e, t, threads);
          }
          const double edge = meanEdgeLength(t.mesh);
          Json r = {{"estimator", e.label},
                    {"name", e.name},
                    {"normals", normalWeightingName(e.options.normals)},
                    {"rings", e.options.rings},
                    {"degree", e.options.degree},
                    {"surface", std::string(surface)},
                    {"family", f.name},
                    {"level", level},
                    {"vertices", t.mesh.positions.size()},
                    {"boundary_vertices", boundary},
                    {"mean_edge", edge},
                    {"curvature_scale", t.curvatureScale},
                    {"k1_rms", m.k1Rms},
                    {"k2_rms", m.k2Rms},
                    {"k1_rms_boundary", m.k1RmsBoundary},
                    {"t1_median_deg", m.t1Median},
                    {"t1_p95_deg", m.t1P95},
                    {"t1_above10", m.t1Above10},
                    {"direction_samples", m.directionSamples},
                    {"invalid", m.invalid},
                    {"vertices_per_s_1", v1},
                    {"vertices_per_s_all", vn}};
          std::ostringstream row;
          row.precision(9);
          row << '"' << e.label << "\"," << e.name << ',' << normalWeightingName(e.options.normals) << ','
              << e.options.rings << ',' << e.options.degree << ',' << surface << ',' << f.name << ',' << level << ','
              << t.mesh.positions.size() << ',' << edge << ',' << t.curvatureScale << ',' << m.k1Rms << ',' << m.k2Rms
              << ',' << m.k1RmsBoundary << ',' << m.t1Median << ',' << m.t1P95 << ',' << m.t1Above10 << ','
              << m.directionSamples << ',' << m.invalid << ',' << v1 << ',' << vn << '\n';
          csv += row.str();
          results.push_back(std::move(r));
        }
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::cerr << "\rnprt: curvature-bench " << ++done << "/" << total << " meshes (" << surface << ", level "
                  << level << ", " << f.name << "), " << fixed(s, 1) << " s          " << std::flush;
      }
  std::cerr << '\n';

  const std::filesystem::path dir = o.out;
  // Plots: k1 error against edge length on the regular and the jittered torus (the slope is the
  // order: 2 for a consistent second-order estimator, 0 for one that does not converge), against
  // normal noise on the finest torus, and speed.
  const std::array<std::array<float, 3>, 9> colours = {{{0.85F, 0.1F, 0.1F},
                                                        {0.95F, 0.6F, 0.1F},
                                                        {0.75F, 0.75F, 0.0F},
                                                        {0.1F, 0.55F, 0.1F},
                                                        {0.5F, 0.2F, 0.7F},
                                                        {0.1F, 0.3F, 0.9F},
                                                        {0.0F, 0.7F, 0.7F},
                                                        {0.4F, 0.4F, 0.4F},
                                                        {0.0F, 0.0F, 0.0F}}};
  std::vector<Series> regular, jittered, noise;
  std::vector<std::pair<std::string, double>> speed;
  for (std::size_t k = 0; k < est.size(); ++k) {
    Series sr{est[k].label, colours[k % colours.size()], {}}, sj = sr, sn = sr;
    for (const Json& r : results) {
      if (r["estimator"] != est[k].label || r["surface"] != "torus") continue;
      const std::string family = r["family"];
      const double k1 = std::max(r["k1_rms"].get<double>(), 1e-9);
      if (family == "regular") sr.points.emplace_back(r["mean_edge"].get<double>(), k1);
      if (family == "jittered") sj.points.emplace_back(r["mean_edge"].get<double>(), k1);
      if (r["level"] == finest && family.rfind("noise", 0) == 0)
        sn.points.emplace_back(std::stod(family.substr(6)) / 100.0, k1);
      if (r["vertices_per_s_1"].get<double>() > 0) {
        speed.emplace_back(est[k].label + ", 1 thread", r["vertices_per_s_1"].get<double>() / 1e6);
        speed.emplace_back(est[k].label + ", " + std::to_string(threads) + " threads",
                           r["vertices_per_s_all"].get<double>() / 1e6);
      }
    }
    for (Series* s : {&sr, &sj, &sn}) std::sort(s->points.begin(), s->points.end());
    regular.push_back(sr), jittered.push_back(sj), noise.push_back(sn);
  }
  writeLogLogPlot(dir / "error_vs_edge.png", "k1 RMS error / (1/r), regular torus", "mean edge length", "k1 RMS",
                  regular);
  writeLogLogPlot(dir / "error_vs_edge_jittered.png", "k1 RMS error / (1/r), jittered torus", "mean edge length",
                  "k1 RMS", jittered);
  writeLogLogPlot(dir / "error_vs_noise.png", "k1 RMS error / (1/r), torus with normal noise",
                  "noise / mean edge length", "k1 RMS", noise);
  writeBarPlot(dir / "speed.png", "Estimator speed, finest regular torus (" + std::to_string(threads) + " threads)",
               "million vertices per second (log scale)", speed, true);
  std::cerr << "nprt: curvature-bench: rendering the horse with each estimator\n";
  writeHorseMontage(dir / "horse_pencil_estimators.png", est, o.quick);
  writeText(dir / "results.csv", csv);
  writeText(dir / "results.json", results.dump(1) + "\n");
  const std::string md = tableMarkdown(results, est, finest, threads, o.quick);
  writeText(dir / "table.md", md);
  std::cout << md;
  return 0;
}

} // namespace nprt::app
