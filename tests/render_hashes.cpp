// nprt_render_hashes: a hash of the colour, depth and primitive-id buffers of every style (and of
// the report's styles with lines) on horse, camel and fandisk, at two sizes and three views, from
// the CPU backend. Work that must not change output (speed, refactoring) records these before and
// shows them unchanged after; ctest runs it at several thread counts against the committed list
// (tests/golden/render_hashes.txt), a regression guard, not a proof of correctness.
//
//   nprt_render_hashes [--threads N] [--quick] [--check FILE]
// Prints one line per scene: "mesh style size view colour depth primid" (64-bit FNV-1a, hex).
// With --check, compares with FILE and exits 1 naming every scene that differs.

#include "nprt/core/hash.hpp"
#include "nprt/core/parallel.hpp"
#include "nprt/preprocess/mesh_io.hpp"
#include "nprt/raster/simd.hpp"
#include "nprt/shading/scene.hpp"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

using namespace nprt;

namespace {
template <class V> std::string hashOf(const V& v) {
  char s[17];
  std::snprintf(s, sizeof s, "%016llx",
                static_cast<unsigned long long>(fnv1a(v.data(), v.size() * sizeof(typename V::value_type))));
  return s;
}
} // namespace

int main(int argc, char** argv) {
  int threads = 0;
  bool quick = false;
  std::string check;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--threads") && i + 1 < argc)
      threads = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--quick"))
      quick = true;
    else if (!std::strcmp(argv[i], "--check") && i + 1 < argc)
      check = argv[++i];
    else {
      std::cerr << "usage: nprt_render_hashes [--threads N] [--quick] [--check FILE]\n";
      return 2;
    }
  }
  std::optional<parallel::ThreadLimit> limit;
  if (threads > 0) limit.emplace(threads);

  struct Variant {
    shading::Style style;
    bool lines;
    shading::Hatching hatching = shading::Hatching::Report;
  };
  const Variant variants[] = {{shading::Style::Normals, false},
                              {shading::Style::Depth, false},
                              {shading::Style::PrimitiveId, false},
                              {shading::Style::Flat, false},
                              {shading::Style::ThreeTone, false},
                              {shading::Style::ThreeTone, true},
                              {shading::Style::Pencil, false},
                              {shading::Style::Pencil, true},
                              {shading::Style::Pencil, false, shading::Hatching::Tam},
                              {shading::Style::Pencil, true, shading::Hatching::Tam}};
  const std::pair<int, int> sizes[] = {{512, 512}, {1920, 1080}};
  const std::pair<float, float> views[] = {{90, 10}, {225, 0}, {315, 60}};

  std::ostringstream out;
  for (const char* name : {"horse", "camel", "fandisk"}) {
    const preprocess::Mesh mesh = preprocess::readMesh(preprocess::resolveMesh(name));
    for (const auto& [w, h] : sizes) {
      if (quick && w > 512) continue;
      for (const auto& [az, el] : views)
        for (const Variant& v : variants) {
          shading::SceneOptions o;
          o.width = w, o.height = h;
          o.style = v.style;
          o.hatching = v.hatching;
          o.camera.azimuthDeg = az, o.camera.elevationDeg = el;
          o.camera.up = std::string(name) == "horse" ? shading::UpAxis::Z : shading::UpAxis::Y;
          if (v.lines) o.lines = shading::featureEdgeLines();
          const shading::Scene scene = shading::makeScene(mesh, o);
          const raster::Framebuffer fb = shading::renderCpu(scene);
          const bool tam = v.hatching == shading::Hatching::Tam && v.style == shading::Style::Pencil;
          out << name << ' ' << shading::styleName(v.style) << (tam ? "-tam" : "") << (v.lines ? "+lines" : "") << ' '
              << w << 'x' << h << ' ' << az << ',' << el << ' ' << hashOf(fb.colours()) << ' '
              << hashOf(fb.depthStorage()) << ' ' << hashOf(fb.primitiveIdStorage()) << '\n';
        }
    }
  }
  std::cout << out.str();
  std::cerr << "nprt_render_hashes: " << raster::simdName() << " path, "
            << (threads > 0 ? std::to_string(threads) : std::string("all")) << " threads\n";
  if (check.empty()) return 0;

  // Scenes are compared by key (the first four fields), so --quick checks its subset.
  auto parse = [](std::istream& in) {
    std::map<std::string, std::string> m;
    std::string mesh, style, size, view, rest;
    while (in >> mesh >> style >> size >> view && std::getline(in, rest))
      m[mesh + ' ' + style + ' ' + size + ' ' + view] = rest;
    return m;
  };
  std::ifstream f(check);
  if (!f) {
    std::cerr << "nprt_render_hashes: error: " << check << ": cannot open\n";
    return 1;
  }
  const auto expected = parse(f);
  std::istringstream got(out.str());
  int differ = 0;
  for (const auto& [key, hashes] : parse(got)) {
    const auto it = expected.find(key);
    if (it == expected.end() || it->second != hashes) {
      std::cerr << "differs: " << key << (it == expected.end() ? " (not in " + check + ")" : "") << '\n';
      ++differ;
    }
  }
  std::cerr << (differ ? std::to_string(differ) + " scenes differ from " : "every scene matches ") << check << '\n';
  return differ ? 1 : 0;
}
