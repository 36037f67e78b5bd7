#pragma once
// The curvature study (`nprt curvature-bench`): every estimator configuration on every test
// surface, family and resolution, against the exact curvature (CURVATURE.md, "Metrics"), CGAL's
// jet fitting among them as the peer. One Row per (configuration, surface, family, level),
// written once to results.json and results.csv by the same field list (Row::fields); the tables
// and plots are made from the rows read back from results.json.
//   k1, k2: RMS of (estimate - truth) over interior vertices / the surface's scale (1/r for
//           sphere, cylinder and torus; RMS |k| over interior vertices for the others); the
//           boundary's k1 RMS separately;
//   T1:     angle to the true direction modulo 180 degrees: median, 95th percentile and share
//           above 10 degrees, where |k1 - k2| > 5% of the scale (not at or near umbilics);
//   speed:  vertices per second on 1 and on all threads (median of 3 runs, normals included),
//           on the finest regular torus, and as a ratio to CGAL's d = 2 jet.

#include "nprt/preprocess/curvature.hpp"
#include "nprt/surfaces/surfaces.hpp"

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace nprt::study {

/// An estimator of the registry (preprocess::estimators()) with the parameters it is studied at.
struct Configuration {
  std::string label; ///< unique: name and parameters
  std::string name;  ///< the registry's name
  preprocess::EstimatorOptions options;
};
/// The configurations studied, in the tables' order: each estimator of the registry at its
/// defaults and the variants whose comparison the study is for (Rusinkiewicz's normals, CGAL's
/// degree 4), then any estimator of the registry not named here, at its defaults.
const std::vector<Configuration>& configurations();
/// The peer every speed is compared with.
inline constexpr const char* kPeer = "cgal-jet d2 2-ring";

/// The mesh families: the three samplings, and normal noise on the regular mesh.
struct Family {
  std::string name;
  surfaces::Sampling sampling;
  double noise; ///< amplitude / mean edge length (0: none)
};
const std::vector<Family>& families();

/// One result. Its fields, their names and their order are Row::fields' alone.
struct Row {
  std::string estimator, name, normals;
  int rings = 0, degree = 0;
  std::string surface, family;
  int level = 0;
  std::size_t vertices = 0, boundaryVertices = 0;
  double meanEdge = 0, curvatureScale = 0;
  double k1Rms = 0, k2Rms = 0, k1RmsBoundary = 0, t1MedianDeg = 0, t1P95Deg = 0, t1Above10 = 0;
  std::size_t directionSamples = 0, invalid = 0;
  double verticesPerS1 = 0, verticesPerSAll = 0; ///< 0 but on the finest regular torus

  /// Where a field goes in the CSV: quoted, plain, or only in the JSON.
  enum class Csv { Quoted, Plain, None };
  /// Calls f(name, member, csv) for every field, in the files' order.
  template <class Self, class F> static void fields(Self& r, F&& f) {
    f("estimator", r.estimator, Csv::Quoted), f("name", r.name, Csv::Plain), f("normals", r.normals, Csv::Plain);
    f("rings", r.rings, Csv::Plain), f("degree", r.degree, Csv::Plain), f("surface", r.surface, Csv::Plain);
    f("family", r.family, Csv::Plain), f("level", r.level, Csv::Plain), f("vertices", r.vertices, Csv::Plain);
    f("boundary_vertices", r.boundaryVertices, Csv::None), f("mean_edge", r.meanEdge, Csv::Plain);
    f("curvature_scale", r.curvatureScale, Csv::Plain), f("k1_rms", r.k1Rms, Csv::Plain);
    f("k2_rms", r.k2Rms, Csv::Plain), f("k1_rms_boundary", r.k1RmsBoundary, Csv::Plain);
    f("t1_median_deg", r.t1MedianDeg, Csv::Plain), f("t1_p95_deg", r.t1P95Deg, Csv::Plain);
    f("t1_above10", r.t1Above10, Csv::Plain), f("direction_samples", r.directionSamples, Csv::Plain);
    f("invalid", r.invalid, Csv::Plain), f("vertices_per_s_1", r.verticesPerS1, Csv::Plain);
    f("vertices_per_s_all", r.verticesPerSAll, Csv::Plain);
  }
};

/// Called after each of run's stepCount(quick) steps (a mesh and its configurations), naming it.
using StepDone = std::function<void(const std::string& what)>;

/// The steps of run(quick): surfaces x families x resolutions.
std::size_t stepCount(bool quick);

/// Runs the study: two resolutions if `quick`, else three; speeds on 1 and `threads` threads
/// (once when `threads` is 1).
std::vector<Row> run(bool quick, int threads, const StepDone& stepDone);

/// "1 thread", "2 threads".
std::string threadsLabel(int threads);

std::string toJson(const std::vector<Row>& rows); ///< results.json
std::string toCsv(const std::vector<Row>& rows);  ///< results.csv
/// The rows of a results.json; throws nprt::FileError naming the file on anything else.
std::vector<Row> readJson(const std::filesystem::path& path);

/// table.md: the headline (jittered torus), per surface, convergence and speed. `machine` and
/// `threads` name what made the rows; `quick` their resolution count.
std::string tableMarkdown(const std::vector<Row>& rows, const std::string& machine, int threads, bool quick);

} // namespace nprt::study
