// `nprt tam`: the tonal art map the pencil style's tam hatching samples (shading/tonal_art_map.hpp),
// written out: every tone at every drawn level as a PNG, one montage (tones left to right, levels
// top to bottom at their own sizes), and the tones' targets and measured means as JSON.

#include "commands.hpp"
#include "nprt/imageio/image_io.hpp"
#include "scene_args.hpp"

#include "nprt/shading/tonal_art_map.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <tuple>

namespace nprt::app {

namespace {
raster::Rgba8 grey(float v) {
  const auto g = static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0F, 1.0F) * 255.0F));
  return {g, g, g, 255};
}
} // namespace

int runTam(const TamOptions& o) {
  shading::TamParams p;
  p.size = o.size, p.seed = o.seed;
  p.grade = shading::parsePencilGrade(o.pencil);
  std::tie(p.tooth, p.toothDepth) = parsePaper(o.paper);
  const shading::TonalArtMap m = shading::makeTonalArtMap(p);
  const std::filesystem::path dir(o.out);
  std::filesystem::create_directories(dir);
  const int tones = shading::kTamTones + 1, levels = m.params.drawnLevels, gap = 8;
  int montageHeight = gap;
  for (int l = 0; l < levels; ++l) montageHeight += m.levelSize(l) + gap;
  const int montageWidth = gap + tones * (p.size + gap);
  std::vector<raster::Rgba8> montage(static_cast<std::size_t>(montageWidth) * montageHeight, {200, 200, 200, 255});
  nlohmann::ordered_json j;
  j["size"] = p.size, j["drawn_levels"] = levels, j["seed"] = p.seed, j["strokes"] = m.strokes.size();
  j["pencil"] = o.pencil, j["paper"] = o.paper;
  j["tones"] = nlohmann::ordered_json::array();
  for (int t = 0; t < tones; ++t) {
    nlohmann::ordered_json tone{{"tone", t},
                                {"target", m.target(t)},
                                {"mean_per_level", nlohmann::json::array()},
                                {"gap_variation_per_level", nlohmann::json::array()},
                                {"spacing_over_width_per_level", nlohmann::json::array()}};
    int y0 = gap;
    for (int l = 0; l < levels; ++l) {
      const int n = m.levelSize(l);
      const auto& im = m.images[static_cast<std::size_t>(t)][static_cast<std::size_t>(l)];
      std::vector<raster::Rgba8> px(im.size());
      std::transform(im.begin(), im.end(), px.begin(), grey);
      imageio::writeImage(dir / ("tone" + std::to_string(t) + "_level" + std::to_string(l) + ".png"), n, n, px);
      const int x0 = gap + t * (p.size + gap);
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
          montage[static_cast<std::size_t>(y0 + y) * montageWidth + x0 + x] = px[static_cast<std::size_t>(y) * n + x];
      y0 += n + gap;
      tone["mean_per_level"].push_back(m.mean(t, l));
      // Single hatching's gaps (TonalArtMap::gapVariation); null for paper and cross-hatching.
      const float cv = t >= 1 && t <= shading::kTamTones / 2 ? m.gapVariation(t, l) : std::nanf("");
      tone["gap_variation_per_level"].push_back(std::isfinite(cv) ? nlohmann::ordered_json(cv)
                                                                  : nlohmann::ordered_json());
      const float sw = t >= 1 && t <= shading::kTamTones / 2 ? m.spacingOverWidth(t, l) : std::nanf("");
      tone["spacing_over_width_per_level"].push_back(std::isfinite(sw) ? nlohmann::ordered_json(sw)
                                                                       : nlohmann::ordered_json());
    }
    j["tones"].push_back(tone);
  }
  imageio::writeImage(dir / "tam.png", montageWidth, montageHeight, montage);
  imageio::writeText(dir / "tam.json", j.dump(2) + "\n");
  std::cout << j.dump(2) << '\n';
  return 0;
}

} // namespace nprt::app
