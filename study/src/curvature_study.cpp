#include "nprt/study/curvature_study.hpp"

#include "nprt/core/error.hpp"
#include "nprt/core/parallel.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

namespace nprt::study {

using namespace preprocess;
using namespace surfaces;
using Json = nlohmann::ordered_json;

const std::vector<Configuration>& configurations() {
  using W = NormalWeighting;
  static const std::vector<Configuration> c = [] {
    std::vector<Configuration> c = {{"taubin1995 (area)", "taubin1995", {W::Area}},
                                    {"rusinkiewicz2004 (area)", "rusinkiewicz2004", {W::Area}},
                                    {"rusinkiewicz2004 (angle)", "rusinkiewicz2004", {W::Angle}},
                                    {"rusinkiewicz2004 (max1999)", "rusinkiewicz2004", {W::Max1999}},
                                    {"meyer2003 (max1999)", "meyer2003", {W::Max1999}},
                                    {"quadric 2-ring", "quadric", {W::Max1999, 2}},
                                    {"normal-cycle 1-ring", "normal-cycle", {W::Max1999, 1}},
                                    {"cgal-jet d2 2-ring", "cgal-jet", {W::Max1999, 2, 2}},
                                    {"cgal-jet d4 3-ring", "cgal-jet", {W::Max1999, 3, 4}}};
    // Every other estimator of the registry at its defaults: adding one to the registry adds it
    // to the study.
    for (const EstimatorInfo& e : estimators())
      if (std::none_of(c.begin(), c.end(), [&](const Configuration& k) { return k.name == e.name; }))
        c.push_back({std::string(e.name), std::string(e.name), {e.defaultNormals}});
    return c;
  }();
  return c;
}

const std::vector<Family>& families() {
  static const std::vector<Family> f = {{"regular", Sampling::Regular, 0},     {"jittered", Sampling::Jittered, 0},
                                        {"irregular", Sampling::Irregular, 0}, {"noise 0.1%", Sampling::Regular, 0.001},
                                        {"noise 1%", Sampling::Regular, 0.01}, {"noise 10%", Sampling::Regular, 0.1}};
  return f;
}

namespace {
double verticesPerSecond(const Configuration& e, const TestSurface& t, int threads) {
  std::vector<double> s;
  for (int r = 0; r < 3; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    // A fresh geometry each time: the speed includes the normals and adjacency.
    parallel::withThreads(threads,
                          [&] { (void)estimateCurvature(e.name, t.mesh.positions, t.mesh.triangles, e.options); });
    s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(s.begin(), s.end());
  return static_cast<double>(t.mesh.positions.size()) / s[1];
}
} // namespace

std::string threadsLabel(int threads) { return std::to_string(threads) + (threads == 1 ? " thread" : " threads"); }

std::size_t stepCount(bool quick) { return testSurfaceNames().size() * families().size() * (quick ? 2 : 3); }

std::vector<Row> run(bool quick, int threads, const StepDone& stepDone) {
  const int levels = quick ? 2 : 3, finest = levels - 1;
  std::vector<Row> rows;
  for (std::string_view surface : testSurfaceNames())
    for (int level = 0; level < levels; ++level)
      for (const Family& f : families()) {
        TestSurface t = testSurface(surface, level, f.sampling, 7);
        if (f.noise > 0) addNormalNoise(t, f.noise, 11);
        MeshGeometry geometry(t.mesh.positions, t.mesh.triangles); // shared by the nine configurations
        std::size_t boundary = 0;
        for (auto b : t.boundary) boundary += b;
        const double edge = meanEdgeLength(t.mesh);
        for (const Configuration& e : configurations()) {
          const CurvatureError m = curvatureError(t, estimateCurvature(e.name, geometry, e.options));
          Row r{e.label,
                e.name,
                normalWeightingName(e.options.normals),
                e.options.rings,
                e.options.degree,
                std::string(surface),
                f.name,
                level,
                t.mesh.positions.size(),
                boundary,
                edge,
                t.curvatureScale,
                m.k1Rms,
                m.k2Rms,
                m.k1RmsBoundary,
                m.t1Median,
                m.t1P95,
                m.t1Above10,
                m.directionSamples,
                m.invalid};
          if (surface == "torus" && f.name == "regular" && level == finest) { // speed once per configuration
            r.verticesPerS1 = verticesPerSecond(e, t, 1);
            r.verticesPerSAll = threads == 1 ? r.verticesPerS1 : verticesPerSecond(e, t, threads);
          }
          rows.push_back(std::move(r));
        }
        if (stepDone) stepDone(std::string(surface) + ", level " + std::to_string(level) + ", " + f.name);
      }
  return rows;
}

std::string toJson(const std::vector<Row>& rows) {
  Json a = Json::array();
  for (const Row& r : rows) {
    Json o = Json::object();
    Row::fields(r, [&](const char* name, const auto& v, Row::Csv) { o[name] = v; });
    a.push_back(std::move(o));
  }
  return a.dump(1) + "\n";
}

std::string toCsv(const std::vector<Row>& rows) {
  std::string csv;
  const Row header;
  Row::fields(header, [&](const char* name, const auto&, Row::Csv c) {
    if (c != Row::Csv::None) csv.append(csv.empty() ? "" : ",").append(name);
  });
  csv += '\n';
  for (const Row& r : rows) {
    std::ostringstream line;
    line.precision(9);
    bool first = true;
    Row::fields(r, [&](const char*, const auto& v, Row::Csv c) {
      if (c == Row::Csv::None) return;
      if (!first) line << ',';
      first = false;
      if (c == Row::Csv::Quoted)
        line << '"' << v << '"';
      else
        line << v;
    });
    csv += line.str() + '\n';
  }
  return csv;
}

std::vector<Row> readJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw FileError(path.string(), 0, "cannot open the study's results");
  try {
    const Json a = Json::parse(in);
    if (!a.is_array()) throw FileError(path.string(), 0, "expected an array of result rows");
    std::vector<Row> rows;
    for (const Json& o : a) {
      Row r;
      Row::fields(r, [&](const char* name, auto& v, Row::Csv) { o.at(name).get_to(v); });
      rows.push_back(std::move(r));
    }
    return rows;
  } catch (const nlohmann::json::exception& e) {
    throw FileError(path.string(), 0, std::string("expected the study's result rows: ") + e.what());
  }
}

namespace {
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
std::string angle(const Row& r, double Row::*field) { return r.directionSamples > 0 ? fixed(r.*field, 2) : "-"; }

// The rows by (configuration, surface, family, level).
class Index {
public:
  explicit Index(const std::vector<Row>& rows) {
    for (const Row& r : rows) byKey_[{r.estimator, r.surface, r.family, r.level}] = &r;
  }
  const Row* find(const std::string& estimator, std::string_view surface, const std::string& family, int level) const {
    auto it = byKey_.find({estimator, std::string(surface), family, level});
    return it == byKey_.end() ? nullptr : it->second;
  }

private:
  std::map<std::tuple<std::string, std::string, std::string, int>, const Row*> byKey_;
};

int finestLevel(const std::vector<Row>& rows) {
  int finest = 0;
  for (const Row& r : rows) finest = std::max(finest, r.level);
  return finest;
}

// Each configuration's speed row (its one row with a speed), or 0.
double speedOf(const std::vector<Row>& rows, const std::string& label) {
  double speed = 0;
  for (const Row& r : rows)
    if (r.estimator == label && r.verticesPerS1 > 0) speed = r.verticesPerS1;
  return speed;
}
} // namespace

std::string tableMarkdown(const std::vector<Row>& rows, const std::string& machine, int threads, bool quick) {
  const std::vector<Configuration>& est = configurations();
  const Index index(rows);
  const int finest = finestLevel(rows);
  std::ostringstream md;
  md << "# Curvature estimators against exact curvature\n\n"
     << "`nprt curvature-bench" << (quick ? " --quick" : "") << "` on " << machine << ", " << threadsLabel(threads)
     << ".\n\n"
     << "k1, k2: RMS error over interior vertices divided by the surface's scale (1/r for the sphere, cylinder "
        "and torus, RMS |k| over interior vertices for the ellipsoid and the Monge patches). T1: degrees modulo 180, "
        "where |k1 - k2| > 5% of the scale. Surfaces: sphere r = 1, ellipsoid (2, 1.5, 1), open cylinder r = 1, "
        "h = 4, torus R = 3, r = 1, hyperbolic paraboloid z = (x^2 - y^2)/2 and monkey saddle z = x^3 - 3xy^2 over "
        "[-1, 1]^2. Families: regular grid or subdivision; jittered, every vertex moved on the surface by up to "
        "0.3 grid steps; irregular, as many random points Delaunay-triangulated (CGAL); noise along the normal "
        "x mean edge length. Seeded: the same tables on every run.\n";
  // The headline: CURVATURE.md's reference case.
  const std::string headline = "torus";
  const Row* head = index.find(est[0].label, headline, "jittered", finest);
  md << "\n## Headline: the jittered torus, " << (head ? head->vertices : 0)
     << " vertices (CURVATURE.md's case; 12,288 at the full run's finest level)\n\n"
     << "| estimator | k1 RMS | k2 RMS | T1 median | T1 p95 | T1 > 10 deg | M vertices/s, 1 thread | x " << kPeer
     << " |\n|---|---|---|---|---|---|---|---|\n";
  const double peer = speedOf(rows, kPeer);
  for (const Configuration& e : est) {
    const Row* r = index.find(e.label, headline, "jittered", finest);
    const double speed = speedOf(rows, e.label);
    if (!r) continue;
    md << "| " << e.label << " | " << sig(r->k1Rms) << " | " << sig(r->k2Rms) << " | " << angle(*r, &Row::t1MedianDeg)
       << " | " << angle(*r, &Row::t1P95Deg) << " | " << fixed(100 * r->t1Above10, 1) << "% | " << fixed(speed / 1e6, 3)
       << " | " << (peer > 0 ? fixed(speed / peer, 1) : "-") << " |\n";
  }
  // Per surface: configurations x families at the finest level.
  for (std::string_view surface : testSurfaceNames()) {
    const Row* any = index.find(est[0].label, surface, "regular", finest);
    if (!any) continue;
    md << "\n## " << surface << ", " << any->vertices << " vertices (scale " << fixed(any->curvatureScale, 3)
       << "): k1 RMS / T1 median (degrees)\n\n| estimator |";
    for (const Family& f : families()) md << ' ' << f.name << " |";
    md << " boundary k1 (regular) |\n|---|";
    for (std::size_t k = 0; k <= families().size(); ++k) md << "---|";
    md << '\n';
    for (const Configuration& e : est) {
      md << "| " << e.label << " |";
      for (const Family& f : families()) {
        const Row* r = index.find(e.label, surface, f.name, finest);
        md << ' ' << (r ? sig(r->k1Rms) + " / " + angle(*r, &Row::t1MedianDeg) : "-") << " |";
      }
      const Row* r = index.find(e.label, surface, "regular", finest);
      md << ' ' << (r && r->boundaryVertices > 0 ? sig(r->k1RmsBoundary) : "-") << " |\n";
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
    for (const Configuration& e : est) {
      md << "| " << e.label << " |";
      for (std::string_view s : testSurfaceNames()) {
        const Row* a = index.find(e.label, s, family, finest - 1);
        const Row* b = index.find(e.label, s, family, finest);
        if (!a || !b) {
          md << " - |";
          continue;
        }
        const double ka = a->k1Rms, kb = b->k1Rms;
        // Below 1e-5 the estimate is exact up to float rounding: no ratio.
        md << ' ' << sig(kb) << (kb > 1e-5 ? " (" + fixed(ka / kb, 1) + "x)" : " (exact)") << " |";
      }
      md << '\n';
    }
  }
  // At one thread the table has one speed column: the same run is not shown twice.
  const bool several = threads > 1;
  md << "\n## Speed (finest regular torus, normals included, median of 3)\n\n| estimator | M vertices/s, 1 thread | "
     << (several ? "M vertices/s, " + threadsLabel(threads) + " | " : "") << "x " << kPeer << " (1 thread) |\n|---|---|"
     << (several ? "---|" : "") << "---|\n";
  for (const Row& r : rows)
    if (r.verticesPerS1 > 0)
      md << "| " << r.estimator << " | " << fixed(r.verticesPerS1 / 1e6, 3) << " | "
         << (several ? fixed(r.verticesPerSAll / 1e6, 3) + " | " : "")
         << (peer > 0 ? fixed(r.verticesPerS1 / peer, 1) : "-") << " |\n";
  return md.str();
}

} // namespace nprt::study
