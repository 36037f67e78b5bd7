// Curvature estimator speed on a real mesh: vertices per second (normals included), median of 7
// runs, on 1 and on all threads. Usage: nprt_bench_curvature [--mesh NAME_OR_FILE]

#include "nprt/core/allocator.hpp"
#include "nprt/preprocess/curvature.hpp"
#include "nprt/preprocess/mesh_io.hpp"
#include "nprt/study/curvature_study.hpp"

#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

using namespace nprt::preprocess;

int main(int argc, char** argv) {
  nprt::keepFreedHeap();
  std::string name = "horse";
  for (int i = 1; i + 1 < argc; ++i)
    if (!std::strcmp(argv[i], "--mesh")) name = argv[i + 1];
  const Mesh m = readMesh(resolveMesh(name));
  const int all = static_cast<int>(std::thread::hardware_concurrency());
  std::printf("%s (%zu vertices), median of 7 runs, normals included\n\n| estimator | threads | ms | M "
              "vertices/s | x %s |\n|---|---|---|---|---|\n",
              name.c_str(), m.positions.size(), nprt::study::kPeer);
  // The study's configurations (study); CGAL's jet fitting is the peer: every row's speed
  // is also given as a ratio to it, so it runs first.
  std::vector<nprt::study::Configuration> estimators = nprt::study::configurations();
  std::stable_partition(estimators.begin(), estimators.end(),
                        [](const auto& e) { return e.label == nprt::study::kPeer; });
  double peer[2] = {0, 0};
  for (const auto& e : estimators)
    for (int k = 0; k < 2; ++k) {
      const int threads = k == 0 ? 1 : all;
      tbb::task_arena arena(threads);
      std::vector<double> t;
      for (int i = 0; i < 7; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        arena.execute([&] { (void)estimateCurvature(e.name, m.positions, m.triangles, e.options); });
        t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      std::sort(t.begin(), t.end());
      if (peer[k] == 0) peer[k] = t[3];
      std::printf("| %s | %d | %.2f | %.3f | %.1f |\n", e.label.c_str(), threads, t[3] * 1e3,
                  static_cast<double>(m.positions.size()) / t[3] / 1e6, peer[k] / t[3]);
      std::fflush(stdout);
    }
  return 0;
}
