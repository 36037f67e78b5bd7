#include "nprt/shading/tonal_art_map.hpp"

#include "nprt/core/cache.hpp"
#include "nprt/core/error.hpp"
#include "nprt/core/random.hpp"
#include "nprt/core/stages.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <numeric>
#include <optional>
#include <string>
#include <utility>

namespace nprt::shading {

namespace {

/// The paper's height at the finest level: two octaves of smooth value noise on toroidal lattices
/// (a cell `tooth` texels wide, and half that), stretched to [0, 1] and scaled to
/// [1 - depth, 1]; coarser levels take its box averages, so its mean is the same at every level.
std::vector<float> paperHeight(int size, float tooth, float depth, std::uint64_t seed) {
  std::vector<float> g(static_cast<std::size_t>(size) * size, 0.0F);
  SplitMix64 random{seed ^ 0x5eed9a9e5ULL};
  const int coarse = std::max(1, static_cast<int>(std::lround(static_cast<float>(size) / tooth)));
  for (const auto& [cells, amplitude] : {std::pair{coarse, 1.0F}, std::pair{2 * coarse, 0.5F}}) {
    const int n = std::min(cells, size);
    std::vector<float> lattice(static_cast<std::size_t>(n) * n);
    for (float& v : lattice) v = static_cast<float>(random.uniform());
    auto at = [&](int i, int j) { return lattice[static_cast<std::size_t>((j % n) * n + (i % n))]; };
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        const float u = (static_cast<float>(x) + 0.5F) * n / size, v = (static_cast<float>(y) + 0.5F) * n / size;
        const int i = static_cast<int>(std::floor(u)), j = static_cast<int>(std::floor(v));
        float a = u - i, b = v - j;
        a = a * a * (3 - 2 * a), b = b * b * (3 - 2 * b);
        const float top = at(i, j) + a * (at(i + 1, j) - at(i, j));
        const float bottom = at(i, j + 1) + a * (at(i + 1, j + 1) - at(i, j + 1));
        g[static_cast<std::size_t>(y) * size + x] += amplitude * (top + b * (bottom - top));
      }
  }
  const auto [lo, hi] = std::minmax_element(g.begin(), g.end());
  const float low = *lo, span = *hi - *lo;
  for (float& v : g) v = 1.0F - depth * (span > 0 ? 1.0F - (v - low) / span : 0.0F);
  return g;
}

std::vector<float> halve(const std::vector<float>& src, int size) {
  const int h = size / 2;
  std::vector<float> dst(static_cast<std::size_t>(h) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < h; ++x) {
      const auto at = [&](int i, int j) { return src[static_cast<std::size_t>(j) * size + i]; };
      dst[static_cast<std::size_t>(y) * h + x] =
          0.25F * (at(2 * x, 2 * y) + at(2 * x + 1, 2 * y) + at(2 * x, 2 * y + 1) + at(2 * x + 1, 2 * y + 1));
    }
  return dst;
}

/// Calls f(texel index, coverage, pressure) for every texel a stroke touches at a level of `res`
/// texels a side. The stroke runs along a (s, or t for alongT) and
/// is `width` texels across at its middle; both taper over the last 18% of its length at either
/// end. Coordinates wrap (the tile is toroidal).
template <class F> void forEachTexel(const TamStroke& s, int res, float width, F&& f) {
  const int mask = res - 1;
  const float r = static_cast<float>(res);
  const float ca = s.alongT ? s.cy : s.cx, cb = s.alongT ? s.cx : s.cy;
  const float slope = std::tan(s.angle);
  const int a0 = static_cast<int>(std::floor((ca - 0.5F * s.length) * r));
  const int a1 = static_cast<int>(std::ceil((ca + 0.5F * s.length) * r));
  for (int a = a0; a <= a1; ++a) {
    const float d = (static_cast<float>(a) + 0.5F) / r - ca;
    const float u = d / s.length;
    if (std::abs(u) >= 0.5F) continue;
    float t = std::clamp((0.5F - std::abs(u)) / 0.18F, 0.0F, 1.0F);
    t = t * t * (3 - 2 * t);
    const float centre = (cb + slope * d + s.bend * (1 - 4 * u * u)) * r - 0.5F; // in texel centres
    const float half = 0.5F * width * (0.45F + 0.55F * t);
    const float pressure = s.pressure * (0.4F + 0.6F * t);
    const int b0 = static_cast<int>(std::floor(centre - half - 1)), b1 = static_cast<int>(std::ceil(centre + half + 1));
    for (int b = b0; b <= b1; ++b) {
      const float cover = std::clamp(half + 0.5F - std::abs(static_cast<float>(b) - centre), 0.0F, 1.0F);
      if (cover <= 0) continue;
      const int i = s.alongT ? (b & mask) : (a & mask), j = s.alongT ? (a & mask) : (b & mask);
      f(static_cast<std::size_t>(j) * res + i, cover, pressure);
    }
  }
}

} // namespace

int parsePencilGrade(const std::string& name) {
  for (int g = 0; g < kPencilGrades; ++g)
    if (pencilGradeName(g) == name) return g;
  throw UsageError("expected a pencil grade 6H .. H, F, HB, B .. 8B, found '" + name + "'");
}

std::string pencilGradeName(int grade) {
  if (grade < 5) return std::to_string(6 - grade) + "H";
  if (grade == 5) return "H";
  if (grade == 6) return "F";
  if (grade == 7) return "HB";
  if (grade == 8) return "B";
  return std::to_string(grade - 7) + "B";
}

// Sousa and Buchanan 2000 observe, from 9H to 8B: more graphite and less clay, so a softer lead
// crumbles into the paper's valleys under the same pressure (reach), leaves more of itself per
// pass (fill) and a darker, less grey mark when the tooth is full (blackest). The three grow
// linearly with softness here, between a 6H that reaches half way down the tooth and stays grey
// (0.65) and an 8B that reaches nine tenths of it and goes nearly black (0.98).
Graphite Graphite::ofGrade(int grade) {
  const float s = static_cast<float>(grade) / static_cast<float>(kPencilGrades - 1);
  return {0.5F + 0.4F * s, 0.8F + 0.15F * s, 0.65F + 0.33F * s};
}

// The lead touches the paper down to 1 - pressure x reach, fully over the upper half of that
// reach (it flattens on the peaks) and less and less below; a pass fills `fill` x coverage x
// contact of the room left in the tooth: filled share G' = G + a (1 - G), intensity 1 - blackest G.
float Graphite::apply(float intensity, float cover, float pressure, float height) const {
  const float depth = pressure * reach;
  if (depth <= 0) return intensity;
  const float contact = std::clamp((height - (1.0F - depth)) / (0.5F * depth), 0.0F, 1.0F);
  const float a = cover * contact * fill;
  return intensity - a * (intensity - (1.0F - blackest));
}

float TonalArtMap::target(int tone) const {
  const float b = Graphite::ofGrade(params.grade).blackest / Graphite::ofGrade(kPencilGrades - 1).blackest;
  return 1.0F - static_cast<float>(tone) / kTamTones * (1.0F - params.darkest) * b;
}

namespace {
/// Along each column of a level (single hatching runs along s, so its gaps are vertical), the
/// runs of paper (intensity >= 0.75) and of marks, toroidally, in columns that hold both.
struct ColumnRuns {
  std::vector<int> paper, marks;
};
ColumnRuns columnRuns(const std::vector<float>& im, int n) {
  ColumnRuns r;
  for (int x = 0; x < n; ++x) {
    const auto mark = [&](int y) { return im[static_cast<std::size_t>(y % n) * n + x] < 0.75F; };
    int first = -1; // a mark whose texel above is paper: where a run of marks starts
    for (int y = 0; y < n && first < 0; ++y)
      if (mark(y) && !mark(y + n - 1)) first = y;
    if (first < 0) continue; // all paper, or all marks
    int run = 0;
    for (int k = 0; k < n; ++k) {
      const int y = first + k;
      ++run;
      if (mark(y) != mark(y + 1)) (mark(y) ? r.marks : r.paper).push_back(run), run = 0;
    }
  }
  return r;
}
double meanOf(const std::vector<int>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}
} // namespace

float TonalArtMap::gapVariation(int tone, int level) const {
  const std::vector<int> gaps =
      columnRuns(images[static_cast<std::size_t>(tone)][static_cast<std::size_t>(level)], levelSize(level)).paper;
  if (gaps.size() < 2) return std::numeric_limits<float>::quiet_NaN();
  const double mean = meanOf(gaps);
  double var = 0;
  for (const int g : gaps) var += (g - mean) * (g - mean);
  return static_cast<float>(std::sqrt(var / static_cast<double>(gaps.size())) / mean);
}

float TonalArtMap::spacingOverWidth(int tone, int level) const {
  const ColumnRuns r =
      columnRuns(images[static_cast<std::size_t>(tone)][static_cast<std::size_t>(level)], levelSize(level));
  if (r.paper.empty() || r.marks.empty()) return std::numeric_limits<float>::quiet_NaN();
  const double width = meanOf(r.marks);
  return static_cast<float>((meanOf(r.paper) + width) / width);
}

float TonalArtMap::mean(int tone, int level) const {
  const auto& im = images[static_cast<std::size_t>(tone)][static_cast<std::size_t>(level)];
  return static_cast<float>(std::accumulate(im.begin(), im.end(), 0.0) / static_cast<double>(im.size()));
}

namespace {

void checkParams(const TamParams& p) {
  if (p.size < 16 || p.size > 2048 || (p.size & (p.size - 1)) != 0)
    throw UsageError("expected a tonal art map size that is a power of two in 16 .. 2048, found " +
                     std::to_string(p.size));
  if (p.drawnLevels < 1) throw UsageError("expected at least one drawn level, found " + std::to_string(p.drawnLevels));
  if (!(p.darkest >= 0.0F && p.darkest < 1.0F) || !(p.strokeWidth >= 0.5F && p.strokeWidth <= 8.0F))
    throw UsageError("expected darkest in [0, 1) and a stroke width in [0.5, 8] texels");
  if (p.grade < 0 || p.grade >= kPencilGrades || !(p.tooth >= 1.0F && p.tooth <= 32.0F) ||
      !(p.toothDepth >= 0.0F && p.toothDepth <= 1.0F))
    throw UsageError("expected a pencil grade 6H .. 8B, a paper tooth of 1 .. 32 texels and a depth in [0, 1]");
}

/// The strokes of one direction in the order every image takes them (Praun et al. 2001's
/// nesting, with the placement made even): rows across the tile at heights
/// y_k = frac(y_0 + k / phi), the golden-ratio sequence, whose every prefix splits the tile into
/// gaps of at most three lengths, in ratio phi (the three-gap theorem: Sos 1958, Swierczkowski
/// 1959). Each tone at each level is a prefix of the list, so its rows are evenly spaced
/// whatever their count, and a darker tone or a finer level continues the list. A row is strokes
/// laid end to end from a random start, overlapping at their tapered ends, until it closes around
/// the tile.
class StrokeList {
public:
  StrokeList(bool alongT, std::uint64_t seed) : alongT_(alongT), random_{seed} {
    row_ = static_cast<float>(random_.uniform());
  }
  const TamStroke& at(std::size_t i) {
    while (strokes_.size() <= i) extend();
    return strokes_[i];
  }

private:
  bool alongT_;
  SplitMix64 random_;
  std::vector<TamStroke> strokes_;
  float row_ = 0;        // this row's height in the tile
  float start_ = 0;      // where the row began
  float left_ = 0;       // the next stroke's start along the row
  bool rowOpen_ = false; // a row is being laid

  void extend() {
    constexpr float kInverseGolden = 0.6180339887F;
    if (!rowOpen_) {
      start_ = left_ = static_cast<float>(random_.uniform());
      rowOpen_ = true;
    }
    TamStroke s{};
    // A third to two thirds of a tile long, the ends of neighbours overlapping over 0.03-0.09 (a
    // stroke tapers over its last 0.18 of length: the overlap keeps the row dark where they meet);
    // the row's last stroke reaches to its first.
    s.length = static_cast<float>(random_.uniform(0.35, 0.65));
    const float overlap = static_cast<float>(random_.uniform(0.03, 0.09));
    const float remaining = start_ + 1.0F + overlap - left_;
    if (remaining <= 0.65F)
      s.length = std::max(remaining, 0.35F), rowOpen_ = false;
    else // leave the row's last stroke at least a third of a tile
      s.length = std::clamp(std::min(s.length, remaining - 0.35F), 0.35F, 0.65F);
    // Within 0.015 rad of the axis and bent by up to 0.004 of a tile: its ends within 0.005 of a
    // tile of the row (1.25 texels at 256), under a third of the darkest single hatching's
    // spacing there (4.4 texels), so neighbouring rows do not touch.
    s.angle = static_cast<float>(random_.uniform(-0.015, 0.015));
    s.bend = static_cast<float>(random_.uniform(-0.004, 0.004));
    s.pressure = static_cast<float>(random_.uniform(0.85, 1.0));
    const float along = left_ + 0.5F * s.length;
    s.cx = alongT_ ? row_ : along - std::floor(along);
    s.cy = alongT_ ? along - std::floor(along) : row_;
    s.alongT = alongT_;
    left_ += s.length - overlap;
    if (!rowOpen_) row_ = row_ + kInverseGolden - std::floor(row_ + kInverseGolden);
    strokes_.push_back(s);
  }
};

/// The map being drawn: per level the paper's height, the image so far and its sum; tone by tone,
/// level by level from the coarsest, the next strokes of the tone's direction's list drawn until
/// the level's mean is nearest the tone's target.
class TamDrawing {
public:
  TamDrawing(const TamParams& p, TonalArtMap& m)
      : p_(p), m_(m), graphite_(Graphite::ofGrade(p.grade)), rows_{StrokeList(false, p.seed), {}, 0},
        columns_{StrokeList(true, ~p.seed), {}, 0} {
    const int levels = m.params.drawnLevels;
    height_.push_back(paperHeight(p.size, p.tooth, p.toothDepth, p.seed));
    for (int l = 1; l < levels; ++l) height_.push_back(halve(height_.back(), m.levelSize(l - 1)));
    for (int l = 0; l < levels; ++l) current_.emplace_back(height_[static_cast<std::size_t>(l)].size(), 1.0F);
    for (int l = 0; l < levels; ++l) sum_.push_back(static_cast<double>(current_[static_cast<std::size_t>(l)].size()));
    rows_.drawn.assign(static_cast<std::size_t>(levels), 0);
    columns_.drawn.assign(static_cast<std::size_t>(levels), 0);
    m.images.push_back(current_); // tone 0: the paper
  }

  /// Tone `tone`'s strokes on every level, then its images and thresholds.
  void drawTone(int tone) {
    const double target = m_.target(tone);
    const bool alongT = tone > kTamTones / 2;
    toneStart_ = sum_;
    threshold_.resize(current_.size()), strongest_.resize(current_.size());
    for (std::size_t l = 0; l < current_.size(); ++l) {
      threshold_[l].assign(current_[l].size(), -1.0F);
      strongest_[l].assign(current_[l].size(), 0.0F);
    }
    Direction& d = alongT ? columns_ : rows_;
    for (int level = m_.params.drawnLevels - 1; level >= 0; --level) {
      // A finer level holds at least the strokes of the coarser one (levels nest).
      const std::size_t atLeast = level + 1 < m_.params.drawnLevels ? d.drawn[static_cast<std::size_t>(level) + 1] : 0;
      drawLevel(tone, level, target, d, atLeast);
    }
    m_.images.push_back(current_);
    auto& thresholds = m_.thresholds.emplace_back();
    for (std::size_t l = 0; l < current_.size(); ++l)
      thresholds.push_back(normalisedThresholds(l, toneStart_[l] - sum_[l], m_.levelSize(static_cast<int>(l))));
  }

private:
  const TamParams& p_;
  TonalArtMap& m_;
  const Graphite graphite_;
  /// A direction's strokes, how many of them each level has drawn, and how many any level has.
  struct Direction {
    StrokeList list;
    std::vector<std::size_t> drawn;
    std::size_t recorded = 0;
  };
  Direction rows_, columns_; // single hatching's, cross-hatching's
  std::vector<std::vector<float>> height_, current_;
  std::vector<double> sum_;
  // The tone being drawn, per level and texel: the darkening of the level before the stroke that
  // darkened the texel most, plus half that stroke's own (-1: no stroke yet), and that most.
  std::vector<std::vector<float>> threshold_, strongest_;
  std::vector<double> toneStart_;                      // sum_ when the tone began
  std::vector<std::pair<std::size_t, float>> touched_; // the texels a stroke darkens, by how much

  /// The tone's thresholds at level l (TonalArtMap::thresholds): each texel's stroke's middle as
  /// a share of the tone's darkening `total` there; a texel no stroke touched takes its most
  /// darkened 4-neighbour's (so filtering at a stroke's edge does not mix in a foreign
  /// threshold), 1/2 if none.
  std::vector<float> normalisedThresholds(std::size_t l, double total, int n) const {
    const auto& t = threshold_[l];
    const auto& d = strongest_[l];
    std::vector<float> out(t.size(), 0.5F);
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        std::size_t from = static_cast<std::size_t>(y) * n + x;
        if (t[from] < 0) {
          float most = 0;
          for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{n - 1, 0}, std::pair{0, 1}, std::pair{0, n - 1}}) {
            const std::size_t j = static_cast<std::size_t>((y + dy) % n) * n + (x + dx) % n;
            if (t[j] >= 0 && d[j] > most) most = d[j], from = j;
          }
        }
        if (t[from] >= 0 && total > 0)
          out[static_cast<std::size_t>(y) * n + x] = std::clamp(static_cast<float>(t[from] / total), 0.0F, 1.0F);
      }
    return out;
  }

  /// The stroke's darkening of level `level` as it stands.
  double darkening(const TamStroke& s, int level) const {
    const auto& im = current_[static_cast<std::size_t>(level)];
    const auto& gr = height_[static_cast<std::size_t>(level)];
    double d = 0;
    forEachTexel(s, m_.levelSize(level), p_.strokeWidth,
                 [&](std::size_t i, float c, float pr) { d += im[i] - graphite_.apply(im[i], c, pr, gr[i]); });
    return d;
  }

  /// Draws `s` on level `level`, noting each texel's threshold.
  void draw(const TamStroke& s, int level) {
    const std::size_t l = static_cast<std::size_t>(level);
    auto& im = current_[l];
    const auto& gr = height_[l];
    double& sum = sum_[l];
    const double before = sum;
    touched_.clear();
    forEachTexel(s, m_.levelSize(level), p_.strokeWidth, [&](std::size_t i, float c, float pr) {
      const float next = graphite_.apply(im[i], c, pr, gr[i]);
      sum += static_cast<double>(next) - im[i];
      touched_.emplace_back(i, im[i] - next);
      im[i] = next;
    });
    // The stroke's middle in the tone's darkening at this level (drawTone normalises it).
    const float middle = static_cast<float>(toneStart_[l] - 0.5 * (before + sum));
    auto& t = threshold_[l];
    auto& most = strongest_[l];
    for (const auto& [i, d] : touched_)
      if (d > most[i]) most[i] = d, t[i] = middle;
  }

  /// The direction's next strokes on `level` until its mean is nearest `target`, and at least
  /// `atLeast` of them there.
  void drawLevel(int tone, int level, double target, Direction& d, std::size_t atLeast) {
    const double area = static_cast<double>(current_[static_cast<std::size_t>(level)].size());
    std::size_t& drawn = d.drawn[static_cast<std::size_t>(level)];
    for (int guard = 0; guard < 1000000; ++guard) {
      const TamStroke next = d.list.at(drawn); // a copy: the list grows as it is read
      if (drawn >= atLeast) {
        const double before = sum_[static_cast<std::size_t>(level)] / area;
        const double own = darkening(next, level), after = before - own / area;
        // Stopping here is nearer the target (or the tooth is full: nothing darkens any more).
        if (before <= target || own <= 0 || target - after > before - target) break;
      }
      draw(next, level);
      if (drawn == d.recorded) { // first drawn here: its tone and level (TamStroke)
        TamStroke s = next;
        s.tone = tone, s.level = level;
        m_.strokes.push_back(s);
        ++d.recorded;
      }
      ++drawn;
    }
  }
};
} // namespace

TonalArtMap makeTonalArtMap(const TamParams& p) {
  checkParams(p);
  TonalArtMap m;
  m.params = p;
  while (m.params.drawnLevels > 1 && (p.size >> (m.params.drawnLevels - 1)) < 8) --m.params.drawnLevels;
  TamDrawing drawing(p, m);
  for (int tone = 1; tone <= kTamTones; ++tone) drawing.drawTone(tone);
  return m;
}

raster::Texture TonalArtMap::texture() const {
  const int levels = params.drawnLevels;
  constexpr int kLayers = kTamTones;
  auto texel = [](float v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0F, 1.0F) * 255.0F)); };
  std::vector<raster::TextureLevel> chain;
  for (int l = 0; l < levels; ++l) {
    const int n = levelSize(l);
    const std::size_t texels = static_cast<std::size_t>(n) * n;
    raster::TextureLevel level{n, n, kLayers, std::vector<std::uint8_t>(texels * kLayers * 4)};
    for (int k = 1; k <= kTamTones; ++k) {
      const auto& lighter = images[static_cast<std::size_t>(k - 1)][static_cast<std::size_t>(l)];
      const auto& darker = images[static_cast<std::size_t>(k)][static_cast<std::size_t>(l)];
      const auto& threshold = thresholds[static_cast<std::size_t>(k - 1)][static_cast<std::size_t>(l)];
      std::uint8_t* out = level.texels.data() + static_cast<std::size_t>(k - 1) * texels * 4;
      for (std::size_t i = 0; i < texels; ++i)
        out[4 * i] = texel(lighter[i]), out[4 * i + 1] = texel(darker[i]), out[4 * i + 2] = texel(threshold[i]),
                out[4 * i + 3] = 255;
    }
    chain.push_back(std::move(level));
  }
  // The coarser levels: box filters of the coarsest drawn one (Texture::generateMipmaps), their
  // strokes blended linearly between the tones.
  raster::Texture coarse(raster::TextureTarget::Tex2DArray, raster::TextureFormat::RGBA8, chain.back().width,
                         chain.back().height, kLayers, chain.back().texels);
  coarse.generateMipmaps();
  for (int l = 1; l < coarse.levelCount(); ++l) {
    raster::TextureLevel level = coarse.level(l);
    for (std::size_t i = 0; i < level.texels.size(); i += 4) level.texels[i + 2] = 128, level.texels[i + 3] = 0;
    chain.push_back(std::move(level));
  }
  return raster::Texture(raster::TextureTarget::Tex2DArray, raster::TextureFormat::RGBA8, std::move(chain));
}

// The default map, drawn at build time by nprt_make_tam and linked into nprt and the Python
// module (shading/tam_builtin.cpp); weak, so that a program without it (the generator itself,
// the tests) has null here and draws the map.
extern "C" {
extern const char nprt_builtin_tam[] __attribute__((weak));
extern const char nprt_builtin_tam_end[] __attribute__((weak));
}

bool tonalArtMapBuiltIn() { return nprt_builtin_tam != nullptr; }

std::string tonalArtMapBytes(const raster::Texture& t) {
  std::string out;
  for (int l = 0; l < t.levelCount(); ++l) {
    const raster::TextureLevel& v = t.level(l);
    const std::int32_t dims[3] = {v.width, v.height, v.depth};
    out.append(reinterpret_cast<const char*>(dims), sizeof dims);
    out.append(reinterpret_cast<const char*>(v.texels.data()), v.texels.size());
  }
  return out;
}

namespace {
/// tonalArtMapBytes' levels back; nothing from bytes that are not such levels.
std::optional<std::vector<raster::TextureLevel>> levelsOf(const std::string& bytes) {
  std::vector<raster::TextureLevel> levels;
  for (std::size_t at = 0; at < bytes.size();) {
    std::int32_t dims[3];
    if (bytes.size() - at < sizeof dims) return std::nullopt;
    std::memcpy(dims, bytes.data() + at, sizeof dims);
    at += sizeof dims;
    if (dims[0] < 1 || dims[1] < 1 || dims[2] < 1 || dims[0] > 4096 || dims[1] > 4096 || dims[2] > 16)
      return std::nullopt;
    const std::size_t n = std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(dims[2]) * 4;
    if (bytes.size() - at < n) return std::nullopt;
    levels.push_back(
        {dims[0],
         dims[1],
         dims[2],
         {bytes.begin() + static_cast<std::ptrdiff_t>(at), bytes.begin() + static_cast<std::ptrdiff_t>(at + n)}});
    at += n;
  }
  if (levels.empty()) return std::nullopt;
  return levels;
}
} // namespace

std::shared_ptr<const raster::Texture> tonalArtMapTexture(const TamParams& p) {
  static std::mutex mutex;
  static std::vector<std::pair<TamParams, std::shared_ptr<const raster::Texture>>> memory;
  const std::lock_guard lock(mutex);
  for (const auto& [q, t] : memory)
    if (q == p) return t;
  auto texture = [](std::vector<raster::TextureLevel> levels) {
    return std::make_shared<const raster::Texture>(raster::TextureTarget::Tex2DArray, raster::TextureFormat::RGBA8,
                                                   std::move(levels));
  };
  auto made = [&]() -> std::shared_ptr<const raster::Texture> {
    if (p == TamParams{} && nprt_builtin_tam != nullptr) {
      const Stage stage("scene: tonal art map, built in");
      if (auto levels = levelsOf(std::string(nprt_builtin_tam, nprt_builtin_tam_end)))
        return texture(std::move(*levels));
    }
    // On disk (core/cache.hpp): drawing the map is some 15 ms of a pencil render at the default size,
    // and it depends on its parameters alone.
    cache::KeyBuilder k("tam");
    k.value(p.size).value(p.drawnLevels).value(p.darkest).value(p.strokeWidth).value(p.seed);
    k.value(p.grade).value(p.tooth).value(p.toothDepth);
    const cache::Key ck = k.key();
    if (const auto bytes = cache::load("tam", ck))
      if (auto levels = levelsOf(*bytes)) return texture(std::move(*levels));
    const Stage stage("scene: tonal art map, drawn (not cached)");
    auto t = std::make_shared<const raster::Texture>(makeTonalArtMap(p).texture());
    cache::store("tam", ck, tonalArtMapBytes(*t));
    return t;
  }();
  memory.emplace_back(p, made); // after the map is made: parameters it refuses are not kept
  return made;
}

} // namespace nprt::shading
