// `nprt lines`: the view's lines as a vector drawing (SVG): chained paths, one group per line type,
// visibility by Embree's quantitative invisibility (reference/line_drawing.hpp), hidden lines
// dashed or grey if asked, the raster style underneath as an embedded PNG if asked. Prints the
// drawing's figures as one JSON object.

#include "commands.hpp"
#include "image_io.hpp"
#include "system_info.hpp"

#include "nprt/core/error.hpp"
#include "nprt/reference/line_drawing.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>

namespace nprt::app {

namespace {

std::string base64(std::string_view bytes) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const auto b = [&](std::size_t k) { return k < bytes.size() ? static_cast<unsigned char>(bytes[k]) : 0U; };
    const unsigned v = b(i) << 16 | b(i + 1) << 8 | b(i + 2);
    out += kDigits[v >> 18 & 63];
    out += kDigits[v >> 12 & 63];
    out += i + 1 < bytes.size() ? kDigits[v >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[v & 63] : '=';
  }
  return out;
}

std::string xmlEscaped(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '-' && !out.empty() && out.back() == '-')
      out += " -"; // no "--" inside a comment
    else
      out += c;
  }
  return out;
}

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", x);
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

std::string pathData(const reference::DrawnPath& p) {
  std::string d;
  for (std::size_t i = 0; i < p.points.size(); ++i)
    d.append(i == 0 ? "M" : (i == 1 ? " L" : " "))
        .append(number(p.points[i].x))
        .append(",")
        .append(number(p.points[i].y));
  if (p.closed) d.append(" Z");
  return d;
}

} // namespace

SceneArgs linesSceneArgs(const LinesOptions& o) {
  SceneArgs args = o.scene;
  if (args.lines == "auto") args.lines = "contour,suggestive,boundary,crease";
  args.style = o.fill == "none" ? "flat" : o.fill;
  return args;
}

int runLines(const LinesOptions& o, int threads) {
  const SceneArgs args = linesSceneArgs(o);
  if (args.lines == "none") throw UsageError("--lines: expected at least one line type for a drawing of lines");
  LoadedScene loaded = loadScene(args);
  shading::Scene& scene = loaded.scene;

  reference::LineDrawingOptions lo;
  lo.hidden = o.hidden != "none";
  lo.smoothing = o.smoothing;
  const reference::LineDrawing drawing = reference::drawLines(scene, lo);

  std::string fillPng;
  if (o.fill != "none") {
    shading::Scene under = scene;
    under.linePoints.clear();
    under.lineSegments.clear();
    const raster::Framebuffer fb = shading::renderCpu(under);
    fillPng = encodeImage("fill.png", fb.width(), fb.height(), fb.colours());
  }

  // Widths: uniform, or by depth (nearer paths wider: the median path's depth over this one's).
  std::vector<float> pathDepth;
  for (const auto& p : drawing.paths) {
    double sum = 0;
    for (float z : p.depths) sum += z;
    pathDepth.push_back(p.depths.empty() ? 1.0F : static_cast<float>(sum / p.depths.size()));
  }
  float medianDepth = 1.0F;
  if (!pathDepth.empty()) {
    std::vector<float> sorted = pathDepth;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    medianDepth = sorted[sorted.size() / 2];
  }
  const float w = args.lineWidth;

  std::string svg;
  svg += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\"" +
         std::to_string(scene.width) + "\" height=\"" + std::to_string(scene.height) + "\" viewBox=\"0 0 " +
         std::to_string(scene.width) + " " + std::to_string(scene.height) + "\">\n";
  svg += "<!-- " +
         xmlEscaped("made by: " + commandLine() + " on " + cpuModel() + ", " + std::to_string(threads) +
                    " threads; visibility: Embree ray casts (QI)") +
         " -->\n";
  if (fillPng.empty())
    svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  else
    svg += "<image id=\"fill-" + o.fill + "\" x=\"0\" y=\"0\" width=\"" + std::to_string(scene.width) + "\" height=\"" +
           std::to_string(scene.height) + "\" xlink:href=\"data:image/png;base64," + base64(fillPng) + "\"/>\n";
  // Hidden lines first (underneath), then the visible ones, a group per type in the types' order.
  for (const bool hiddenPass : {true, false}) {
    for (int t = 0; t < preprocess::kLineTypeCount; ++t) {
      const auto type = static_cast<preprocess::LineType>(t);
      std::string group;
      for (std::size_t i = 0; i < drawing.paths.size(); ++i) {
        const auto& p = drawing.paths[i];
        if (p.type != type || (p.qi > 0) != hiddenPass) continue;
        group += "<path d=\"" + pathData(p) + "\"";
        if (o.lineStyle == "depth")
          group += " stroke-width=\"" + number(w * std::clamp(medianDepth / pathDepth[i], 0.5F, 2.0F)) + "\"";
        group += "/>\n";
      }
      if (group.empty()) continue;
      const std::string name(preprocess::lineTypeName(type));
      if (hiddenPass)
        svg += "<g id=\"hidden-" + name + "\" fill=\"none\" stroke=\"#" + (o.hidden == "grey" ? "a0a0a0" : "606060") +
               "\" stroke-width=\"" + number(0.5 * w) + "\"" +
               (o.hidden == "dashed" ? " stroke-dasharray=\"" + number(2 * w) + " " + number(1.5 * w) + "\"" : "") +
               " stroke-linecap=\"butt\" stroke-linejoin=\"round\">\n" + group + "</g>\n";
      else
        svg += "<g id=\"" + name + "\" fill=\"none\" stroke=\"black\" stroke-width=\"" + number(w) +
               "\" stroke-linecap=\"butt\" stroke-linejoin=\"round\">\n" + group + "</g>\n";
    }
  }
  svg += "</svg>\n";
  writeText(o.out, svg);

  // The figures: paths (visible, hidden), closed ones, mean length, per type.
  nlohmann::ordered_json j;
  std::size_t visiblePaths = 0, closed = 0;
  double length = 0;
  std::map<int, std::array<double, 3>> perType; // paths, closed, length
  for (const auto& p : drawing.paths) {
    if (p.qi > 0) continue;
    ++visiblePaths, closed += p.closed, length += p.length();
    auto& t = perType[static_cast<int>(p.type)];
    t[0] += 1, t[1] += p.closed, t[2] += p.length();
  }
  j["out"] = o.out;
  j["mesh"] = loaded.path.string();
  j["chains"] = drawing.chains;
  j["closed_chains"] = drawing.closedChains;
  j["paths"] = visiblePaths;
  j["closed_paths"] = closed;
  j["hidden_paths"] = drawing.paths.size() - visiblePaths;
  j["mean_path_length_px"] = visiblePaths ? length / static_cast<double>(visiblePaths) : 0.0;
  j["feature_size"] = scene.lineSource ? scene.lineSource->featureSize : 0.0F;
  nlohmann::ordered_json types = nlohmann::ordered_json::object();
  for (const auto& [t, v] : perType)
    types[std::string(preprocess::lineTypeName(static_cast<preprocess::LineType>(t)))] = {
        {"paths", v[0]}, {"closed_paths", v[1]}, {"length_px", v[2]}};
  j["types"] = types;
  std::cout << j.dump() << '\n';
  std::cerr << "nprt: drew " << visiblePaths << " visible paths (" << closed << " closed) of " << drawing.chains
            << " chains from " << loaded.path.string() << " -> " << o.out << '\n';
  return 0;
}

} // namespace nprt::app
