// Image files (imageio/image_io.hpp): PNG by libpng and zlib against OpenImageIO's reader, and OpenImageIO
// loaded only by the commands that need it (imageio/oiio_plugin.hpp).

#include "nprt/imageio/image_io.hpp"
#include "nprt/imageio/png.hpp"

#include "nprt/core/parallel.hpp"

#include <catch2/catch.hpp>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <zlib.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <tuple>
#include <vector>

namespace {

/// A PNG in memory as OpenImageIO decodes it (an independent reader): 8-bit pixels, top row first.
std::vector<unsigned char> oiioDecode(const std::string& png, int& w, int& h, int& channels) {
  OIIO::Filesystem::IOMemReader memory(png.data(), png.size());
  auto in = OIIO::ImageInput::create("png");
  REQUIRE(in);
  REQUIRE(in->set_ioproxy(&memory));
  OIIO::ImageSpec spec, config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  INFO(OIIO::geterror());
  REQUIRE(in->open("x.png", spec, config));
  w = in->spec().width, h = in->spec().height, channels = in->spec().nchannels;
  std::vector<unsigned char> px(static_cast<std::size_t>(w) * h * channels);
  REQUIRE(in->read_image(0, 0, 0, -1, OIIO::TypeDesc::UINT8, px.data()));
  return px;
}

/// The filter type byte of every row of a PNG (its IDAT chunks inflated; each row is a filter
/// byte and then width x channels bytes).
std::vector<int> rowFilters(const std::string& png, int w, int h, int channels) {
  std::string idat;
  for (std::size_t at = 8; at + 12 <= png.size();) {
    const auto byte = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(png[i])); };
    const std::uint32_t n = byte(at) << 24 | byte(at + 1) << 16 | byte(at + 2) << 8 | byte(at + 3);
    if (png.compare(at + 4, 4, "IDAT") == 0) idat.append(png, at + 8, n);
    at += 12 + n;
  }
  const std::size_t row = 1 + static_cast<std::size_t>(w) * channels;
  std::vector<unsigned char> raw(row * h);
  uLongf size = raw.size();
  REQUIRE(uncompress(raw.data(), &size, reinterpret_cast<const Bytef*>(idat.data()), idat.size()) == Z_OK);
  REQUIRE(size == raw.size());
  std::vector<int> filters;
  for (int y = 0; y < h; ++y) filters.push_back(raw[y * row]);
  return filters;
}

/// A file's pixels, 8-bit, as OpenImageIO decodes them.
std::vector<unsigned char> decode(const std::string& file, int& w, int& h, int& channels) {
  auto in = OIIO::ImageInput::open(file);
  REQUIRE(in);
  w = in->spec().width, h = in->spec().height, channels = in->spec().nchannels;
  std::vector<unsigned char> px(static_cast<std::size_t>(w) * h * channels);
  REQUIRE(in->read_image(0, 0, 0, -1, OIIO::TypeDesc::UINT8, px.data()));
  return px;
}

/// A file's pixels as stored (alpha unassociated, as PNG defines it), read by OpenImageIO as T (8 or
/// 16 bits), with the file's own bits a sample and its channels (3 or 4).
template <class T>
std::vector<T> decodeStored(const std::string& file, int& w, int& h, int& bits, int* channels = nullptr) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(file, &config);
  REQUIRE(in);
  w = in->spec().width, h = in->spec().height, bits = static_cast<int>(in->spec().format.size()) * 8;
  const int n = in->spec().nchannels;
  REQUIRE((n == 3 || n == 4));
  if (channels) *channels = n;
  std::vector<T> px(static_cast<std::size_t>(w) * h * static_cast<std::size_t>(n));
  REQUIRE(in->read_image(0, 0, 0, -1, sizeof(T) == 2 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8, px.data()));
  return px;
}

/// nprt with `args` under LD_DEBUG=libs (and the variables `env`, "NAME=VALUE ..."): its exit
/// status, and whether it loaded `library`.
std::pair<int, bool> loads(const std::string& args, const std::string& library, const std::string& env = "") {
  const std::string cmd = env + " LD_DEBUG=libs " + std::string(NPRT_BINARY_DIR) + "/bin/nprt " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::string out;
  std::array<char, 4096> buf{};
  for (std::size_t n; (n = fread(buf.data(), 1, buf.size(), p)) > 0;) out.append(buf.data(), n);
  const int st = pclose(p);
  const int status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  if (status != 0) { // what went wrong, without the loader's lines
    std::string said;
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);)
      if (line.find("nprt") != std::string::npos || line.find("ERROR") != std::string::npos ||
          line.find("runtime error") != std::string::npos || line.find("Sanitizer") != std::string::npos ||
          line.find("#") == 4)
        said += line + '\n';
    UNSCOPED_INFO(args << ": exit " << status << "\n" << said);
  }
  return {status, out.find(library) != std::string::npos};
}
std::pair<int, bool> loadsOiio(const std::string& args) { return loads(args, "libOpenImageIO"); }

} // namespace

TEST_CASE("PNG: OpenImageIO decodes the same pixels, every row filtered Up, RGBA and RGB, odd sizes, any threads",
          "[image]") {
  std::mt19937 rng(5);
  // 1500 x 200 RGBA is 5 strips of 43 rows (png.cpp), the last one short; 333 x 101 RGB one.
  for (const auto& [w, h] : {std::pair{1, 1}, {7, 3}, {64, 48}, {333, 101}, {1500, 200}})
    for (const int channels : {4, 3})
      for (const bool noise : {true, false}) {
        INFO(w << "x" << h << " channels " << channels << (noise ? " noise" : " gradient"));
        std::vector<unsigned char> px(static_cast<std::size_t>(w) * h * channels);
        for (std::size_t i = 0; i < px.size(); ++i)
          px[i] = noise ? static_cast<unsigned char>(rng() & 0xFF)
                        : static_cast<unsigned char>((i / channels) % w * 255 / std::max(1, w - 1));
        const std::string ours =
            nprt::imageio::encodePng(w, h, channels, px.data(), static_cast<std::ptrdiff_t>(w) * channels);
        int rw = 0, rh = 0, rc = 0;
        CHECK(oiioDecode(ours, rw, rh, rc) == px);
        CHECK(std::tuple{rw, rh, rc} == std::tuple{w, h, channels});
        // The encoding chosen in png.cpp: filter type 2 (Up, PNG spec 9.2) on every row; an image
        // one row high has no prior row, and libpng writes it with None (0).
        const std::vector<int> up(static_cast<std::size_t>(h), h == 1 ? 0 : 2);
        CHECK(rowFilters(ours, w, h, channels) == up);
        // Bottom row first with a negative stride: the same file as the rows flipped in memory.
        std::vector<unsigned char> flipped(px.size());
        const std::size_t row = static_cast<std::size_t>(w) * channels;
        for (int y = 0; y < h; ++y) std::copy_n(px.begin() + y * row, row, flipped.begin() + (h - 1 - y) * row);
        CHECK(nprt::imageio::encodePng(w, h, channels, flipped.data() + (h - 1) * row,
                                       -static_cast<std::ptrdiff_t>(row)) == ours);
        // The strips are the image's, not the threads': the same file on one thread.
        CHECK(nprt::parallel::withThreads(1, [&] {
                return nprt::imageio::encodePng(w, h, channels, px.data(), static_cast<std::ptrdiff_t>(w) * channels);
              }) == ours);
      }
}

TEST_CASE("PNG of opaque RGBA pixels: stored as RGB, the same colours, alpha full on reading", "[image]") {
  std::mt19937 rng(9);
  for (const auto& [w, h] : {std::pair{1, 1}, {5, 4}, {1500, 200}}) {
    INFO(w << "x" << h);
    std::vector<unsigned char> rgba(static_cast<std::size_t>(w) * h * 4), rgb;
    for (std::size_t i = 0; i < rgba.size(); ++i) rgba[i] = i % 4 == 3 ? 255 : static_cast<unsigned char>(rng() & 0xFF);
    for (std::size_t i = 0; i < rgba.size(); i += 4)
      rgb.insert(rgb.end(), rgba.begin() + static_cast<std::ptrdiff_t>(i),
                 rgba.begin() + static_cast<std::ptrdiff_t>(i + 3));
    const auto stride = static_cast<std::ptrdiff_t>(w) * 4;
    const std::string dropped = nprt::imageio::encodePng(w, h, 4, rgba.data(), stride, false);
    // The same file as the RGB pixels given as RGB: the alpha is left out before filtering.
    CHECK(dropped == nprt::imageio::encodePng(w, h, 3, rgb.data(), static_cast<std::ptrdiff_t>(w) * 3));
    int rw = 0, rh = 0, rc = 0;
    CHECK(oiioDecode(dropped, rw, rh, rc) == rgb);
    CHECK(rc == 3);
    CHECK(rowFilters(dropped, w, h, 3) == std::vector<int>(static_cast<std::size_t>(h), h == 1 ? 0 : 2));
    // Bottom row first with a negative stride: the same file.
    std::vector<unsigned char> flipped(rgba.size());
    for (int y = 0; y < h; ++y) std::copy_n(rgba.begin() + y * stride, stride, flipped.begin() + (h - 1 - y) * stride);
    CHECK(nprt::imageio::encodePng(w, h, 4, flipped.data() + (h - 1) * stride, -stride, false) == dropped);
    // 16 bits a sample: the RGB samples of the RGBA ones.
    std::vector<std::uint16_t> wide(rgba.size()), wideRgb;
    for (std::size_t i = 0; i < wide.size(); ++i)
      wide[i] = static_cast<std::uint16_t>(rgba[i] * 257 ^ (i % 4 == 3 ? 0 : i % 7));
    for (std::size_t i = 0; i < wide.size(); i += 4)
      wideRgb.insert(wideRgb.end(), wide.begin() + static_cast<std::ptrdiff_t>(i),
                     wide.begin() + static_cast<std::ptrdiff_t>(i + 3));
    CHECK(nprt::imageio::encodePng16(w, h, 4, wide.data(), stride, false) ==
          nprt::imageio::encodePng16(w, h, 3, wideRgb.data(), static_cast<std::ptrdiff_t>(w) * 3));
  }
}

TEST_CASE("16-bit PNG: OpenImageIO decodes the same samples, several strips, any threads", "[image]") {
  std::mt19937 rng(7);
  for (const auto& [w, h] : {std::pair{1, 1}, {5, 3}, {900, 120}}) { // 900 x 120 RGBA16: 17 strips of 7 rows
    INFO(w << "x" << h);
    std::vector<std::uint16_t> px(static_cast<std::size_t>(w) * h * 4);
    for (auto& v : px) v = static_cast<std::uint16_t>(rng() & 0xFFFF);
    const auto row = static_cast<std::ptrdiff_t>(w) * 4;
    const std::string ours = nprt::imageio::encodePng16(w, h, 4, px.data(), row);
    const std::string path = std::string(NPRT_BINARY_DIR) + "/png16.png";
    {
      std::FILE* f = std::fopen(path.c_str(), "wb");
      REQUIRE(f);
      REQUIRE(std::fwrite(ours.data(), 1, ours.size(), f) == ours.size());
      std::fclose(f);
    }
    int rw = 0, rh = 0, bits = 0;
    CHECK(decodeStored<std::uint16_t>(path, rw, rh, bits) == px);
    CHECK(std::tuple{rw, rh, bits} == std::tuple{w, h, 16});
    CHECK(nprt::parallel::withThreads(1, [&] { return nprt::imageio::encodePng16(w, h, 4, px.data(), row); }) == ours);
    std::filesystem::remove(path);
  }
}

TEST_CASE("render --bit-depth 16: the 8-bit image widened exactly at one sample a pixel, the resolve's averages to "
          "1/65535 with more (within half an 8-bit step of the 8-bit image), PNG and TIFF",
          "[image]") {
  const std::string dir = std::string(NPRT_BINARY_DIR) + "/bit-depth-out/";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const int n : {1, 2}) {
    const std::string scene = "render --mesh bunny --style pencil --width 120 --height 90 --supersample " +
                              std::to_string(n) + " --out " + dir;
    REQUIRE(loads(scene + "a.png", "x").first == 0);
    int w = 0, h = 0, b8 = 0, c8 = 0;
    const std::vector<unsigned char> narrow = decodeStored<unsigned char>(dir + "a.png", w, h, b8, &c8);
    REQUIRE(b8 == 8);
    CHECK(c8 == 3); // opaque (white paper): PNG as RGB
    for (const char* ext : {".png", ".tif"}) {
      INFO("supersample " << n << ", " << ext);
      REQUIRE(loads(scene + "b" + ext + " --bit-depth 16", "x").first == 0);
      int w16 = 0, h16 = 0, bits = 0, c16 = 0;
      const std::vector<std::uint16_t> wide = decodeStored<std::uint16_t>(dir + "b" + ext, w16, h16, bits, &c16);
      REQUIRE(std::tuple{w16, h16, bits} == std::tuple{w, h, 16});
      CHECK(c16 == (std::string(ext) == ".png" ? 3 : 4)); // TIFF keeps its alpha, full
      std::size_t finer = 0;                              // samples that no 8-bit value widens to
      double worst = 0;
      for (std::size_t p = 0; p < static_cast<std::size_t>(w) * h; ++p) {
        if (c16 == 4) CHECK(wide[4 * p + 3] == 65535);
        for (std::size_t k = 0; k < 3; ++k) {
          const std::uint16_t v16 = wide[p * static_cast<std::size_t>(c16) + k];
          const unsigned char v8 = narrow[p * 3 + k];
          if (n == 1) CHECK(v16 == v8 * 257);
          worst = std::max(worst, std::abs(v16 / 257.0 - v8));
          finer += v16 % 257 != 0;
        }
      }
      // Both round the same average v: |v16 / 257 - 255 v| <= 0.5 / 257 and |v8 - 255 v| <= 0.5.
      CHECK(worst <= 0.5 + 0.5 / 257 + 1e-9);
      if (n == 2) CHECK(finer > 100); // the precision is there: the 4-sample averages between 8-bit steps
    }
  }
  // The curvature legend is drawn at 8 bits: refused, nothing written.
  CHECK(loads("render --mesh eight --style curvature --bit-depth 16 --out " + dir + "k.png", "x").first == 2);
  CHECK_FALSE(std::filesystem::exists(dir + "k.png"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("nprt loads OpenImageIO only for a format beyond PNG (the EXR holds the PNG's pixels), cairo only for PDF, "
          "OpenGL only for the GL backend, Embree only to cast rays",
          "[image]") {
  const std::string dir = std::string(NPRT_BINARY_DIR) + "/image-io-out/";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string scene = "render --mesh eight --style three-tone --width 64 --height 48 --out " + dir;
  CHECK(loadsOiio("--help") == std::pair{0, false});
  CHECK(loadsOiio("info --mesh eight") == std::pair{0, false});
  CHECK(loadsOiio(scene + "a.png") == std::pair{0, false});
  CHECK(loadsOiio(scene + "a.exr") == std::pair{0, true});
  CHECK(loadsOiio(scene + "a.tif") == std::pair{0, true});
  int w = 0, h = 0, c = 0, we = 0, he = 0, ce = 0, wt = 0, ht = 0, ct = 0;
  // The PNG of this opaque image is RGB, the EXR and TIFF RGBA with alpha full: the same colours
  // (8-bit values survive EXR's half floats exactly).
  const auto png = decode(dir + "a.png", w, h, c);
  CHECK(c == 3);
  const auto opaqueRgb = [](const std::vector<unsigned char>& rgba) {
    std::vector<unsigned char> rgb;
    for (std::size_t i = 0; i < rgba.size(); i += 4) {
      rgb.insert(rgb.end(), rgba.begin() + static_cast<std::ptrdiff_t>(i),
                 rgba.begin() + static_cast<std::ptrdiff_t>(i + 3));
      CHECK(rgba[i + 3] == 255);
    }
    return rgb;
  };
  CHECK(opaqueRgb(decode(dir + "a.exr", we, he, ce)) == png);
  CHECK(opaqueRgb(decode(dir + "a.tif", wt, ht, ct)) == png);
  CHECK(std::tuple{we, he, ce} == std::tuple{64, 48, 4});
  CHECK(ct == 4);
  // --depth-out: the window depth as float (channel Z), exactly 1 where nothing was drawn (the
  // primid image's black), inside (0, 1) elsewhere, every value a D24 step: the float nearest
  // k / (2^24 - 1) for a whole k.
  REQUIRE(loads("render --mesh eight --style primid --width 64 --height 48 --view 30,20 --depth-out " + dir +
                    "z.exr --out " + dir + "id.png",
                "libOpenImageIO") == std::pair{0, true});
  int wz = 0, hz = 0, cz = 0;
  {
    auto in = OIIO::ImageInput::open(dir + "z.exr");
    REQUIRE(in);
    CHECK(in->spec().format == OIIO::TypeDesc::FLOAT);
    REQUIRE(in->spec().nchannels == 1);
    CHECK(in->spec().channelnames[0] == "Z");
    wz = in->spec().width, hz = in->spec().height;
    std::vector<float> z(static_cast<std::size_t>(wz) * hz);
    REQUIRE(in->read_image(0, 0, 0, 1, OIIO::TypeDesc::FLOAT, z.data()));
    const auto id = decode(dir + "id.png", w, h, cz);
    REQUIRE(std::tuple{w, h} == std::tuple{wz, hz});
    std::size_t drawn = 0;
    for (std::size_t i = 0; i < z.size(); ++i) {
      const bool none = id[4 * i] == 0 && id[4 * i + 1] == 0 && id[4 * i + 2] == 0;
      if (none) {
        CHECK(z[i] == 1.0F);
        continue;
      }
      ++drawn;
      CHECK(z[i] > 0.0F);
      CHECK(z[i] < 1.0F);
      const double k = std::round(static_cast<double>(z[i]) * 16777215.0);
      CHECK(z[i] == static_cast<float>(k / 16777215.0));
    }
    CHECK(drawn > 100);
  }
  CHECK(loads("render --mesh eight --depth-out " + dir + "z.png --out " + dir + "q.png", "x").first == 1);
  // cairo (with its X11 and font libraries) only for a PDF: not for the SVG, nor for renders.
  const std::string lines = "lines --mesh eight --width 64 --height 48 --out " + dir;
  CHECK(loads(lines + "l.svg", "libcairo") == std::pair{0, false});
  CHECK(loads(scene + "b.png", "libcairo") == std::pair{0, false});
  CHECK(loads(lines + "l.pdf", "libcairo") == std::pair{0, true});
  CHECK(std::filesystem::file_size(dir + "l.pdf") > 0);
  // OpenGL's libraries (libepoxy; GLFW and X11 with it) only for the GL backend (gl_plugin.hpp).
  CHECK(loads("--help", "libepoxy") == std::pair{0, false});
  CHECK(loads("info --mesh eight", "libglfw") == std::pair{0, false});
  CHECK(loads(scene + "c.png", "libepoxy") == std::pair{0, false});
  CHECK(loads(scene + "c.png", "libnprt_gl") == std::pair{0, false});
  // (llvmpipe leaves two blocks allocated after a draw, which LeakSanitizer would report: .ci/run)
  CHECK(loads(scene + "g.png --backend gl", "libepoxy", "ASAN_OPTIONS=detect_leaks=0") == std::pair{0, true});
  // Embree only where rays are cast (embree_plugin.hpp): ray-cast line visibility, nprt lines.
  CHECK(loads(scene + "e.png", "libembree") == std::pair{0, false});
  CHECK(loads(scene + "e.png --line-visibility embree", "libembree") == std::pair{0, true});
  CHECK(loads(lines + "e.svg", "libembree") == std::pair{0, true});
  // A format nothing can write: one error line naming the file, exit 1, nothing left behind.
  CHECK(loadsOiio(scene + "a.xyz").first == 1);
  CHECK_FALSE(std::filesystem::exists(dir + "a.xyz"));
  std::filesystem::remove_all(dir);
}
