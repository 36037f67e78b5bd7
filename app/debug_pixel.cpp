// `nprt render ... --debug-pixel X,Y`: one pixel's history through the CPU pipeline (STYLE.md,
// after pbrt's --debugstart). The scene is replayed for that pixel alone (raster/trace.hpp); every
// primitive whose pixel bounds contain it is listed in submission order with its vertices, edge
// functions, barycentrics, depth test and shader output, and the replay's result is checked
// against the full render's pixel.

#include "commands.hpp"

#include "nprt/core/error.hpp"
#include "nprt/raster/rasterize.hpp"
#include "nprt/raster/trace.hpp"

#include <charconv>
#include <cstdio>
#include <string>

namespace nprt::app {

namespace {
const char* depthFuncName(raster::DepthFunc f) {
  return f == raster::DepthFunc::Less ? "LESS" : f == raster::DepthFunc::LEqual ? "LEQUAL" : "ALWAYS";
}

std::string rgba(const raster::Rgba8& c) {
  char b[64];
  std::snprintf(b, sizeof b, "(%d, %d, %d, %d)", c[0], c[1], c[2], c[3]);
  return b;
}

void printState(std::FILE* out, int draw, const char* what, const raster::DrawState& s) {
  std::fprintf(out, "draw %d: %s; depth test %s %s, depth write %s, cull %s, polygon offset (%g, %g)%s\n", draw, what,
               s.depthTest ? "on" : "off", depthFuncName(s.depthFunc), s.depthWrite ? "on" : "off",
               s.cull == raster::CullMode::None   ? "none"
               : s.cull == raster::CullMode::Back ? "back"
                                                  : "front",
               s.offsetFactor, s.offsetUnits, s.blend ? ", blending" : "");
}

void printFragment(std::FILE* out, const raster::TracedFragment& f) {
  std::fprintf(out, "  %s %u (%s)%s\n", f.line ? "line" : "triangle", f.primitiveId,
               f.line ? "line" : (f.frontFacing ? "front-facing" : "back-facing"),
               f.covered ? "" : ": its bounds contain the pixel, its edges do not");
  for (int v = 0; v < f.vertexCount; ++v)
    std::fprintf(out,
                 "    vertex %u: clip (%.9g, %.9g, %.9g, %.9g) window (%.9g, %.9g, %.9g) fixed 1/256 (%lld, %lld)\n",
                 f.vertex[v], f.clip[v].x, f.clip[v].y, f.clip[v].z, f.clip[v].w, f.window[v].x, f.window[v].y,
                 f.window[v].z, static_cast<long long>(f.fixedX[v]), static_cast<long long>(f.fixedY[v]));
  std::fprintf(out,
               "    edge functions at the centre: %lld, %lld, %lld%s (inside: all >= 0; non-owning edges carry -1)\n",
               static_cast<long long>(f.edge[0]), static_cast<long long>(f.edge[1]), static_cast<long long>(f.edge[2]),
               f.line ? (", " + std::to_string(f.edge[3])).c_str() : "");
  if (!f.covered) return;
  std::fprintf(out, "    barycentric (window) %.9g, %.9g, %.9g; perspective-correct %.9g, %.9g, %.9g\n",
               f.barycentric[0], f.barycentric[1], f.barycentric[2], f.perspective[0], f.perspective[1],
               f.perspective[2]);
  if (!f.varyings.empty()) {
    std::fprintf(out, "    varyings");
    for (float v : f.varyings) std::fprintf(out, " %.7g", v);
    std::fprintf(out, "\n");
  }
  std::fprintf(out, "    depth %.12g -> %u, tested against %u: %s\n", f.z, f.depth, f.stored,
               f.depthPass ? "passes" : "fails");
  std::fprintf(out, "    gl_FragColor (%.7g, %.7g, %.7g, %.7g) -> %s; framebuffer now %s\n", f.shaded.r, f.shaded.g,
               f.shaded.b, f.shaded.a, f.kept ? "written" : "not written", rgba(f.written).c_str());
}
} // namespace

std::pair<int, int> parsePixel(const std::string& text) {
  const std::size_t comma = text.find(',');
  int x = 0, y = 0;
  auto parse = [](std::string_view s, int& v) {
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && p == s.data() + s.size();
  };
  if (comma == std::string::npos || !parse(std::string_view(text).substr(0, comma), x) ||
      !parse(std::string_view(text).substr(comma + 1), y))
    throw UsageError("--debug-pixel: expected two integers X,Y, found '" + text + "'");
  return {x, y};
}

void checkDebugPixel(const shading::Scene& scene, int x, int y) {
  if (x < 0 || y < 0 || x >= scene.width || y >= scene.height)
    throw UsageError("--debug-pixel: expected a pixel inside the " + std::to_string(scene.width) + "x" +
                     std::to_string(scene.height) + " image, found " + std::to_string(x) + "," + std::to_string(y));
}

int debugPixel(const shading::Scene& scene, const raster::Framebuffer& full, int x, int yImage) {
  checkDebugPixel(scene, x, yImage);
  raster::PixelTrace trace;
  trace.x = x, trace.y = scene.height - 1 - yImage; // images are top row first, GL bottom row first
  raster::Framebuffer replay(scene.width, scene.height, full.depthFormat(), true);
  shading::renderCpu(scene, replay, &trace);
  std::FILE* out = stdout;
  std::fprintf(out,
               "nprt: pixel (%d, %d) of the image = window (%d, %d), centre (%.1f, %.1f), GL's origin bottom left\n", x,
               yImage, trace.x, trace.y, trace.x + 0.5, trace.y + 0.5);
  int drawn = -1;
  for (const raster::TracedFragment& f : trace.fragments) {
    while (drawn < static_cast<int>(f.draw)) {
      ++drawn;
      if (drawn == 0)
        printState(out, 0, (std::string(shading::styleName(scene.style)) + " triangles").c_str(), scene.state);
      else
        printState(out, drawn, "lines", scene.lineState);
    }
    printFragment(out, f);
  }
  if (trace.fragments.empty()) std::fprintf(out, "no primitive's bounds contain the pixel: background\n");
  const std::size_t i = full.index(trace.x, trace.y);
  const raster::Rgba8 a = replay.colours()[i], b = full.colours()[i];
  const std::uint32_t da = replay.depthStorage()[i], db = full.depthStorage()[i];
  const std::uint32_t pa = replay.primitiveIdStorage()[i], pb = full.primitiveIdStorage()[i];
  std::fprintf(out, "result: colour %s, depth %u, primitive id %u\n", rgba(a).c_str(), da, pa);
  if (a != b || da != db || pa != pb) {
    std::fprintf(stderr,
                 "nprt: error: the replay of pixel (%d, %d) disagrees with the full render: colour %s, depth %u, "
                 "primitive id %u there\n",
                 x, yImage, rgba(b).c_str(), db, pb);
    return 1;
  }
  std::fprintf(out, "the same colour, depth and primitive id as the full render\n");
  return 0;
}

} // namespace nprt::app
