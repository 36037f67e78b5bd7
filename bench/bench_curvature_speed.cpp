// Curvature estimator speed on a real mesh: vertices per second (normals included), median of 7
// runs, on 1 and on all threads. Usage: nprt_bench_curvature [--mesh NAME_OR_FILE]

#include "nprt/preprocess/curvature.hpp"
#include "nprt/preprocess/mesh_io.hpp"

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
  std::string name = "horse";
  for (int i = 1; i + 1 < argc; ++i)
    if (!std::strcmp(argv[i], "--mesh")) name = argv[i + 1];
  const Mesh m = readMesh(resolveMesh(name));
  const int all = static_cast<int>(std::thread::hardware_concurrency());
  std::printf("%s (%zu vertices), median of 7 runs, normals included\n\n| estimator | normals | threads | ms | M "
              "vertices/s |\n|---|---|---|---|---|\n",
              name.c_str(), m.positions.size());
  struct E {
    const char* name;
    NormalWeighting w;
    const char* wName;
  };
  for (const E& e :
       {E{"taubin1995", NormalWeighting::Area, "area"}, E{"rusinkiewicz2004", NormalWeighting::Max1999, "max1999"},
        E{"meyer2003", NormalWeighting::Max1999, "max1999"}, E{"quadric", NormalWeighting::Max1999, "max1999"}})
    for (int threads : {1, all}) {
      tbb::task_arena arena(threads);
      std::vector<double> t;
      for (int i = 0; i < 7; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        arena.execute([&] { (void)estimateCurvature(e.name, m.positions, m.triangles, e.w); });
        t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      std::sort(t.begin(), t.end());
      std::printf("| %s | %s | %d | %.2f | %.2f |\n", e.name, e.wName, threads, t[3] * 1e3,
                  static_cast<double>(m.positions.size()) / t[3] / 1e6);
    }
  return 0;
}
