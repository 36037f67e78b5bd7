// The `nprt` executable end to end: `info --json` on every shared mesh, exit codes and messages.

#include "test_support.hpp"

#include "run_nprt.hpp"

#include "nprt/preprocess/mesh_io.hpp"

#include <OpenImageIO/imagebuf.h>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <sys/wait.h>
#include <vector>

using nprt::test::Run;
using nprt::test::runNprt;

namespace {
std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// An image file's 8-bit pixels as RGBA, OpenImageIO's decoding, and its channels: an RGB file
/// (nprt writes an image opaque everywhere so) has alpha 255.
std::vector<std::array<std::uint8_t, 4>> rgbaOf(const std::string& file, int* channels = nullptr) {
  OIIO::ImageBuf img(file);
  REQUIRE(img.read(0, 0, true, OIIO::TypeDesc::UINT8));
  const int w = img.spec().width, h = img.spec().height, n = img.spec().nchannels;
  REQUIRE((n == 3 || n == 4));
  if (channels) *channels = n;
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(w) * h * n);
  img.get_pixels(OIIO::ROI(0, w, 0, h, 0, 1, 0, n), OIIO::TypeDesc::UINT8, bytes.data());
  std::vector<std::array<std::uint8_t, 4>> px(static_cast<std::size_t>(w) * h, {0, 0, 0, 255});
  for (std::size_t i = 0; i < px.size(); ++i)
    std::copy_n(bytes.begin() + static_cast<std::ptrdiff_t>(i) * n, n, px[i].begin());
  return px;
}
} // namespace

TEST_CASE("nprt info --json prints one object with every key, on every shared mesh", "[cli]") {
  for (const std::string& name : nprt::test::sharedMeshNames()) {
    INFO(name);
    const Run r = runNprt("info --json --mesh " + (nprt::test::sharedMeshes() / (name + ".off")).string());
    REQUIRE(r.status == 0);
    const auto j = nlohmann::json::parse(r.out);
    for (const char* key :
         {"vertices", "faces", "input_faces", "degenerate_faces", "duplicate_faces", "boundary_edges", "boundary_loops",
          "non_manifold_edges", "non_manifold_vertices", "components", "genus", "bbox"})
      CHECK(j.contains(key));
  }
  // Figures from shared/README.md: horse 48,485 vertices and 96,966 faces; the quads triangulate to two each.
  const auto horse =
      nlohmann::json::parse(runNprt("info --json --mesh " + (nprt::test::sharedMeshes() / "horse.off").string()).out);
  CHECK(horse["vertices"] == 48485);
  CHECK(horse["faces"] == 96966);
  CHECK(horse["genus"] == 0);
  const auto cube = nlohmann::json::parse(
      runNprt("info --json --mesh " + (nprt::test::sharedMeshes() / "cube_quad.off").string()).out);
  CHECK(cube["input_faces"] == 6);
  CHECK(cube["faces"] == 12);
}

TEST_CASE("nprt info finds a mesh by name through NPRT_MODEL_PATH", "[cli]") {
  const Run r = runNprt("info --json --mesh eight", false);
  // The default path includes ../shared/meshes relative to the source tree.
  REQUIRE(r.status == 0);
  CHECK(nlohmann::json::parse(r.out)["genus"] == 2);
  const Run missing = runNprt("info --mesh eight", true);
  const std::string cmd =
      "env NPRT_MODEL_PATH=/nonexistent " + std::string(NPRT_BINARY_DIR) + "/bin/nprt info --mesh eight 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 512> buf{};
  std::string out(buf.data(), fread(buf.data(), 1, buf.size(), p));
  CHECK(WEXITSTATUS(pclose(p)) == 2); // a --mesh value that names nothing: a usage error
  CHECK(out == "nprt: error: eight: no such file, and no mesh of that name in NPRT_MODEL_PATH (/nonexistent); it "
               "holds no meshes\n");
}

TEST_CASE("nprt: bad files exit 1 with one error line, usage errors exit 2", "[cli]") {
  const std::string bad = std::string(NPRT_BINARY_DIR) + "/bad-input.off";
  std::ofstream(bad) << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n";
  const Run r = runNprt("info --mesh " + bad, true);
  CHECK(r.status == 1);
  CHECK(r.out == "nprt: error: " + bad + ":6: expected vertex indices in [0, 2], found 9\n");
  CHECK(runNprt("info").status == 2);
  CHECK(runNprt("frobnicate").status == 2);
  CHECK(runNprt("--threads 0 info --mesh eight").status == 2);
  CHECK(runNprt("--version", true).out.find("nprt ") == 0);
  CHECK(runNprt("--help").status == 0);
}

TEST_CASE("nprt compare without OpenGL says why in one line and exits 1", "[cli]") {
  // No EGL vendor library: glvnd finds no implementation, as on a machine without Mesa.
  const std::string cmd = "env __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json " + std::string(NPRT_BINARY_DIR) +
                          "/bin/nprt compare --mesh eight --width 16 --height 16 --out " + NPRT_BINARY_DIR +
                          "/no-gl 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::array<char, 1024> buf{};
  const std::string out(buf.data(), fread(buf.data(), 1, buf.size(), p));
  CHECK(WEXITSTATUS(pclose(p)) == 1);
  CHECK(out.rfind("nprt: error: no OpenGL context: ", 0) == 0);
  CHECK(std::count(out.begin(), out.end(), '\n') == 1);
}

TEST_CASE("nprt curvature writes one CSV row per vertex, no NaN, for every estimator", "[cli]") {
  const std::string out = std::string(NPRT_BINARY_DIR) + "/eight-curvature.csv";
  for (const char* estimator : {"taubin1995", "rusinkiewicz2004", "meyer2003", "quadric --rings 3",
                                "cgal-jet --degree 4 --rings 3", "normal-cycle --rings 2"}) {
    INFO(estimator);
    REQUIRE(runNprt("curvature --mesh " + (nprt::test::sharedMeshes() / "eight.off").string() + " --estimator " +
                    estimator + " --normals max1999 --out " + out)
                .status == 0);
    std::ifstream f(out);
    std::string line;
    std::getline(f, line);
    CHECK(line == "vertex,k1,k2,t1x,t1y,t1z,t2x,t2y,t2z,valid");
    int rows = 0, valid = 0;
    while (std::getline(f, line)) {
      ++rows;
      CHECK(line.find("nan") == std::string::npos);
      CHECK(std::count(line.begin(), line.end(), ',') == 9);
      valid += line.back() == '1';
    }
    CHECK(rows == 315); // eight.off's vertices
    CHECK(valid == 315);
  }
  // Out-of-range options: CLI11's one-line error, exit 2 (nothing written).
  CHECK(runNprt("curvature --mesh eight --estimator cgal-jet --degree 5 --out " + out).status == 2);
  CHECK(runNprt("curvature --mesh eight --estimator quadric --rings 0 --out " + out).status == 2);
}

TEST_CASE("nprt curvature --out k.ply writes the mesh with the CSV's values as vertex properties and a summary",
          "[cli]") {
  const std::string dir = std::string(NPRT_BINARY_DIR) + "/",
                    mesh = (nprt::test::sharedMeshes() / "fandisk.off").string();
  const Run csvRun = runNprt("curvature --mesh " + mesh + " --estimator rusinkiewicz2004 --out " + dir + "fk.csv");
  const Run plyRun = runNprt("curvature --mesh " + mesh + " --estimator rusinkiewicz2004 --out " + dir + "fk.PLY");
  REQUIRE(csvRun.status == 0);
  REQUIRE(plyRun.status == 0);
  // The summary on stdout: the same for both files.
  CHECK(csvRun.out == plyRun.out);
  CHECK(plyRun.out.find("invalid    0 of 6475 vertices") != std::string::npos);
  for (const char* q : {"\nk1 ", "\nk2 ", "\nmean H ", "\nGauss K "}) CHECK(plyRun.out.find(q) != std::string::npos);

  // The PLY read back: its own reader gives the input mesh (positions and faces)...
  const auto original = nprt::preprocess::readMesh(mesh), back = nprt::preprocess::readMesh(dir + "fk.PLY");
  CHECK(back.positions == original.positions);
  CHECK(back.triangles == original.triangles);
  // ...and its vertex records (11 floats, a uchar, a float) hold the CSV's values exactly.
  std::ifstream plyFile(dir + "fk.PLY", std::ios::binary);
  const std::string ply((std::istreambuf_iterator<char>(plyFile)), std::istreambuf_iterator<char>());
  REQUIRE(ply.find("format binary_little_endian 1.0\n") != std::string::npos);
  REQUIRE(ply.find("property float k1\nproperty float k2\n") != std::string::npos);
  const std::size_t body = ply.find("end_header\n") + 11, stride = 11 * 4 + 1 + 4;
  std::ifstream csv(dir + "fk.csv");
  std::string line;
  std::getline(csv, line);
  std::size_t v = 0;
  for (; std::getline(csv, line); ++v) {
    float k[11], quality;
    REQUIRE(body + (v + 1) * stride <= ply.size());
    std::memcpy(k, ply.data() + body + v * stride, sizeof k);
    std::memcpy(&quality, ply.data() + body + v * stride + 45, 4);
    const unsigned char valid = static_cast<unsigned char>(ply[body + v * stride + 44]);
    float c[8];
    int id = 0, flag = 0;
    REQUIRE(std::sscanf(line.c_str(), "%d,%f,%f,%f,%f,%f,%f,%f,%f,%d", &id, &c[0], &c[1], &c[2], &c[3], &c[4], &c[5],
                        &c[6], &c[7], &flag) == 10);
    for (int i = 0; i < 8; ++i) CHECK(k[3 + i] == c[i]); // %.9g round-trips a float
    CHECK(valid == flag);
    CHECK(quality == 0.5F * (c[0] + c[1]));
    CHECK(k[0] == original.positions[v].x);
  }
  CHECK(v == 6475);
}

TEST_CASE("nprt curvature-bench --quick writes its CSV, JSON and table", "[cli]") {
  const std::string dir = std::string(NPRT_BINARY_DIR) + "/curvature-bench";
  // At one thread, stderr a pipe: progress one line a step, the last (the horse montage) included;
  // the speed table has one column and reads "1 thread".
  const Run run = runNprt("--threads 1 curvature-bench --quick --out " + dir, true);
  REQUIRE(run.status == 0);
  CHECK(run.out.find('\r') == std::string::npos);
  std::vector<std::string> progress;
  std::istringstream lines(run.out);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("nprt: curvature-bench: ", 0) == 0) progress.push_back(line);
  const std::size_t steps = 6 * 6 * 2 + 7; // surfaces x families x levels, then one horse per estimator
  REQUIRE(progress.size() == steps);
  for (std::size_t k = 0; k < steps; ++k) {
    char count[32];
    std::snprintf(count, sizeof count, " %zu/%zu ", k + 1, steps);
    CHECK(progress[k].find(count) != std::string::npos);
  }
  CHECK(progress.back().find("the horse with") != std::string::npos);
  std::ifstream tableFile(dir + "/table.md");
  const std::string table((std::istreambuf_iterator<char>(tableFile)), std::istreambuf_iterator<char>());
  CHECK(table.find("1 threads") == std::string::npos);
  CHECK(table.find("1 thread.") != std::string::npos);
  const std::size_t speed = table.find("## Speed");
  REQUIRE(speed != std::string::npos);
  const std::string speedHeader = table.substr(speed, table.find("|---", speed) - speed);
  CHECK(std::count(speedHeader.begin(), speedHeader.end(), '|') == 4); // estimator, 1 thread, x peer
  std::ifstream csv(dir + "/results.csv");
  std::string header;
  std::getline(csv, header);
  CHECK(header.rfind("estimator,name,normals,rings,degree,surface,family,level,vertices,mean_edge", 0) == 0);
  int rows = 0, nan = 0;
  for (std::string line; std::getline(csv, line);) ++rows, nan += line.find("nan") != std::string::npos;
  CHECK(rows == 9 * 6 * 2 * 6); // estimators x surfaces x levels x families
  CHECK(nan == 0);
  const auto j = nlohmann::json::parse(std::ifstream(dir + "/results.json"));
  CHECK(j.size() == static_cast<std::size_t>(rows));
  CHECK(std::ifstream(dir + "/table.md").good());
  for (const char* plot :
       {"error_vs_edge.png", "error_vs_edge_jittered.png", "error_vs_noise.png", "speed.png", "error_vs_edge.svg",
        "error_vs_edge_jittered.svg", "error_vs_noise.svg", "speed.svg", "horse_pencil_estimators.png"})
    CHECK(std::filesystem::file_size(dir + "/" + plot) > 1000);
}

TEST_CASE("nprt render --debug-pixel prints the pixel's history and checks it against the render", "[cli]") {
  const std::string out = std::string(NPRT_BINARY_DIR) + "/debug-pixel.png";
  const std::string scene = "render --mesh horse --up z --view 90,10 --style three-tone --width 160 --height 120 ";
  const Run r = runNprt(scene + "--debug-pixel 80,60 --out " + out);
  CHECK(r.status == 0);
  CHECK(r.out.find("nprt: pixel (80, 60) of the image = window (80, 59)") == 0);
  CHECK(r.out.find("draw 0: three-tone triangles") != std::string::npos);
  CHECK(r.out.find("edge functions at the centre") != std::string::npos);
  CHECK(r.out.find("the same colour, depth and primitive id as the full render") != std::string::npos);
  const std::string never = std::string(NPRT_BINARY_DIR) + "/debug-pixel-bad.png";
  std::filesystem::remove(never);
  for (const char* bad : {"80", "80,x", "160,0", "-1,5"}) {
    INFO(bad);
    const Run b = runNprt(scene + "--debug-pixel " + bad + " --out " + never, true);
    CHECK(b.status == 2); // a bad option value: a usage error
    CHECK(b.out.find("nprt: error: --debug-pixel: expected") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(never)); // checked before the render: nothing written
  }
}

TEST_CASE("nprt: a mistyped command, option, value or mesh is answered with the nearest name, exit 2", "[cli]") {
  struct Case {
    const char* args;
    const char* expected; // the one line on stderr
  };
  const Case cases[] = {
      {"rendr --mesh eight", "nprt: error: unknown command 'rendr'; did you mean 'render'? ('nprt --help' lists them)"},
      {"render --mesh eight --stlye pencil --out x.png",
       "nprt: error: unknown option '--stlye'; did you mean '--style'? ('nprt render --help' lists them)"},
      {"--thread 2 info --mesh eight",
       "nprt: error: unknown option '--thread'; did you mean '--threads'? ('nprt --help' lists them)"},
      {"render --mesh eight --style pencl --out x.png",
       "nprt: error: --style: expected one of normals, depth, primid, flat, three-tone, pencil, gooch, curvature, "
       "diffuse, "
       "found 'pencl'; "
       "did you mean 'pencil'? ('nprt --help' or 'nprt COMMAND --help' for the options)"},
      {"render --mesh eight --backend gll --out x.png",
       "nprt: error: --backend: expected one of cpu, gl, found 'gll'; did you mean 'gl'? ('nprt --help' or 'nprt "
       "COMMAND --help' for the options)"},
      {"render --mesh eight --lines silhoutte --out x.png",
       "nprt: error: --lines: expected none or a comma list of silhouette, boundary, crease, contour, suggestive, "
       "ridge, valley, apparent-ridge, found 'silhoutte'; did you mean 'silhouette'?"},
      {"lines --mesh eight --lines contour,ridges --out x.svg",
       "nprt: error: --lines: expected none or a comma list of silhouette, boundary, crease, contour, suggestive, "
       "ridge, valley, apparent-ridge, found 'ridges'; did you mean 'ridge'?"},
      {"render --mesh eight --style pencil --estimator taubin --out x.png",
       "nprt: error: --estimator: expected one of taubin1995, rusinkiewicz2004, meyer2003, quadric, cgal-jet, "
       "normal-cycle, auto, found 'taubin'; did you mean 'taubin1995'? ('nprt --help' or 'nprt COMMAND --help' for the "
       "options)"},
      // Nothing near: no suggestion.
      {"frobnicate", "nprt: error: unknown command 'frobnicate' ('nprt --help' lists them)"},
  };
  for (const Case& c : cases) {
    INFO(c.args);
    const Run r = runNprt(c.args, true);
    CHECK(r.status == 2);
    CHECK(r.out == std::string(c.expected) + "\n");
  }
  // A mesh name: the nearest one in NPRT_MODEL_PATH, and every name there.
  const Run m = runNprt("info --mesh eihgt", true);
  CHECK(m.status == 2);
  CHECK(m.out.find(": did you mean 'eight'? It holds ") != std::string::npos);
  CHECK(m.out.find("torus_quad") != std::string::npos);
  // Bare nprt: its help, exit 2.
  const Run bare = runNprt("");
  CHECK(bare.status == 2);
  CHECK(bare.out.find("Subcommands:") != std::string::npos);
}

TEST_CASE("A mesh's sidecar gives its up axis and view, the options override them, a bad sidecar names its line",
          "[cli]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(NPRT_BINARY_DIR) / "sidecar";
  fs::create_directories(dir);
  fs::copy_file(nprt::test::sharedMeshes() / "eight.off", dir / "eight.off", fs::copy_options::overwrite_existing);
  const std::string mesh = "render --mesh " + (dir / "eight.off").string() + " --style normals --width 48 --height 36 ";
  const std::string scene = mesh + "--view 0,0 ";
  auto png = [&](const std::string& extra, const std::string& name) {
    const fs::path out = dir / name;
    REQUIRE(runNprt(scene + extra + " --out " + out.string()).status == 0);
    std::ifstream f(out, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  fs::remove(dir / "eight.nprt");
  const std::string y = png("", "none.png"), z = png("--up z", "z.png");
  REQUIRE(y != z);
  CHECK(png("--up y", "y.png") == y); // no sidecar: y
  std::ofstream(dir / "eight.nprt") << "# the eight stands on its end\n\nup = z   # z is up\n";
  CHECK(png("", "sidecar.png") == z);
  CHECK(png("--up y", "override.png") == y);
  std::ofstream(dir / "eight.nprt") << "up = z\nupp = y\n";
  const Run bad = runNprt(scene + "--out " + (dir / "bad.png").string(), true);
  CHECK(bad.status == 1);
  CHECK(bad.out == "nprt: error: " + (dir / "eight.nprt").string() +
                       ":2: expected 'up = AXIS', 'rotate = RX,RY,RZ' or 'view = AZ,EL', found 'upp = y'\n");
  // The view: the sidecar's when --view is not given, --view over it; without either, auto.
  auto viewPng = [&](const std::string& extra, const std::string& name) {
    const fs::path out = dir / name;
    REQUIRE(runNprt(mesh + extra + " --out " + out.string()).status == 0);
    std::ifstream f(out, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  fs::remove(dir / "eight.nprt");
  const std::string side = viewPng("--view 30,20", "v30.png");
  std::ofstream(dir / "eight.nprt") << "view = 30, 20\n";
  CHECK(viewPng("", "side-view.png") == side);
  CHECK(viewPng("--view 0,0", "view-over.png") == y);
  std::ofstream(dir / "eight.nprt") << "up = y\n";
  CHECK(viewPng("", "auto.png") == viewPng("--view auto", "auto-given.png"));
  std::ofstream(dir / "eight.nprt") << "view = 30\n";
  const Run badView = runNprt(mesh + "--out " + (dir / "bad.png").string(), true);
  CHECK(badView.status == 1);
  CHECK(badView.out == "nprt: error: " + (dir / "eight.nprt").string() +
                           ":1: expected two angles AZ,EL in degrees (within +-1e6), found '30'\n");
  fs::remove(dir / "eight.nprt");
}

TEST_CASE("View auto: elevation 10 and the azimuth, of every 15 degrees, whose view covers the most pixels", "[cli]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(NPRT_BINARY_DIR) / "auto-view";
  fs::create_directories(dir);
  // A box five times longer along z (the front direction of --up y, azimuth 0) than across: seen
  // end on from azimuths 0 and 180, side on from 90 and 270, where it covers the most.
  {
    std::ofstream off(dir / "bar.off");
    off << "OFF\n8 12 0\n";
    for (int k = 0; k < 8; ++k)
      off << (k & 1 ? 0.2 : -0.2) << ' ' << (k & 2 ? 0.2 : -0.2) << ' ' << (k & 4 ? 1 : -1) << '\n';
    for (const char* f : {"0 2 3 1", "4 5 7 6", "0 1 5 4", "2 6 7 3", "0 4 6 2", "1 3 7 5"}) {
      std::istringstream q(f);
      int a, b, c, d;
      q >> a >> b >> c >> d;
      off << "3 " << a << ' ' << b << ' ' << c << "\n3 " << a << ' ' << c << ' ' << d << '\n';
    }
  }
  const std::string scene = "render --mesh " + (dir / "bar.off").string() + " --style primid --width 96 --height 72 ";
  auto png = [&](const std::string& view, const std::string& name) {
    const fs::path out = dir / name;
    const Run r = runNprt(scene + "--view " + view + " --out " + out.string(), true);
    REQUIRE(r.status == 0);
    return std::pair{fileBytes(out.string()), r.out};
  };
  const auto [chosen, said] = png("auto", "auto.png");
  const bool left = chosen == png("90,10", "90.png").first, right = chosen == png("270,10", "270.png").first;
  CHECK((left || right));
  CHECK(chosen != png("0,10", "0.png").first);
  CHECK_THAT(said, Catch::Matchers::Contains(left ? ", view 90,10 (auto) -> " : ", view 270,10 (auto) -> "));
  // A turntable starts from the view chosen: its first frame is that render.
  REQUIRE(runNprt(scene + "--turntable 2 --out " + (dir / "t.png").string()).status == 0);
  CHECK(fileBytes((dir / "t_0000.png").string()) == chosen);
}

TEST_CASE("An option the style or estimator never reads gives a warning, and the command runs", "[cli]") {
  const std::string out = std::string(NPRT_BINARY_DIR) + "/warned.png";
  const std::string base = "render --mesh eight --width 24 --height 24 --out " + out + " ";
  struct Case {
    const char* args;
    const char* warning; // "" for none
  };
  const Case cases[] = {
      {"--style three-tone --estimator quadric",
       "nprt: warning: --estimator does nothing for the style three-tone (the pencil and curvature styles read it)\n"},
      {"--style curvature --estimator quadric --curvature k1", ""},
      {"--style curvature --seed 3",
       "nprt: warning: --seed does nothing for the style curvature (the pencil style reads it)\n"},
      {"--style pencil --curvature-range 2",
       "nprt: warning: --curvature-range does nothing for the style pencil (the curvature style reads it)\n"},
      {"--style pencil --degree 3", "nprt: warning: --degree does nothing for the estimator quadric\n"},
      {"--style pencil --hatching report --degree 3",
       "nprt: warning: --degree does nothing for the estimator taubin1995\n"},
      {"--style pencil --hatching report --rings 3",
       "nprt: warning: --rings does nothing for the estimator taubin1995\n"},
      {"--style pencil --rings 3", ""},
      {"--style pencil --estimator cgal-jet --degree 3", ""},
      {"--style pencil --estimator quadric --rings 3", ""},
      {"--style flat --line-width 3",
       "nprt: warning: --line-width does nothing without lines (--lines auto: none for the style flat)\n"},
      {"--style three-tone --lines silhouette --crease-angle 20",
       "nprt: warning: --crease-angle does nothing without crease lines (--lines silhouette)\n"},
      {"--pose 0,0,3,270,0,0 --view 10,10",
       "nprt: warning: --view does nothing with --pose (the pose places the camera)\n"},
      {"--style three-tone --hatching report",
       "nprt: warning: --hatching does nothing for the style three-tone (the pencil style reads it)\n"},
      {"--style pencil --hatching report --tam-size 128",
       "nprt: warning: --tam-size does nothing for the style pencil (the pencil style's tam hatching reads it)\n"},
      {"--style pencil --directions smooth --tam-size 128 --line-width-scale 3.66", ""},
      {"--style pencil --hatching report --pencil 6H",
       "nprt: warning: --pencil does nothing for the style pencil (the pencil style's tam hatching reads it)\n"},
      {"--style three-tone --paper 6,0.8",
       "nprt: warning: --paper does nothing for the style three-tone (the pencil style reads it)\n"},
      {"--style pencil --pencil 8B --paper 6,0.8 --tam-size 64", ""},
  };
  for (const Case& c : cases) {
    INFO(c.args);
    const Run r = runNprt(base + c.args + " 2>&1 >/dev/null | grep -v '^nprt: rendered'", false);
    CHECK(r.out == c.warning);
    CHECK(runNprt(base + c.args).status == 0);
  }
}

TEST_CASE("nprt render --style curvature draws its colour bar in the right margin only (--no-legend: none)", "[cli]") {
  const std::string dir = std::string(NPRT_BINARY_DIR) + "/";
  const std::string base = "render --mesh bunny --style curvature --width 320 --height 240 --out " + dir;
  REQUIRE(runNprt(base + "legend.png").status == 0);
  REQUIRE(runNprt(base + "nolegend.png --no-legend").status == 0);
  const auto a = rgbaOf(dir + "legend.png"), b = rgbaOf(dir + "nolegend.png");
  const int w = 320, h = 240;
  REQUIRE(a.size() == static_cast<std::size_t>(w) * h);
  auto px = [&](const std::vector<std::array<std::uint8_t, 4>>& img, int x, int y) {
    return img[static_cast<std::size_t>(y) * w + x].data();
  };
  // The left three quarters are the render itself.
  for (int y = 0; y < h; ++y) CHECK(std::memcmp(px(a, 0, y), px(b, 0, y), 4 * w * 3 / 4) == 0);
  // The columns the legend changes most are the bar's and its frame's sides: the middle one is
  // the bar's, red at the top, grey in the middle, blue below.
  std::vector<int> changed(w, 0);
  for (int x = w * 3 / 4; x < w; ++x)
    for (int y = 0; y < h; ++y) changed[x] += std::memcmp(px(a, x, y), px(b, x, y), 4) != 0;
  const int most = *std::max_element(changed.begin(), changed.end());
  REQUIRE(most > h / 3);
  std::vector<int> columns;
  for (int x = 0; x < w; ++x)
    if (changed[x] == most) columns.push_back(x);
  REQUIRE(columns.size() >= 3);
  const int bar = columns[columns.size() / 2];
  // Inside the bar's black frame (the title above it is text in the same column).
  auto black = [&](int y) { return px(a, bar, y)[0] == 0 && px(a, bar, y)[1] == 0 && px(a, bar, y)[2] == 0; };
  int top = h / 2, bottom = h / 2;
  while (top > 0 && !black(top - 1)) --top;
  while (bottom < h - 1 && !black(bottom + 1)) ++bottom;
  REQUIRE(bottom - top > h / 3);
  auto close = [&](int y, int r, int g, int bl) {
    const unsigned char* p = px(a, bar, y);
    INFO("y " << y << ": " << int(p[0]) << "," << int(p[1]) << "," << int(p[2]));
    return std::abs(p[0] - r) <= 8 && std::abs(p[1] - g) <= 8 && std::abs(p[2] - bl) <= 8;
  };
  CHECK(close(top, 180, 4, 38));
  CHECK(close((top + bottom) / 2, 221, 221, 221));
  CHECK(close(bottom, 59, 76, 192));
}

TEST_CASE("nprt render --style curvature: an image too small for the legend has none, and never aborts", "[cli]") {
  // At 96 x 72 the legend's 9-pixel labels took half the width and its title ran off the top
  // (OpenImageIO's render_text aborted on it): such an image is the render alone, the same pixels
  // as with --no-legend.
  const std::string dir = std::string(NPRT_BINARY_DIR) + "/";
  int k = 0;
  for (const char* size :
       {"--width 96 --height 72", "--width 64 --height 40", "--width 120 --height 30", "--width 400 --height 60"}) {
    INFO(size);
    // A name per size: OpenImageIO's image cache would hand back the last size's pixels.
    const std::string name = "small-legend-" + std::to_string(++k);
    const std::string base = std::string("render --mesh fandisk --style curvature ") + size + " --out " + dir + name;
    REQUIRE(runNprt(base + ".png").status == 0);
    REQUIRE(runNprt(base + "-none.png --no-legend").status == 0);
    CHECK(rgbaOf(dir + name + ".png") == rgbaOf(dir + name + "-none.png"));
  }
}

TEST_CASE("nprt batch names bad lines by number and runs the good jobs once and a rerun skips them", "[cli]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(NPRT_BINARY_DIR) / "batch";
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream m(dir / "jobs.jsonl");
    m << R"({"id": "a", "args": ["render", "--mesh", "eight", "--width", "24", "--height", "16", "--out", "sub/a.png"]})"
      << "\n[1, 2]\n\n"
      << R"({"id": "b", "args": ["batch", "--manifest", "x"]})"
      << "\n"
      << R"({"id": "c", "args": ["info", "--mesh", "eight", "--json"]})"
      << "\n"
      << R"({"id": "d", "args": ["render", "--mesh", "eight", "--width", "0", "--out", "d.png"]})"
      << "\n";
  }
  const std::string cmd = "batch --manifest " + (dir / "jobs.jsonl").string() + " --out " + (dir / "out").string();
  const Run r = runNprt(cmd, true);
  CHECK(r.status == 1);
  CHECK(r.out.find("jobs.jsonl:2: expected a JSON object with \"id\"") != std::string::npos);
  CHECK(r.out.find("jobs.jsonl:4: expected a subcommand other than batch") != std::string::npos);
  CHECK(r.out.find("3 jobs: 2 done, 0 skipped (done before), 1 failed; 2 bad lines") != std::string::npos);
  CHECK(fs::file_size(dir / "out" / "sub" / "a.png") > 0);
  CHECK(!fs::exists(dir / "out" / "d.png"));
  for (const auto& e : fs::directory_iterator(dir / "out")) // the staging folder is gone
    CHECK(e.path().filename().string().rfind(".nprt-staging-", 0) == std::string::npos);
  std::ifstream status(dir / "out" / "status.jsonl");
  std::vector<nlohmann::json> lines;
  for (std::string l; std::getline(status, l);) lines.push_back(nlohmann::json::parse(l));
  REQUIRE(lines.size() == 3);
  CHECK(lines[0]["id"] == "a");
  CHECK(lines[0]["outputs"] == nlohmann::json::array({"sub/a.png"}));
  CHECK(lines[1]["result"]["faces"].get<int>() > 0); // info --json's stdout, parsed
  CHECK(lines[2]["status"] == "failed");
  CHECK(lines[2]["exit"] == 2);
  CHECK(lines[2]["error"].get<std::string>().find("--width") != std::string::npos);
  const Run again = runNprt(cmd, true);
  CHECK(again.out.find("3 jobs: 0 done, 2 skipped (done before), 1 failed") != std::string::npos);
}

TEST_CASE("nprt lines writes an SVG of chained paths, a group per type, and prints its figures", "[cli][lines]") {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "nprt-test-lines";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string svg = (dir / "bunny.svg").string();
  const Run r = runNprt("lines --mesh bunny --view 30,20 --lines contour,suggestive,ridge,valley,boundary --hidden "
                        "dashed --width 400 --height 300 --out " +
                        svg);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["paths"].get<int>() > 0);
  CHECK(j["hidden_paths"].get<int>() > 0);
  CHECK(j["chains"].get<int>() >= j["closed_chains"].get<int>());
  std::ifstream f(svg);
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  CHECK(text.rfind("<?xml", 0) == 0);
  CHECK(text.find("</svg>") != std::string::npos);
  CHECK(text.find("width=\"400\" height=\"300\"") != std::string::npos);
  // Every type the figures name has its group, and the number of <path> elements is the figures' sum.
  std::size_t paths = 0;
  for (std::size_t at = text.find("<path "); at != std::string::npos; at = text.find("<path ", at + 1)) ++paths;
  CHECK(paths == j["paths"].get<std::size_t>() + j["hidden_paths"].get<std::size_t>());
  for (const auto& [type, figures] : j["types"].items()) {
    INFO(type);
    CHECK(text.find("<g id=\"" + type + "\"") != std::string::npos);
  }
  CHECK(text.find("<g id=\"hidden-") != std::string::npos);
  CHECK(text.find("stroke-dasharray") != std::string::npos);
  // Widths by curvature: every path gets its own stroke-width, within 0.5..2 x the line width (2).
  const std::string wide = (dir / "wide.svg").string();
  REQUIRE(runNprt("lines --mesh bunny --view 30,20 --lines contour,ridge --line-style curvature --width 400 --height "
                  "300 --out " +
                  wide)
              .status == 0);
  std::ifstream g(wide);
  const std::string w((std::istreambuf_iterator<char>(g)), std::istreambuf_iterator<char>());
  std::set<double> widths;
  std::size_t withWidth = 0;
  for (std::size_t at = w.find("<path d="); at != std::string::npos; at = w.find("<path d=", at + 1)) {
    const std::size_t sw = w.find("stroke-width=\"", at), end = w.find("/>", at);
    REQUIRE(sw < end);
    const double x = std::stod(w.substr(sw + 14));
    CHECK(x >= 1.0 - 1e-9);
    CHECK(x <= 4.0 + 1e-9);
    widths.insert(x);
    ++withWidth;
  }
  CHECK(withWidth > 10);
  CHECK(widths.size() > 5);
  // Out-of-range thresholds and values are refused (exit 2), and a drawing needs lines.
  const std::string before = fileBytes(svg);
  for (const char* bad : {"--suggestive-threshold -1", "--ridge-threshold nan", "--hidden maybe", "--fill gooch",
                          "--lines none", "--smooth 99", "--fill flat --format pdf"}) {
    INFO(bad);
    CHECK(runNprt(std::string("lines --mesh eight ") + bad + " --out " + svg, true).status == 2);
  }
  CHECK(fileBytes(svg) == before); // a refused drawing leaves what was there
  std::filesystem::remove_all(dir);
}

TEST_CASE("nprt tam writes every tone at every level, a montage and the tones' means, bad sizes exit 2", "[cli][tam]") {
  const std::string dir = std::string(NPRT_BINARY_DIR) + "/tam-out";
  std::filesystem::remove_all(dir);
  const Run r = runNprt("tam --tam-size 64 --seed 3 --out " + dir);
  REQUIRE(r.status == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["size"] == 64);
  REQUIRE(j["tones"].size() == 7);
  const int levels = j["drawn_levels"];
  for (int t = 0; t < 7; ++t)
    for (int l = 0; l < levels; ++l) {
      const std::string png = dir + "/tone" + std::to_string(t) + "_level" + std::to_string(l) + ".png";
      INFO(png);
      auto in = OIIO::ImageInput::open(png);
      REQUIRE(in);
      CHECK(in->spec().width == 64 >> l);
      // The PNG is the tone's image: its mean is the mean the JSON gives (to a grey level).
      std::vector<std::uint8_t> px(static_cast<std::size_t>(in->spec().width) * in->spec().height *
                                   in->spec().nchannels);
      REQUIRE(in->read_image(0, 0, 0, -1, OIIO::TypeDesc::UINT8, px.data()));
      double sum = 0;
      for (std::size_t i = 0; i < px.size(); i += static_cast<std::size_t>(in->spec().nchannels)) sum += px[i];
      const double mean = sum / (static_cast<double>(px.size()) / in->spec().nchannels) / 255.0;
      CHECK(mean == Approx(j["tones"][t]["mean_per_level"][l].get<double>()).margin(1.0 / 255));
    }
  CHECK(std::filesystem::exists(dir + "/tam.png"));
  CHECK(std::filesystem::exists(dir + "/tam.json"));
  CHECK(runNprt("tam --tam-size 100 --out " + dir).status == 2);
  // The graphite's options: named in the JSON; bad grades and papers exit 2 with what was expected.
  const Run soft = runNprt("tam --tam-size 64 --pencil 6B --paper 8,0.9 --out " + dir);
  REQUIRE(soft.status == 0);
  CHECK(nlohmann::json::parse(soft.out)["pencil"] == "6B");
  for (const char* bad : {"--pencil 9B", "--pencil hb", "--paper 4", "--paper 0.5,0.5", "--paper 4,2", "--paper x,1"}) {
    INFO(bad);
    const Run r = runNprt("tam --tam-size 64 --out " + dir + " " + bad + " 2>&1", true);
    CHECK(r.status == 2);
    CHECK(r.out.find("expected") != std::string::npos);
    CHECK(runNprt("render --mesh eight --style pencil " + std::string(bad) + " --out " + dir + "/x.png").status == 2);
  }
  CHECK(runNprt("render --mesh eight --style pencil --hatching paper --out " + dir + "/x.png").status == 2);
  CHECK(runNprt("render --mesh eight --style pencil --directions curly --out " + dir + "/x.png").status == 2);
}

namespace {
/// A PNG's (or GIF's) pixels as RGB, OpenImageIO's decoding.
std::vector<std::uint8_t> rgbOf(const std::string& file) {
  OIIO::ImageBuf img(file);
  REQUIRE(img.read(0, 0, true, OIIO::TypeDesc::UINT8));
  const int w = img.spec().width, h = img.spec().height;
  std::vector<std::uint8_t> px(static_cast<std::size_t>(w) * h * 3);
  img.get_pixels(OIIO::ROI(0, w, 0, h, 0, 1, 0, 3), OIIO::TypeDesc::UINT8, px.data());
  return px;
}
} // namespace

TEST_CASE("nprt render --views and --turntable: frame k is the single render of view k, byte for byte",
          "[cli][sweep]") {
  const std::string dir = std::string(NPRT_BINARY_DIR) + "/sweep-out/";
  std::filesystem::remove_all(dir);
  // Pencil with view-dependent lines (silhouettes change with the view) and Embree visibility.
  const std::string scene = "render --mesh horse --style pencil --lines silhouette,crease --line-visibility embree "
                            "--width 160 --height 120 ";
  REQUIRE(runNprt(scene + "--views 10:100:45,20 --out " + dir + "v.png").status == 0);
  const char* views[] = {"10,20", "55,20", "100,20"};
  for (int k = 0; k < 2; ++k) {
    INFO(views[k]);
    REQUIRE(runNprt(scene + "--view " + views[k] + " --out " + dir + "one.png").status == 0);
    CHECK(fileBytes(dir + "v_000" + std::to_string(k) + ".png") == fileBytes(dir + "one.png"));
  }
  CHECK_FALSE(std::filesystem::exists(dir + "v_0002.png")); // AZ1 is not a view
  // --turntable 4 from --view 30,5: azimuths 30, 120, 210, 300.
  REQUIRE(runNprt("render --mesh bunny --style curvature --width 96 --height 96 --view 30,5 --turntable 4 --out " +
                  dir + "t.png")
              .status == 0);
  REQUIRE(runNprt("render --mesh bunny --style curvature --width 96 --height 96 --view 210,5 --out " + dir + "one.png")
              .status == 0);
  CHECK(fileBytes(dir + "t_0002.png") == fileBytes(dir + "one.png"));
  CHECK(std::filesystem::exists(dir + "t_0003.png"));
  CHECK_FALSE(std::filesystem::exists(dir + "t_0004.png"));
  // Malformed sweeps are usage errors, before anything is read or written.
  for (const char* bad : {"--views 90:0:10", "--views 0:90:0", "--views 0:90", "--views 0:90:10,95", "--views a:b:c",
                          "--views 0:1e9:1e-3", "--turntable 0", "--turntable 100001", "--turntable 4 --views 0:90:10",
                          "--animation a.gif", "--turntable 4 --debug-pixel 1,1", "--turntable 4 --fps 0"}) {
    INFO(bad);
    CHECK(runNprt(std::string("render --mesh eight --width 32 --height 32 ") + bad + " --out " + dir + "bad.png")
              .status == 2);
  }
  CHECK_FALSE(std::filesystem::exists(dir + "bad_0000.png"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("nprt render --animation: ffmpeg's GIF holds every frame's pixels, MP4 every frame, no ffmpeg: one error",
          "[cli][sweep]") {
  const std::string dir = std::string(NPRT_BINARY_DIR) + "/animation-out/";
  std::filesystem::remove_all(dir);
  const std::string scene = "render --mesh camel --style three-tone --width 81 --height 61 --turntable 5 ";
  REQUIRE(runNprt(scene + "--animation " + dir + "a.gif --out " + dir + "f.png").status == 0);
  REQUIRE(runNprt(scene + "--animation " + dir + "a.mp4 --fps 10 --out " + dir + "g.png").status == 0);
  // Three-tone has fewer than 256 colours: the GIF's palette (made from every frame) holds them
  // exactly, so each of its frames is its PNG (frames extracted by ffmpeg).
  const std::string ffmpeg = "ffmpeg -nostdin -loglevel error -y -i ";
  REQUIRE(std::system((ffmpeg + dir + "a.gif " + dir + "gif_%d.png").c_str()) == 0);
  for (int k = 0; k < 5; ++k) {
    INFO("frame " << k);
    CHECK(rgbOf(dir + "gif_" + std::to_string(k + 1) + ".png") == rgbOf(dir + "f_000" + std::to_string(k) + ".png"));
  }
  CHECK_FALSE(std::filesystem::exists(dir + "gif_6.png"));
  REQUIRE(std::system((ffmpeg + dir + "a.mp4 " + dir + "mp4_%d.png").c_str()) == 0);
  CHECK(std::filesystem::exists(dir + "mp4_5.png"));
  CHECK_FALSE(std::filesystem::exists(dir + "mp4_6.png"));
  // Without ffmpeg on PATH: exit 1 naming it, before any frame is written.
  const std::string cmd = "PATH=/nonexistent " + std::string(NPRT_BINARY_DIR) + "/bin/nprt render --mesh eight " +
                          "--turntable 3 --animation " + dir + "x.gif --out " + dir + "x.png 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  std::string out;
  std::array<char, 4096> buf{};
  for (std::size_t n; (n = fread(buf.data(), 1, buf.size(), p)) > 0;) out.append(buf.data(), n);
  const int st = pclose(p);
  CHECK(WEXITSTATUS(st) == 1);
  CHECK(out.find("needs ffmpeg on PATH") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir + "x_0000.png"));
  CHECK_FALSE(std::filesystem::exists(dir + "x.gif"));
  std::filesystem::remove_all(dir);
}

namespace {
/// Pixels where two primitive-id renders (RGB, w x h) differ, and whether each such pixel lies on
/// an edge: both of its ids appear among its 3x3 neighbours in the other image (a pixel centre
/// that an edge of two triangles passes within a rounding of, which either may take).
struct IdDifference {
  std::size_t differing = 0, offEdge = 0;
};
IdDifference idDifference(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b, int w, int h) {
  auto id = [&](const std::vector<std::uint8_t>& im, int x, int y) {
    const std::size_t i = 3 * (static_cast<std::size_t>(y) * w + x);
    return (im[i] << 16) | (im[i + 1] << 8) | im[i + 2];
  };
  auto near = [&](const std::vector<std::uint8_t>& im, int x, int y, int v) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (x + dx >= 0 && x + dx < w && y + dy >= 0 && y + dy < h && id(im, x + dx, y + dy) == v) return true;
    return false;
  };
  IdDifference d;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (id(a, x, y) != id(b, x, y)) {
        ++d.differing;
        d.offEdge += !(near(a, x, y, id(b, x, y)) && near(b, x, y, id(a, x, y)));
      }
  return d;
}
} // namespace

TEST_CASE("Orientation: --up -y is --up y upside down, --rotate composes with --up, the sidecar says both", "[cli]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(NPRT_BINARY_DIR) / "orientation";
  fs::create_directories(dir);
  const int w = 160, h = 120;
  const std::string scene = "render --mesh fandisk --style primid --width 160 --height 120 --view 0,0 ";
  auto ids = [&](const std::string& extra, const std::string& name) {
    REQUIRE(runNprt(scene + extra + " --out " + (dir / name).string()).status == 0);
    return rgbOf((dir / name).string());
  };
  const std::vector<std::uint8_t> up = ids("--up y", "y.png");
  // From the front (view 0,0) a negative axis's frame is the positive one's turned half a turn
  // about the view direction: the image turned upside down, pixel (x, y) at (w-1-x, h-1-y).
  std::vector<std::uint8_t> down = ids("--up -y", "-y.png"), turned(down.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        turned[3 * (static_cast<std::size_t>(y) * w + x) + c] =
            down[3 * (static_cast<std::size_t>(h - 1 - y) * w + (w - 1 - x)) + c];
  const IdDifference flip = idDifference(up, turned, w, h);
  CHECK(flip.offEdge == 0);
  CHECK(flip.differing < 20); // of some 2,300 covered pixels: the edges' ties, not the shape
  CHECK(up != down);
  // 90 degrees about x takes the fandisk's y (up) to z and its z (front) to -y: with --up z (front
  // -y) it is the same view, up to the rotation's float rounding.
  const IdDifference rot = idDifference(up, ids("--rotate 90,0,0 --up z", "rot.png"), w, h);
  CHECK(rot.offEdge == 0);
  CHECK(rot.differing < 20);
  CHECK(fileBytes((dir / "y.png").string()) ==
        (ids("--up y --rotate 0,0,0", "zero.png"), fileBytes((dir / "zero.png").string())));
  // The sidecar says either, the command line overrides it.
  fs::copy_file(nprt::test::sharedMeshes() / "fandisk.off", dir / "fandisk.off", fs::copy_options::overwrite_existing);
  const std::string local =
      "render --mesh " + (dir / "fandisk.off").string() + " --style primid --width 160 --height 120 --view 0,0 ";
  std::ofstream(dir / "fandisk.nprt") << "up = -y\nrotate = 0, 0, 0 # none\n";
  REQUIRE(runNprt(local + "--out " + (dir / "side.png").string()).status == 0);
  CHECK(rgbOf((dir / "side.png").string()) == down);
  std::ofstream(dir / "fandisk.nprt") << "rotate = 90,0,0\nup = +z\n";
  REQUIRE(runNprt(local + "--out " + (dir / "side-rot.png").string()).status == 0);
  CHECK(fileBytes((dir / "side-rot.png").string()) == fileBytes((dir / "rot.png").string()));
  REQUIRE(runNprt(local + "--rotate 0,0,0 --up y --out " + (dir / "side-over.png").string()).status == 0);
  CHECK(rgbOf((dir / "side-over.png").string()) == up);
  for (const auto& [text, message] :
       {std::pair{"up = y\nrotate = 90,0\n",
                  ":2: expected three angles RX,RY,RZ in degrees (within +-1e6), found '90,0'"},
        {"rotate = 1e9,0,0\n", ":1: expected three angles RX,RY,RZ in degrees (within +-1e6), found '1e9,0,0'"},
        {"up = --y\n", ":1: expected the up axis x, y, z, -x, -y or -z, found '--y'"}}) {
    std::ofstream(dir / "fandisk.nprt") << text;
    const Run bad = runNprt(local + "--out " + (dir / "bad.png").string(), true);
    CHECK(bad.status == 1);
    CHECK_THAT(bad.out, Catch::Matchers::Contains((dir / "fandisk.nprt").string() + message));
  }
  fs::remove(dir / "fandisk.nprt");
  for (const char* bad : {"--up w", "--up --y", "--rotate 1,2", "--rotate a,b,c", "--rotate 1,2,nan"})
    CHECK(runNprt(scene + bad + " --out " + (dir / "x.png").string()).status == 2);
}

TEST_CASE("Background: none leaves the PNG transparent where nothing is drawn, #RRGGBB fills it", "[cli]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(NPRT_BINARY_DIR) / "background";
  fs::create_directories(dir);
  auto rgba = [&](const std::string& extra, const std::string& name) {
    const fs::path out = dir / name;
    REQUIRE(
        runNprt("render --mesh camel --style three-tone --width 120 --height 90 " + extra + " --out " + out.string())
            .status == 0);
    // An image opaque everywhere is written as RGB (imageio's writeImage), one with alpha as RGBA.
    int channels = 0;
    const auto px = rgbaOf(out.string(), &channels);
    CHECK(channels == (extra == "--background none" ? 4 : 3));
    return px;
  };
  const auto paper = rgba("", "paper.png"), none = rgba("--background none", "none.png"),
             blue = rgba("--background '#3366cc'", "blue.png");
  std::size_t drawn = 0, empty = 0;
  for (std::size_t i = 0; i < paper.size(); ++i) {
    if (none[i][3] == 255) { // drawn: the same pixel on every background (no blending here)
      ++drawn;
      CHECK(paper[i] == none[i]);
      CHECK(blue[i] == none[i]);
    } else {
      ++empty;
      CHECK(none[i] == std::array<std::uint8_t, 4>{0, 0, 0, 0});
      CHECK(paper[i] == std::array<std::uint8_t, 4>{255, 255, 255, 255});
      CHECK(blue[i] == std::array<std::uint8_t, 4>{0x33, 0x66, 0xcc, 255});
    }
  }
  CHECK(drawn > 500);
  CHECK(empty > 5000);
  for (const char* bad : {"red", "#12345", "#1234567", "#gg0000", "3366cc"})
    CHECK(runNprt(std::string("render --mesh camel --background '") + bad + "' --out " + (dir / "x.png").string())
              .status == 2);
}

// The GL backend's half of this is test_gl's (label gl: llvmpipe leaks under LeakSanitizer).
TEST_CASE("Supersample: a W x H image, 1 is no supersampling, bad values exit 2", "[cli]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(NPRT_BINARY_DIR) / "supersample";
  fs::create_directories(dir);
  const std::string scene = "render --mesh camel --style three-tone --width 120 --height 90 ";
  {
    const fs::path out = dir / "cpu.png";
    const Run r = runNprt(scene + "--supersample 3 --backend cpu --out " + out.string(), true);
    REQUIRE(r.status == 0);
    CHECK(r.out.find("120x90 (3x3 samples a pixel)") != std::string::npos);
    OIIO::ImageBuf img(out.string());
    REQUIRE(img.read(0, 0, true, OIIO::TypeDesc::UINT8));
    CHECK(std::pair{img.spec().width, img.spec().height} == std::pair{120, 90});
    // Edges are blended: more distinct colours than three tones, lines and paper.
    const auto px = rgbaOf(out.string());
    CHECK(std::set<std::array<std::uint8_t, 4>>(px.begin(), px.end()).size() > 20);
  }
  REQUIRE(runNprt(scene + "--out " + (dir / "one.png").string()).status == 0);
  REQUIRE(runNprt(scene + "--supersample 1 --out " + (dir / "one-given.png").string()).status == 0);
  CHECK(fileBytes((dir / "one.png").string()) == fileBytes((dir / "one-given.png").string()));
  for (const char* bad : {"--supersample 5", "--supersample 0", "--supersample x", "--supersample 4 --width 2049",
                          "--supersample 4 --line-width 64", "--supersample 2 --debug-pixel 10,10"}) {
    INFO(bad);
    CHECK(runNprt(scene + bad + " --out " + (dir / "x.png").string()).status == 2);
  }
  CHECK(runNprt("view --mesh camel --supersample 2").status == 2);
}

TEST_CASE("Samples: --samples 4 renders a W x H image with blended edges, other counts exit 2", "[cli]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(NPRT_BINARY_DIR) / "samples";
  fs::create_directories(dir);
  const std::string scene = "render --mesh camel --style three-tone --width 120 --height 90 ";
  const fs::path out = dir / "msaa.png";
  const Run r = runNprt(scene + "--samples 4 --out " + out.string(), true);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("120x90, 4x multisampled") != std::string::npos);
  const auto px = rgbaOf(out.string());
  CHECK(px.size() == std::size_t{120} * 90);
  CHECK(std::set<std::array<std::uint8_t, 4>>(px.begin(), px.end()).size() > 20); // edges blended
  REQUIRE(runNprt(scene + "--out " + (dir / "one.png").string()).status == 0);
  REQUIRE(runNprt(scene + "--samples 1 --out " + (dir / "one-given.png").string()).status == 0);
  CHECK(fileBytes((dir / "one.png").string()) == fileBytes((dir / "one-given.png").string()));
  for (const char* bad :
       {"--samples 2", "--samples 8", "--samples 0", "--samples x", "--samples 4 --debug-pixel 10,10"}) {
    INFO(bad);
    CHECK(runNprt(scene + bad + " --out " + (dir / "x.png").string()).status == 2);
  }
  CHECK(runNprt("view --mesh camel --samples 2").status == 2); // the viewer takes 1 and 4 (tests/viewer_x11.py)
}

TEST_CASE("bin/nprt starts libexec/nprt with the same arguments, through a symlink too, and alone says why", "[cli]") {
  namespace fs = std::filesystem;
  const fs::path bin = fs::path(NPRT_BINARY_DIR) / "bin" / "nprt";
  const fs::path dir = fs::path(NPRT_BINARY_DIR) / "launcher";
  fs::remove_all(dir);
  fs::create_directories(dir / "elsewhere");
  fs::create_directories(dir / "alone");
  auto run = [](const std::string& cmd) {
    FILE* p = popen((cmd + " 2>&1").c_str(), "r");
    REQUIRE(p != nullptr);
    std::string out;
    std::array<char, 4096> buf{};
    for (std::size_t n = 0; (n = fread(buf.data(), 1, buf.size(), p)) > 0;) out.append(buf.data(), n);
    const int st = pclose(p);
    return Run{WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
  };
  const Run direct = run((fs::path(NPRT_BINARY_DIR) / "libexec" / "nprt").string() + " --version");
  REQUIRE(direct.status == 0);
  CHECK(run(bin.string() + " --version").out == direct.out);
  fs::create_symlink(bin, dir / "elsewhere" / "nprt");
  CHECK(run((dir / "elsewhere" / "nprt").string() + " --version").out == direct.out);
  const Run usage = run((dir / "elsewhere" / "nprt").string() + " render --width 3");
  CHECK(usage.status == 2); // the program's own exit status and message, arguments passed as given
  CHECK(usage.out.find("nprt: error:") != std::string::npos);
  fs::copy_file(bin, dir / "alone" / "nprt"); // no libexec/ beside its folder
  const Run alone = run((dir / "alone" / "nprt").string() + " --version");
  CHECK(alone.status == 127);
  CHECK(alone.out == "nprt: error: cannot start " + (dir / "alone" / ".." / "libexec" / "nprt").string() +
                         ": No such file or directory\n");
}
