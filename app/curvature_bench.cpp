// `nprt curvature-bench`: every estimator on every test surface, family and resolution, against
// the exact curvature (CURVATURE.md, "Metrics"). Writes results.csv, results.json, table.md and
// the plots error_vs_edge.png, error_vs_noise.png and speed.png.
//   k1, k2: RMS of (estimate - truth) over interior vertices, divided by the surface's curvature
//           scale (1/r for sphere, cylinder and torus);
//   T1:     angle to the true direction modulo 180 degrees, median, 95th percentile and share
//           above 10 degrees, where |k1 - k2| > 5% of the scale (not at umbilics);
//   speed:  vertices per second on 1 and on all threads (median of 3 runs).

#include "commands.hpp"
#include "image_io.hpp"
#include "plot.hpp"
#include "system_info.hpp"

#include "nprt/preprocess/curvature.hpp"
#include "nprt/preprocess/surfaces.hpp"

#include <nlohmann/json.hpp>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <sstream>
#include <thread>

namespace nprt::app {

namespace {
using namespace preprocess;

struct Case {
  std::string surface, family;
  int resolution; // 0, 1, 2: each halves the edge length
  std::function<TestSurface()> make;
};

std::vector<Case> cases(bool quick) {
  std::vector<Case> out;
  const int levels = quick ? 2 : 3;
  for (int l = 0; l < levels; ++l) {
    const int s = 1 << l;
    out.push_back({"sphere", "regular", l, [l] { return sphere(1.0, 2 + l); }});
    out.push_back({"cylinder", "regular", l, [s] { return cylinder(1.0, 4.0, 24 * s, 12 * s); }});
    out.push_back({"torus", "regular", l, [s] { return torus(3, 1, 48 * s, 16 * s); }});
    out.push_back({"torus", "jittered", l, [s] { return torus(3, 1, 48 * s, 16 * s, 0.3, 7); }});
    for (double noise : {0.001, 0.01, 0.1}) {
      std::ostringstream name;
      name << "noise " << noise * 100 << "%";
      out.push_back({"torus", name.str(), l, [s, noise] {
                       TestSurface t = torus(3, 1, 48 * s, 16 * s);
                       addNormalNoise(t, noise, 11);
                       return t;
                     }});
    }
  }
  return out;
}

struct Metrics {
  double k1Rms = 0, k2Rms = 0, t1Median = 0, t1P95 = 0, t1Above10 = 0, edge = 0;
  std::size_t invalid = 0, directionSamples = 0;
};

Metrics measure(const TestSurface& t, const Curvature& c) {
  Metrics m;
  double s1 = 0, s2 = 0;
  std::size_t n = 0;
  std::vector<double> ang;
  for (std::size_t i = 0; i < c.k1.size(); ++i) {
    m.invalid += !c.valid[i];
    if (t.boundary[i]) continue;
    s1 += std::pow(c.k1[i] - t.k1[i], 2), s2 += std::pow(c.k2[i] - t.k2[i], 2), ++n;
    if (!t.umbilic[i] && std::abs(t.k1[i] - t.k2[i]) > 0.05F * t.curvatureScale)
      ang.push_back(std::acos(std::min(1.0, static_cast<double>(std::abs(glm::dot(c.t1[i], t.t1[i]))))) * 180.0 /
                    3.141592653589793);
  }
  m.k1Rms = std::sqrt(s1 / static_cast<double>(std::max<std::size_t>(n, 1))) / t.curvatureScale;
  m.k2Rms = std::sqrt(s2 / static_cast<double>(std::max<std::size_t>(n, 1))) / t.curvatureScale;
  std::sort(ang.begin(), ang.end());
  m.directionSamples = ang.size();
  if (!ang.empty()) {
    m.t1Median = ang[ang.size() / 2];
    m.t1P95 = ang[std::min(ang.size() - 1, ang.size() * 95 / 100)];
    m.t1Above10 = static_cast<double>(std::count_if(ang.begin(), ang.end(), [](double a) { return a > 10; })) /
                  static_cast<double>(ang.size());
  }
  m.edge = meanEdgeLength(t.mesh);
  return m;
}

double verticesPerSecond(const std::string& estimator, NormalWeighting normals, const TestSurface& t, int threads) {
  tbb::task_arena arena(threads);
  std::vector<double> s;
  for (int r = 0; r < 3; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    arena.execute([&] { (void)estimateCurvature(estimator, t.mesh.positions, t.mesh.triangles, {normals}); });
    s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(s.begin(), s.end());
  return static_cast<double>(t.mesh.positions.size()) / s[1];
}
} // namespace

int runCurvatureBench(const CurvatureBenchOptions& o, int threads) {
  struct Estimator {
    std::string name;
    NormalWeighting normals;
  };
  const std::vector<Estimator> estimators = {{"taubin1995", NormalWeighting::Area},
                                             {"rusinkiewicz2004", NormalWeighting::Area},
                                             {"rusinkiewicz2004", NormalWeighting::Max1999},
                                             {"meyer2003", NormalWeighting::Max1999},
                                             {"quadric", NormalWeighting::Max1999}};
  const auto all = cases(o.quick);
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  std::string csv = "estimator,normals,surface,family,resolution,vertices,mean_edge,k1_rms,k2_rms,t1_median_deg,"
                    "t1_p95_deg,t1_above10,invalid,vertices_per_s_1,vertices_per_s_all\n";
  std::size_t done = 0;
  const std::size_t total = all.size() * estimators.size();
  for (const Case& c : all) {
    const TestSurface t = c.make();
    for (const Estimator& e : estimators) {
      const Curvature k = estimateCurvature(e.name, t.mesh.positions, t.mesh.triangles, {e.normals});
      const Metrics m = measure(t, k);
      // Speed once per estimator, on the finest regular torus.
      double v1 = 0, vn = 0;
      if (c.surface == "torus" && c.family == "regular" && c.resolution == (o.quick ? 1 : 2)) {
        v1 = verticesPerSecond(e.name, e.normals, t, 1);
        vn = verticesPerSecond(e.name, e.normals, t, threads);
      }
      const char* normals = e.normals == NormalWeighting::Area ? "area" : "max1999";
      std::ostringstream row;
      row << e.name << ',' << normals << ',' << c.surface << ',' << c.family << ',' << c.resolution << ','
          << t.mesh.positions.size() << ',' << m.edge << ',' << m.k1Rms << ',' << m.k2Rms << ',' << m.t1Median << ','
          << m.t1P95 << ',' << m.t1Above10 << ',' << m.invalid << ',' << v1 << ',' << vn << '\n';
      csv += row.str();
      results.push_back({{"estimator", e.name},
                         {"normals", normals},
                         {"surface", c.surface},
                         {"family", c.family},
                         {"resolution", c.resolution},
                         {"vertices", t.mesh.positions.size()},
                         {"mean_edge", m.edge},
                         {"k1_rms", m.k1Rms},
                         {"k2_rms", m.k2Rms},
                         {"t1_median_deg", m.t1Median},
                         {"t1_p95_deg", m.t1P95},
                         {"t1_above10", m.t1Above10},
                         {"invalid", m.invalid},
                         {"vertices_per_s_1", v1},
                         {"vertices_per_s_all", vn}});
      std::cerr << "\rnprt: curvature-bench " << ++done << "/" << total << std::flush;
    }
  }
  std::cerr << '\n';

  // table.md: the finest resolution of each surface and family, every estimator.
  std::ostringstream md;
  md << "# Curvature estimators against exact curvature\n\n"
     << "`nprt curvature-bench" << (o.quick ? " --quick" : "") << "` on " << cpuModel() << ", " << threads
     << " threads. k1, k2: RMS error / (1/r) over interior vertices; T1: degrees modulo 180 where |k1 - k2| > 5% of "
        "1/r.\n"
     << "Torus R = 3, r = 1; jittered: up to 0.3 grid steps on the surface; noise: along the normal, x mean edge "
        "length.\n\n"
     << "| surface, family, vertices | estimator | normals | k1 RMS | k2 RMS | T1 median | T1 p95 | T1 > 10 deg |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  const int finest = o.quick ? 1 : 2;
  for (const auto& r : results)
    if (r["resolution"] == finest) {
      char line[512];
      std::snprintf(line, sizeof line, "| %s, %s, %zu | %s | %s | %.4f | %.4f | %.2f | %.2f | %.1f%% |\n",
                    r["surface"].get<std::string>().c_str(), r["family"].get<std::string>().c_str(),
                    r["vertices"].get<std::size_t>(), r["estimator"].get<std::string>().c_str(),
                    r["normals"].get<std::string>().c_str(), r["k1_rms"].get<double>(), r["k2_rms"].get<double>(),
                    r["t1_median_deg"].get<double>(), r["t1_p95_deg"].get<double>(),
                    100 * r["t1_above10"].get<double>());
      md << line;
    }
  md << "\n## Convergence on the regular torus (k1 RMS as the edge halves)\n\n| estimator | normals |";
  for (int l = 0; l <= finest; ++l) md << " level " << l << " |";
  md << " last ratio |\n|---|---|";
  for (int l = 0; l <= finest + 1; ++l) md << "---|";
  md << '\n';
  for (const Estimator& e : estimators) {
    const char* normals = e.normals == NormalWeighting::Area ? "area" : "max1999";
    std::vector<double> k;
    for (const auto& r : results)
      if (r["estimator"] == e.name && r["normals"] == normals && r["surface"] == "torus" && r["family"] == "regular")
        k.push_back(r["k1_rms"].get<double>());
    md << "| " << e.name << " | " << normals << " |";
    for (double v : k) md << ' ' << v << " |";
    md << ' ' << (k.size() >= 2 ? k[k.size() - 2] / k.back() : 0.0) << " |\n";
  }
  md << "\n## Speed (finest regular torus, normals included)\n\n| estimator | normals | vertices/s, 1 thread | "
        "vertices/s, "
     << threads << " threads |\n|---|---|---|---|\n";
  for (const auto& r : results)
    if (r["vertices_per_s_1"].get<double>() > 0)
      md << "| " << r["estimator"].get<std::string>() << " | " << r["normals"].get<std::string>() << " | "
         << r["vertices_per_s_1"].get<double>() / 1e6 << " M | " << r["vertices_per_s_all"].get<double>() / 1e6
         << " M |\n";

  const std::filesystem::path dir = o.out;
  // Plots: k1 error against edge length (regular torus; the slope is the convergence order),
  // against normal noise (finest torus), and speed.
  const std::array<std::array<float, 3>, 5> colours = {
      {{0.85F, 0.1F, 0.1F}, {0.95F, 0.6F, 0.1F}, {0.1F, 0.5F, 0.1F}, {0.5F, 0.2F, 0.7F}, {0.1F, 0.3F, 0.9F}}};
  std::vector<Series> byEdge, byNoise;
  std::vector<std::pair<std::string, double>> speed;
  for (std::size_t k = 0; k < estimators.size(); ++k) {
    const Estimator& e = estimators[k];
    const std::string normals = e.normals == NormalWeighting::Area ? "area" : "max1999";
    std::string label = e.name;
    label.append(" (").append(normals).append(")");
    Series se{label, colours[k], {}}, sn = se;
    for (const auto& r : results) {
      if (r["estimator"] != e.name || r["normals"] != normals || r["surface"] != "torus") continue;
      const std::string family = r["family"].get<std::string>();
      if (family == "regular") se.points.emplace_back(r["mean_edge"].get<double>(), r["k1_rms"].get<double>());
      if (r["resolution"] == finest && family.rfind("noise", 0) == 0)
        sn.points.emplace_back(std::stod(family.substr(6)) / 100.0, r["k1_rms"].get<double>());
      if (r["vertices_per_s_1"].get<double>() > 0) {
        speed.emplace_back(std::string(label).append(", 1 thread"), r["vertices_per_s_1"].get<double>() / 1e6);
        speed.emplace_back(std::string(label).append(", ").append(std::to_string(threads)).append(" threads"),
                           r["vertices_per_s_all"].get<double>() / 1e6);
      }
    }
    std::sort(se.points.begin(), se.points.end());
    std::sort(sn.points.begin(), sn.points.end());
    byEdge.push_back(se);
    byNoise.push_back(sn);
  }
  writeLogLogPlot(dir / "error_vs_edge.png", "k1 RMS error / (1/r), regular torus", "mean edge length", "k1 RMS",
                  byEdge);
  writeLogLogPlot(dir / "error_vs_noise.png", "k1 RMS error / (1/r), torus with normal noise",
                  "noise / mean edge length", "k1 RMS", byNoise);
  writeBarPlot(dir / "speed.png", "Estimator speed, finest regular torus", "million vertices per second", speed);
  writeText(dir / "results.csv", csv);
  writeText(dir / "results.json", results.dump(2) + "\n");
  writeText(dir / "table.md", md.str());
  std::cout << md.str();
  return 0;
}

} // namespace nprt::app
