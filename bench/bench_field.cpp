// The pencil style's stroke field (the hatching-look issue): for each mesh, the principal
// directions as estimated (raw), after the 20 local smoothing steps (smooth) and as the global
// smoothest aligned field (global, Knoppel et al. 2013), each with its singular faces (the
// swirls: preprocess::singularFaces) and the time it takes, one thread and all.
//   nprt_bench_field [--meshes horse,camel,bunny] [--estimator taubin1995] [--repeats 5]
//                    [--length L ...] [--json FILE]

#include "nprt/core/parallel.hpp"
#include "nprt/preprocess/curvature.hpp"
#include "nprt/preprocess/direction_field.hpp"
#include "nprt/preprocess/mesh_io.hpp"
#include "nprt/preprocess/normals.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

using namespace nprt;

namespace {
template <class F> double medianMs(int repeats, F&& f) {
  std::vector<double> ms;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}
} // namespace

int main(int argc, char** argv) {
  CLI::App app{"nprt_bench_field: singular faces and solve times of the pencil style's stroke field"};
  std::string meshes = "horse,camel,bunny", estimator = "taubin1995", json;
  int repeats = 5;
  std::vector<float> lengths{0.02F, 0.05F, 0.1F};
  app.add_option("--meshes", meshes)->capture_default_str();
  app.add_option("--estimator", estimator)->capture_default_str();
  app.add_option("--repeats", repeats)->check(CLI::Range(1, 100))->capture_default_str();
  app.add_option("--length", lengths, "the global field's smoothing length(s), unit-sphere units")
      ->capture_default_str();
  app.add_option("--json", json);
  CLI11_PARSE(app, argc, argv);
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  std::printf("| mesh | faces | field | singular faces | ms, 1 thread | ms, %u threads |\n|---|---|---|---|---|---|\n",
              std::thread::hardware_concurrency());
  std::stringstream names(meshes);
  for (std::string name; std::getline(names, name, ',');) {
    preprocess::Mesh mesh = preprocess::readMesh(preprocess::resolveMesh(name));
    // As makeScene sees it: normalised to the unit sphere.
    mesh.positions =
        preprocess::applyNormalisation(mesh.positions, preprocess::unitSphereNormalisation(mesh.positions));
    const preprocess::EstimatorOptions eo{preprocess::defaultNormalWeighting(estimator)};
    const preprocess::Curvature raw = preprocess::estimateCurvature(estimator, mesh.positions, mesh.triangles, eo);
    auto row = [&](const std::string& field, const preprocess::Curvature& c, double ms1, double msN) {
      const std::size_t singular = preprocess::singularFaces(mesh.positions, mesh.triangles, c.t1);
      std::printf("| %s | %zu | %s | %zu | %.1f | %.1f |\n", name.c_str(), mesh.triangles.size(), field.c_str(),
                  singular, ms1, msN);
      rows.push_back({{"mesh", name},
                      {"faces", mesh.triangles.size()},
                      {"field", field},
                      {"singular_faces", singular},
                      {"ms_1_thread", ms1},
                      {"ms_all_threads", msN}});
    };
    row("raw (" + estimator + ")", raw, 0, 0);
    auto timed = [&](auto&& apply) {
      preprocess::Curvature c = raw;
      std::optional<parallel::ThreadLimit> one;
      one.emplace(1);
      const double ms1 = medianMs(repeats, [&] { c = raw, apply(c); });
      one.reset();
      const double msN = medianMs(repeats, [&] { c = raw, apply(c); });
      return std::make_tuple(c, ms1, msN);
    };
    {
      auto [c, ms1, msN] = timed(
          [&](preprocess::Curvature& k) { preprocess::smoothPrincipalDirections(mesh.positions, mesh.triangles, k); });
      row("smooth (20 local steps)", c, ms1, msN);
    }
    for (float length : lengths) {
      auto [c, ms1, msN] = timed([&](preprocess::Curvature& k) {
        preprocess::globalPrincipalDirections(mesh.positions, mesh.triangles, k, length);
      });
      char label[64];
      std::snprintf(label, sizeof label, "global (length %g)", static_cast<double>(length));
      row(label, c, ms1, msN);
    }
  }
  if (!json.empty()) std::ofstream(json) << nlohmann::ordered_json{{"rows", rows}}.dump(1) << '\n';
  return 0;
}
