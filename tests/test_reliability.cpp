// Reliability: inputs found by fuzzing and by reading the readers as an attacker would. Each case
// here failed before its fix (a heap read out of bounds under ASan, undefined behaviour under
// UBSan, an unbounded loop, or a wrong answer) and must now give one clear error, fast.

#include "nprt/core/error.hpp"
#include "nprt/core/suggest.hpp"
#include "nprt/preprocess/mesh_io.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

using namespace nprt::preprocess;
using Catch::Matchers::Contains;

namespace {
std::string errorOf(const std::string& text, const char* ext) {
  try {
    (void)readMeshFromMemory(text, "test." + std::string(ext), ext);
  } catch (const nprt::FileError& e) {
    return e.what();
  }
  return "(no error)";
}

const std::string kPlyTriangle = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                 "element face 1\nproperty list uchar int vertex_indices\n";
const std::string kPlyTriangleData = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
} // namespace

TEST_CASE("PLY: a second 'vertex' element is refused (it reused the first one's x/y/z positions)",
          "[reliability][io]") {
  // The second vertex element has no x, y, z: its values were indexed by the first element's
  // property positions, a heap read past the end (ASan) and garbage coordinates (Release).
  const std::string text = "ply\nformat ascii 1.0\n" + kPlyTriangle +
                           "element vertex 1\nproperty uchar red\nend_header\n" + kPlyTriangleData + "7\n";
  CHECK_THAT(errorOf(text, "ply"), Contains("test.ply:9: expected one 'vertex' element, found a second"));
  const std::string binary = "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty uchar red\n" +
                             kPlyTriangle + "end_header\n" + std::string(64, '\0');
  CHECK_THAT(errorOf(binary, "ply"), Contains("test.ply:5: expected one 'vertex' element, found a second"));
}

TEST_CASE("PLY: a property named twice in one element is refused", "[reliability][io]") {
  const std::string text = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float x\n"
                           "property float y\nproperty float z\nelement face 1\n"
                           "property list uchar int vertex_indices\nend_header\n";
  CHECK_THAT(errorOf(text, "ply"), Contains("test.ply:5: expected one property 'x' in element 'vertex'"));
}

TEST_CASE("PLY: an element with no properties and a huge count ends at once", "[reliability][io]") {
  // Read as binary it took no bytes per element, so 2^62 iterations of an empty loop (a core busy
  // for as long as one waited).
  const std::string text = "ply\nformat binary_little_endian 1.0\nelement junk 4611686018427387904\n" + kPlyTriangle +
                           "end_header\n" + std::string(64, '\0');
  const auto t0 = std::chrono::steady_clock::now();
  CHECK_THAT(errorOf(text, "ply"), Contains("test.ply:3: expected at least one property in element 'junk'"));
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5)); // a hang guard, not a timing
}

TEST_CASE("PLY: a comment holding 'end_header' does not end the header", "[reliability][io]") {
  const std::string text = "ply\nformat ascii 1.0\ncomment written before end_header by a tool\n" + kPlyTriangle +
                           "end_header\n" + kPlyTriangleData;
  const Mesh m = readMeshFromMemory(text, "test.ply", "ply");
  CHECK(m.positions.size() == 3);
  CHECK(m.triangles.size() == 1);
  // "end_header" must be the whole line: a longer first token is not the end.
  CHECK_THAT(errorOf("ply\nformat ascii 1.0\nend_headerx\n", "ply"),
             Contains("test.ply:3: expected comment, format, element, property or end_header, found 'end_headerx'"));
}

TEST_CASE("PLY: counts and list lengths beyond any integer give an error, not a float-to-int overflow",
          "[reliability][io]") {
  // A list count of 1e300 is a finite integer-valued double; casting it to int64 was undefined.
  const std::string ascii = "ply\nformat ascii 1.0\n" + kPlyTriangle + "end_header\n0 0 0\n1 0 0\n0 1 0\n1e300 0 1 2\n";
  CHECK_THAT(errorOf(ascii, "ply"), Contains("test.ply:13: expected a list count in [0, 4294967295], found '1e300'"));
  // Element counts whose byte need overflows int64 (9e18 x 3 properties x 4 bytes).
  const std::string huge = "ply\nformat binary_little_endian 1.0\nelement vertex 9000000000000000000\n"
                           "property float x\nproperty float y\nproperty float z\n"
                           "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  CHECK_THAT(errorOf(huge, "ply"), Contains("element counts need at least 1.08e+20 bytes of data, the file has 0"));
  // An integer-valued index far outside any integer type.
  const std::string hugeIndex =
      "ply\nformat ascii 1.0\n" + kPlyTriangle + "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1e30\n";
  CHECK_THAT(errorOf(hugeIndex, "ply"), Contains("test.ply:13: expected an integer vertex index"));
}

TEST_CASE("OFF: counts near INT64_MAX are refused without signed overflow", "[reliability][io]") {
  // nv + nf overflowed int64 in the header check (UBSan: signed-integer-overflow).
  CHECK_THAT(errorOf("OFF\n9223372036854775807 9223372036854775807 0\n0 0 0\n", "off"),
             Contains("test.off:2: the header claims 9223372036854775807 vertices and 9223372036854775807 faces"));
}

TEST_CASE("Subnormal coordinates are refused with their file and line", "[reliability][io]") {
  // 1e-42 is a float subnormal: every curvature came out -inf and marked valid, renders blank.
  CHECK_THAT(errorOf("OFF\n3 1 0\n0 0 0\n1e-42 0 0\n0 1e-42 0\n3 0 1 2\n", "off"),
             Contains("test.off:4: expected vertex coordinates that are zero or normal single-precision numbers"));
  CHECK_THAT(errorOf("v 0 0 0\nv 0 0 -1e-40\nv 1 1 1\nf 1 2 3\n", "obj"), Contains("test.obj:2: expected vertex"));
  // The smallest normal float is accepted.
  CHECK_NOTHROW(readMeshFromMemory("OFF\n3 1 0\n0 0 0\n1.1754944e-38 0 0\n0 1 0\n3 0 1 2\n", "t.off", "off"));
}

// ---- Outputs: written to the end or not at all ------------------------------------------------

namespace {
struct Shell {
  int status;
  std::string out; ///< stdout and stderr
};

/// Runs a bash command line; `nprt` in it is the built binary.
Shell shell(const std::string& line) {
  const std::string nprt = std::string(NPRT_BINARY_DIR) + "/bin/nprt";
  std::string cmd = line;
  for (std::size_t at = cmd.find("nprt "); at != std::string::npos; at = cmd.find("nprt ", at + nprt.size()))
    cmd.replace(at, 4, nprt);
  const std::string full = "bash -c '" + cmd + "' 2>&1";
  Shell r{0, {}};
  FILE* p = popen(full.c_str(), "r");
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) r.out.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return r;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

std::vector<std::string> leftovers(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp") != std::string::npos) names.push_back(e.path().filename());
  return names;
}

std::filesystem::path scratch(const char* name) {
  const auto d = std::filesystem::path(NPRT_BINARY_DIR) / "reliability" / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}
} // namespace

TEST_CASE("A full disk (a 64 KiB file-size limit) loses nothing: error, exit 1, the old file intact, no temporary",
          "[reliability][output]") {
  const auto dir = scratch("full");
  // The good files first, then the same commands again with writes failing past 64 KiB (EFBIG,
  // SIGXFSZ ignored as a full disk's ENOSPC would be: a failed write, not a signal).
  const std::string render =
      "nprt render --mesh camel --style pencil --width 1920 --height 1080 --out " + (dir / "big.png").string();
  const std::string csv = "nprt curvature --mesh camel --out " + (dir / "k.csv").string();
  REQUIRE(shell(render).status == 0);
  REQUIRE(shell(csv).status == 0);
  const std::string png = slurp(dir / "big.png"), text = slurp(dir / "k.csv");
  REQUIRE(png.size() > 65536);
  REQUIRE(text.size() > 65536);
  for (const std::string& cmd : {render, csv}) {
    INFO(cmd);
    const Shell r = shell("trap \"\" XFSZ; ulimit -f 64; " + cmd);
    CHECK(r.status == 1);
    CHECK_THAT(r.out, Contains("nprt: error: ") && Contains("cannot write: File too large"));
  }
  CHECK(slurp(dir / "big.png") == png);
  CHECK(slurp(dir / "k.csv") == text);
  CHECK(leftovers(dir).empty());
}

TEST_CASE("Output paths that cannot be written give one line and exit 1 (not an abort)", "[reliability][output]") {
  const auto dir = scratch("paths");
  std::ofstream(dir / "file") << "x";
  std::filesystem::create_directories(dir / "folder.png");
  Shell r = shell("nprt render --mesh camel --out " + (dir / "file" / "sub" / "x.png").string());
  CHECK(r.status == 1);
  CHECK_THAT(r.out, Contains("cannot create the folder") && Contains("Not a directory"));
  r = shell("nprt render --mesh camel --out " + (dir / "folder.png").string());
  CHECK(r.status == 1);
  CHECK_THAT(r.out, Contains("folder.png: cannot write: it is a folder"));
  r = shell("nprt curvature --mesh camel --out " + (dir / "file" / "k.csv").string());
  CHECK(r.status == 1);
  CHECK_THAT(r.out, Contains("nprt: error: "));
}

TEST_CASE("A killed run's temporary is removed by the next write to the same path, a live one's is kept",
          "[reliability][output]") {
  const auto dir = scratch("stale");
  // A PID that surely ran and ended: a child's, waited for.
  const Shell dead = shell("sleep 0 & p=$!; wait $p; echo $p");
  const std::string deadPid = dead.out.substr(0, dead.out.find('\n'));
  std::ofstream(dir / (".x.tmp" + deadPid + ".png")) << "partial";
  std::ofstream(dir / (".x.tmp" + std::to_string(::getpid()) + ".png")) << "in progress"; // this test: alive
  REQUIRE(shell("nprt render --mesh camel --width 64 --height 48 --out " + (dir / "x.png").string()).status == 0);
  CHECK_FALSE(std::filesystem::exists(dir / (".x.tmp" + deadPid + ".png")));
  CHECK(std::filesystem::exists(dir / (".x.tmp" + std::to_string(::getpid()) + ".png")));
}

TEST_CASE("kill -9 at moments through a large render: the previous image intact every time", "[reliability][output]") {
  const auto dir = scratch("kill");
  const std::string out = (dir / "big.png").string();
  const std::string cmd = "nprt render --mesh horse --up z --style pencil --width 4096 --height 4096 --out " + out;
  REQUIRE(shell(cmd).status == 0);
  const std::string before = slurp(out);
  // Delays spread over the run (reading, preprocessing, rendering, encoding, renaming).
  for (const char* delay : {"0.05", "0.3", "0.6", "0.9", "1.2", "1.6"}) {
    INFO("killed after " << delay << " s");
    (void)shell(cmd + " & p=$!; sleep " + delay + "; kill -9 $p; wait $p");
    const std::string now = slurp(out);
    CHECK(now == before); // the old image, or (killed after the rename) the same image again
  }
}

TEST_CASE("A mesh path that is a device or a link to one is refused at once", "[reliability][io]") {
  const auto dir = scratch("device");
  std::filesystem::create_symlink("/dev/zero", dir / "zero.off");
  const auto t0 = std::chrono::steady_clock::now();
  const Shell r = shell("nprt info --mesh " + (dir / "zero.off").string());
  CHECK(r.status == 1);
  CHECK_THAT(r.out, Contains("zero.off: expected a regular file"));
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10)); // a hang guard, not a timing
}

namespace {
/// The estimate (bytes) in a --max-memory refusal, or 0.
std::uint64_t estimateIn(const std::string& message) {
  const std::size_t end = message.find(" bytes), more than --max-memory");
  if (end == std::string::npos) return 0;
  const std::size_t start = message.rfind('(', end);
  return std::stoull(message.substr(start + 1, end - start - 1));
}

/// Peak RSS (bytes) of `nprt ARGS` run alone (GNU time's maximum resident set size), and its status.
[[maybe_unused]] std::pair<std::uint64_t, int> peakRss(const std::string& args) { // unused under sanitizers
  const Shell r = shell("/usr/bin/time -f RSS=%M nprt " + args + " >/dev/null");
  const std::size_t at = r.out.rfind("RSS=");
  return {at == std::string::npos ? 0 : std::stoull(r.out.substr(at + 4)) * 1024, r.status};
}
} // namespace

TEST_CASE("Memory: a render is refused exactly when its estimate is over --max-memory, before anything is written",
          "[reliability][memory]") {
  const auto dir = scratch("memory");
  const std::string mesh = std::string(NPRT_SOURCE_DIR) + "/../shared/meshes/horse.off";
  const std::uint64_t fileBytes = std::filesystem::file_size(mesh);
  for (const char* style : {"normals", "three-tone", "pencil"}) {
    INFO(style);
    const std::string out = (dir / (std::string(style) + ".png")).string();
    const std::string args = "render --mesh " + mesh + " --style " + style + " --width 1920 --height 1080 --out " + out;
    // Reading is checked first (three times the file: bytes and mesh), then the render.
    Shell r = shell("nprt " + args + " --max-memory 1");
    CHECK(r.status == 1);
    CHECK_THAT(r.out, Contains("nprt: error: reading " + mesh + " needs about"));
    CHECK_THAT(r.out, Contains("the process at start-up") && Contains("threads and allocator"));
    const std::uint64_t reading = estimateIn(r.out);
    CHECK(reading > 3 * fileBytes + (std::uint64_t{16} << 20)); // the footprint is in it
    r = shell("nprt " + args + " --max-memory " + std::to_string(reading));
    CHECK(r.status == 1);
    CHECK_THAT(r.out, Contains("nprt: error: rendering " + mesh + " at 1920x1080 needs about"));
    const std::uint64_t estimate = estimateIn(r.out);
    REQUIRE(estimate > 0);
    CHECK(!std::filesystem::exists(out)); // refused before anything was written
    CHECK(shell("nprt " + args + " --max-memory " + std::to_string(estimate - 1)).status == 1);
    CHECK(shell("nprt " + args + " --max-memory " + std::to_string(estimate)).status == 0);
    CHECK(std::filesystem::exists(out));
  }
  CHECK_THAT(shell("nprt info --mesh horse --max-memory 12X").out, Contains("--max-memory: expected a size"));
}

TEST_CASE("Memory: the estimate bounds the whole process's peak RSS, three meshes x four styles x two sizes, "
          "PNG and EXR",
          "[reliability][memory]") {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  SUCCEED("not under a sanitizer: its shadow memory and quarantine are most of the RSS");
#else
  // The estimate counts the arrays the code allocates (memory.cpp) and the process's start-up
  // footprint with its threads' and allocator's share (shading::addFootprint): a render estimated
  // under a cgroup's limit must fit in it.
  const auto dir = scratch("memory-rss");
  for (const char* name : {"horse", "camel", "bunny"}) {
    const std::string mesh = std::string(NPRT_SOURCE_DIR) + "/../shared/meshes/" + name + ".off";
    for (const char* style : {"normals", "three-tone", "pencil", "curvature"})
      for (const char* size : {"--width 1920 --height 1080", "--width 512 --height 512"}) {
        // The curvature legend's text and an EXR open OpenImageIO (imageio/oiio_plugin.hpp), counted apart.
        const char* file = std::string(style) == "three-tone" ? "h.exr" : "h.png";
        INFO(name << " " << style << " " << size << " " << file);
        const std::string args =
            "render --mesh " + mesh + " --style " + style + " " + size + " --out " + (dir / file).string();
        // --max-memory 1 fails at reading; that estimate passes reading and names the render's.
        const std::uint64_t reading = estimateIn(shell("nprt " + args + " --max-memory 1").out);
        const std::uint64_t estimate =
            estimateIn(shell("nprt " + args + " --max-memory " + std::to_string(reading)).out);
        REQUIRE(estimate > 0);
        const auto [rss, status] = peakRss(args);
        REQUIRE(status == 0);
        INFO("peak RSS " << rss << ", estimate " << estimate);
        CHECK(rss <= estimate);
      }
  }
  // Multisampled: a framebuffer a sample.
  const std::string args = "render --mesh " + std::string(NPRT_SOURCE_DIR) +
                           "/../shared/meshes/horse.off --style pencil --width 1920 --height 1080 --samples 4 --out " +
                           (dir / "m.png").string();
  const std::uint64_t reading = estimateIn(shell("nprt " + args + " --max-memory 1").out);
  const std::uint64_t estimate = estimateIn(shell("nprt " + args + " --max-memory " + std::to_string(reading)).out);
  REQUIRE(estimate > 0);
  const auto [rss, status] = peakRss(args);
  REQUIRE(status == 0);
  INFO("--samples 4: peak RSS " << rss << ", estimate " << estimate);
  CHECK(rss <= estimate);
#endif
}

TEST_CASE("Every input a fuzzer flagged (tests/fuzz/regressions) is refused with file and message, at once",
          "[reliability][io][fuzz]") {
  // Inputs the 30-minute campaigns reported as slow while the machine was loaded (PLY and OBJ: a
  // timeout at 11 and 13 s, each inside ASan's allocator returning memory to the kernel, and a
  // slow unit each; the OBJ one's message also showed raw control bytes, see below); each runs in
  // under 0.2 s under the same ASan build alone. Kept
  // so that a reader change that makes them slow, or accepts them, shows here.
  std::size_t seen = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(NPRT_SOURCE_DIR) + "/tests/fuzz/regressions")) {
    const std::string path = entry.path().string(), ext = entry.path().extension().string().substr(1);
    INFO(path);
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto t0 = std::chrono::steady_clock::now();
    CHECK_THROWS_AS(readMeshFromMemory(bytes, path, ext), nprt::FileError);
    CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10)); // a hang guard, not a timing
    ++seen;
  }
  CHECK(seen >= 4);
}

TEST_CASE("Messages quoting a file's bytes stay one readable line: control bytes escaped, long tokens cut",
          "[reliability][io][fuzz]") {
  // Found by the OBJ campaign: a token holding \x01 and NUL bytes was printed raw, so the terminal
  // line ended at the NUL (the closing quote lost), and an ESC would have reached the terminal.
  const std::string token = std::string("-1\x01\0\x1b[31m", 9) + std::string(5000, 'z');
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 " + token + "\n";
  const std::string e = errorOf(obj, "obj");
  CHECK_THAT(e, Contains("test.obj:4: expected a vertex index, found '-1\\x01\\x00\\x1b[31mzzz"));
  CHECK_THAT(e, Contains("... (4849 more bytes)'"));
  CHECK(e.size() < 400);
  for (char c : e) CHECK(static_cast<unsigned char>(c) >= 0x20);
}

TEST_CASE("Suggestions: edit distance with transpositions, the nearest name only when close", "[reliability][cli]") {
  CHECK(nprt::editDistance("abc", "abc") == 0);
  CHECK(nprt::editDistance("", "abc") == 3);
  CHECK(nprt::editDistance("kitten", "sitting") == 3); // the textbook case
  CHECK(nprt::editDistance("stlye", "style") == 1);    // one swap of neighbours
  CHECK(nprt::editDistance("ca", "abc") == 3);         // optimal string alignment, not full Damerau: 3, not 2
  const std::vector<std::string> styles{"normals", "depth", "primid", "flat", "three-tone", "pencil", "gooch"};
  CHECK(nprt::nearestName("pencl", styles) == "pencil");
  CHECK(nprt::nearestName("three", styles) == "three-tone"); // a prefix
  CHECK(nprt::nearestName("fl", styles).empty());            // too short for a prefix, two edits from "flat"
  CHECK(nprt::nearestName("zzzzzz", styles).empty());
  CHECK(nprt::didYouMean("gooh", styles) == "; did you mean 'gooch'?");
  CHECK(nprt::didYouMean("pencil", styles).empty()); // itself: nothing to suggest
}

// ---- nprt batch: confined, exclusive, surviving -----------------------------------------------

namespace {
/// A manifest of `lines` (one JSON object each) in `dir`/jobs.jsonl; its path.
std::string manifest(const std::filesystem::path& dir, const std::vector<std::string>& lines) {
  std::ofstream m(dir / "jobs.jsonl");
  for (const std::string& l : lines) m << l << '\n';
  return (dir / "jobs.jsonl").string();
}

std::vector<nlohmann::json> statusLines(const std::filesystem::path& out) {
  std::vector<nlohmann::json> lines;
  std::ifstream in(out / "status.jsonl");
  for (std::string l; std::getline(in, l);) lines.push_back(nlohmann::json::parse(l)); // throws on a bad line
  return lines;
}

const std::string kTiny = R"("--mesh", "eight", "--width", "24", "--height", "16")";
// A job of a few seconds on this machine: CGAL's degree-4 jets over the horse's 3-rings.
std::string slowJob(const std::string& out) {
  return R"({"id": "slow", "args": ["curvature", "--mesh", "horse", "--estimator", "cgal-jet", )"
         R"("--rings", "3", "--degree", "4", "--out", ")" +
         out + R"("]})";
}
} // namespace

TEST_CASE("batch: a job whose error quotes bytes that are not UTF-8 gets a valid status line, the rest run",
          "[reliability][batch]") {
  const auto dir = scratch("batch-utf8");
  std::ofstream(dir / "bad.ply", std::ios::binary) << "ply\nformat \xff\xfe\x80 1.0\nend_header\n";
  const std::string m = manifest(dir, {R"({"id": "bad", "args": ["info", "--mesh", "bad.ply"]})",
                                       R"({"id": "ok", "args": ["render", )" + kTiny + R"(, "--out", "ok.png"]})"});
  const Shell r = shell("nprt batch --manifest " + m + " --out " + (dir / "out").string());
  CHECK(r.status == 1);
  const std::vector<nlohmann::json> lines = statusLines(dir / "out");
  REQUIRE(lines.size() == 2);
  CHECK(lines[0]["status"] == "failed");
  CHECK_THAT(lines[0]["error"].get<std::string>(), Contains("bad.ply") && Contains("\xef\xbf\xbd")); // U+FFFD
  CHECK(lines[1]["status"] == "done");
  CHECK(std::filesystem::exists(dir / "out" / "ok.png"));
}

TEST_CASE("batch: output paths outside the output folder are refused with their line", "[reliability][batch]") {
  const auto dir = scratch("batch-confine");
  const std::string outside = (dir / "outside.png").string();
  const std::string m =
      manifest(dir, {R"({"id": "abs", "args": ["render", )" + kTiny + R"(, "--out", ")" + outside + R"("]})",
                     R"({"id": "up", "args": ["lines", "--mesh", "eight", "--out", "../../status.jsonl"]})",
                     R"({"id": "eq", "args": ["render", )" + kTiny + R"(, "--out=sub/../../x.png"]})",
                     R"({"id": "status", "args": ["render", )" + kTiny + R"(, "--out", "status.jsonl"]})",
                     R"({"id": "dirs", "args": ["view", "--mesh", "eight", "--out-dir", "/tmp/frames"]})",
                     R"({"id": "twice", "args": ["render", )" + kTiny + R"(, "--out", "--out=/tmp/x.png"]})",
                     R"({"id": "anim", "args": ["render", )" + kTiny + R"(, "--turntable", "2", "--animation", ")" +
                         outside + R"(.gif", "--out", "t.png"]})",
                     R"({"id": "depth", "args": ["render", )" + kTiny + R"(, "--depth-out", ")" + outside +
                         R"(.exr", "--out", "t.png"]})",
                     R"({"id": "ok", "args": ["render", )" + kTiny + R"(, "--out", "sub/ok.png"]})"});
  const Shell r = shell("nprt batch --manifest " + m + " --out " + (dir / "out").string());
  CHECK(r.status == 1);
  CHECK_THAT(r.out, Contains("jobs.jsonl:1: expected --out to be a path inside the output folder (relative"));
  CHECK_THAT(r.out, Contains("jobs.jsonl:2: expected --out to be a path inside the output folder (without '..')"));
  CHECK_THAT(r.out, Contains("jobs.jsonl:3: expected --out to be a path inside the output folder (without '..')"));
  CHECK_THAT(r.out, Contains("jobs.jsonl:4: expected --out to be a path inside the output folder (not status.jsonl"));
  CHECK_THAT(r.out, Contains("jobs.jsonl:5: expected --out-dir to be a path inside the output folder (relative"));
  CHECK_THAT(
      r.out,
      Contains(
          "jobs.jsonl:6: expected --out to be a path inside the output folder (relative")); // fuzz_manifest's finding
  CHECK_THAT(r.out, Contains("jobs.jsonl:7: expected --animation to be a path inside the output folder (relative"));
  CHECK_THAT(r.out, Contains("jobs.jsonl:8: expected --depth-out to be a path inside the output folder (relative"));
  CHECK_THAT(r.out, Contains("1 jobs: 1 done"));
  CHECK_FALSE(std::filesystem::exists(outside));
  CHECK_FALSE(std::filesystem::exists(outside + ".gif"));
  CHECK_FALSE(std::filesystem::exists(outside + ".exr"));
  const std::vector<nlohmann::json> lines = statusLines(dir / "out");
  REQUIRE(lines.size() == 1);
  CHECK(lines[0]["outputs"] == nlohmann::json::array({"sub/ok.png"}));
}

TEST_CASE("batch: no job runs a batch, whatever comes before the command, nor below a job", "[reliability][batch]") {
  const auto dir = scratch("batch-nested");
  const std::string m =
      manifest(dir, {R"({"id": "a", "args": ["--simd", "on", "batch", "--manifest", "jobs.jsonl", "--out", "o"]})",
                     R"({"id": "b", "args": ["--threads=1", "batch", "--manifest", "x", "--out", "o"]})"});
  const auto t0 = std::chrono::steady_clock::now();
  const Shell r = shell("nprt batch --manifest " + m + " --out " + (dir / "out").string());
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10));
  CHECK(r.status == 1);
  CHECK_THAT(r.out, Contains("jobs.jsonl:1: expected a subcommand other than batch"));
  CHECK_THAT(r.out, Contains("jobs.jsonl:2: expected a subcommand other than batch"));
  const Shell below = shell("NPRT_BATCH_JOB=1 nprt batch --manifest " + m + " --out " + (dir / "out2").string());
  CHECK(below.status == 2);
  CHECK_THAT(below.out, Contains("a batch job may not run a batch"));
}

TEST_CASE("batch: symlinks planted in the output folder are never followed", "[reliability][batch]") {
  namespace fs = std::filesystem;
  const auto dir = scratch("batch-symlinks");
  fs::create_directories(dir / "victim");
  std::ofstream(dir / "victim" / "keep.txt") << "keep";
  fs::create_directories(dir / "out");
  // Every name the batch once used for its staging and logs, a folder a job writes into, and a
  // file a job writes, each a link into the victim folder.
  fs::create_directory_symlink(dir / "victim", dir / "out" / ".nprt-batch");
  fs::create_directory_symlink(dir / "victim", dir / "out" / ".nprt-staging-AAAAAA");
  fs::create_directory_symlink(dir / "victim", dir / "out" / "sub");
  fs::create_symlink(dir / "victim" / "keep.txt", dir / "out" / "top.png");
  const std::string m =
      manifest(dir, {R"({"id": "into-link", "args": ["render", )" + kTiny + R"(, "--out", "sub/a.png"]})",
                     R"({"id": "over-link", "args": ["render", )" + kTiny + R"(, "--out", "top.png"]})"});
  const Shell r = shell("nprt batch --manifest " + m + " --out " + (dir / "out").string());
  CHECK(r.status == 1);
  CHECK(fs::exists(dir / "victim" / "keep.txt"));
  CHECK(slurp(dir / "victim" / "keep.txt") == "keep");
  CHECK_FALSE(fs::exists(dir / "victim" / "a.png"));
  std::size_t inVictim = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir / "victim")) ++inVictim;
  CHECK(inVictim == 1);
  const std::vector<nlohmann::json> lines = statusLines(dir / "out");
  REQUIRE(lines.size() == 2);
  CHECK(lines[0]["status"] == "failed");
  CHECK_THAT(lines[0]["error"].get<std::string>(), Contains("not a folder (a symlink?)"));
  CHECK(lines[1]["status"] == "done"); // the link itself replaced by the file, its target untouched
  CHECK(fs::is_regular_file(fs::symlink_status(dir / "out" / "top.png")));
  CHECK(fs::is_symlink(dir / "out" / ".nprt-batch")); // not ours: left alone
  CHECK(fs::is_symlink(dir / "out" / ".nprt-staging-AAAAAA"));
}

TEST_CASE("batch: a second run on the same output folder refuses at once, --wait waits, shards share it",
          "[reliability][batch]") {
  namespace fs = std::filesystem;
  const auto dir = scratch("batch-lock");
  const std::string m =
      manifest(dir, {slowJob("slow.csv"), R"({"id": "b", "args": ["render", )" + kTiny + R"(, "--out", "b.png"]})"});
  const std::string run = "nprt batch --manifest " + m + " --out " + (dir / "out").string();
  // The first run in the background; the second once the first holds its staging folder.
  const Shell first =
      shell("(" + run + " > " + (dir / "first.log").string() + " 2>&1; echo $? > " + (dir / "first.rc").string() +
            ") & for i in $(seq 200); do ls -a " + (dir / "out").string() +
            " 2>/dev/null | grep -q nprt-staging && break; sleep 0.05; done; " + run + "; echo second=$?; " + run +
            " --wait; echo third=$?; wait");
  CHECK_THAT(first.out, Contains("another nprt batch is running on this output folder") && Contains("second=1"));
  CHECK_THAT(first.out, Contains("2 skipped (done before)") && Contains("third=0"));
  CHECK(slurp(dir / "first.rc") == "0\n");
  const std::vector<nlohmann::json> lines = statusLines(dir / "out");
  REQUIRE(lines.size() == 2);
  for (const nlohmann::json& l : lines) {
    CHECK(l["status"] == "done");
    for (const auto& f : l["outputs"]) CHECK(fs::file_size(dir / "out" / f.get<std::string>()) > 0);
  }
  for (const auto& e : fs::directory_iterator(dir / "out"))
    CHECK(e.path().filename().string().rfind(".nprt-staging-", 0) == std::string::npos);
  // Two shards at once on one folder: each its own lock, both run.
  const Shell shards =
      shell(run + " --shard 0/2 > /dev/null 2>&1 & " + run + " --shard 1/2; echo s1=$?; wait $!; echo s0=$?");
  CHECK_THAT(shards.out, Contains("s1=0") && Contains("s0=0"));
}

TEST_CASE("batch: --job-timeout kills a job and its group, and killing the batch kills its job",
          "[reliability][batch]") {
  const auto dir = scratch("batch-timeout");
  // The slow job: the whole curvature benchmark (half a minute here, longer under a sanitizer); a
  // job that reads a tiny mesh and writes a tiny image stays well inside 4 s, sanitized too.
  const std::string m = manifest(dir, {R"({"id": "slow", "args": ["curvature-bench", "--quick", "--out", "killme"]})",
                                       R"({"id": "b", "args": ["render", )" + kTiny + R"(, "--out", "b.png"]})"});
  const std::string out = (dir / "out").string();
  const auto t0 = std::chrono::steady_clock::now();
  const Shell r = shell("nprt batch --manifest " + m + " --out " + out + " --job-timeout 4");
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30));
  CHECK(r.status == 1);
  std::vector<nlohmann::json> lines = statusLines(dir / "out");
  REQUIRE(lines.size() == 2);
  CHECK(lines[0]["status"] == "failed");
  CHECK_THAT(lines[0]["error"].get<std::string>(), Contains("timed out after 4 s (--job-timeout)"));
  CHECK(lines[1]["status"] == "done");
  // kill -9 of the batch while its slow job runs: the worker running it (found by the batch's
  // output folder on its command line, [b] so that the pattern does not match this shell's own
  // command line) is gone within a second.
  const std::string worker =
      std::string("\"[b]atch-worker ").append(out).append("2\""); // appended: GCC 12's -Wrestrict
  const Shell killed = shell("nprt batch --manifest " + m + " --out " + out +
                             "2 > /dev/null 2>&1 & b=$!; for i in $(seq 200); do pgrep -f " + worker +
                             " > /dev/null && "
                             "echo started && break; sleep 0.05; done; sleep 0.3; kill -9 $b; sleep 1; "
                             "pgrep -f " +
                             worker + " || echo gone");
  CHECK_THAT(killed.out, Contains("started"));
  CHECK_THAT(killed.out, Contains("gone"));
}

TEST_CASE("batch: jobs run in one worker give the files and lines of jobs run alone, a crash costs one job",
          "[reliability][batch]") {
  const auto dir = scratch("batch-worker");
  // Six jobs of three styles, two meshes, a --simd off job between two others, stdout JSON, an
  // error: each job's files and status line as when it runs as a process of its own.
  const std::vector<std::vector<std::string>> jobs = {
      {"render", "--mesh", "eight", "--style", "pencil", "--width", "96", "--height", "72", "--out", "a.png"},
      {"--simd", "off", "render", "--mesh", "eight", "--style", "three-tone", "--width", "96", "--height", "72",
       "--out", "b.png"},
      {"render", "--mesh", "eight", "--style", "gooch", "--lines", "silhouette", "--width", "96", "--height", "72",
       "--out", "c.png"},
      {"info", "--json", "--mesh", "eight"},
      {"render", "--mesh", "nosuchmesh", "--out", "d.png"},
      {"render", "--mesh", "fandisk", "--style", "curvature", "--width", "96", "--height", "72", "--out", "e.png"}};
  std::vector<std::string> lines;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    nlohmann::json j{{"id", std::string("j").append(std::to_string(k))}, {"args", jobs[k]}};
    lines.push_back(j.dump());
  }
  const std::string m = manifest(dir, lines);
  const Shell r = shell("nprt batch --manifest " + m + " --out " + (dir / "out").string());
  CHECK(r.status == 1); // the missing mesh
  const std::vector<nlohmann::json> status = statusLines(dir / "out");
  REQUIRE(status.size() == jobs.size());
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    INFO("job " << k);
    std::string cmd = "cd " + (dir / "alone").string() + " && nprt";
    for (const std::string& a : jobs[k]) cmd += " " + a;
    std::filesystem::create_directories(dir / "alone");
    const Shell alone = shell(cmd);
    CHECK(status[k]["exit"] == alone.status);
    for (const auto& f : status[k]["outputs"]) {
      const std::string name = f.get<std::string>();
      std::ifstream a(dir / "out" / name, std::ios::binary), b(dir / "alone" / name, std::ios::binary);
      CHECK(std::string(std::istreambuf_iterator<char>(a), {}) == std::string(std::istreambuf_iterator<char>(b), {}));
    }
  }
  CHECK(status[3]["result"]["vertices"] == 315);
  CHECK_THAT(status[4]["error"].get<std::string>(), Contains("nosuchmesh"));
  CHECK(status[5]["status"] == "done");
  // The worker aborted mid-job (SIGABRT, as a failed assertion ends it; not SIGSEGV, which
  // AddressSanitizer's handler turns into exit status 1): that job fails with the signal, the
  // next one runs in a new worker.
  std::filesystem::create_directories(dir / "crash");
  const std::string slow =
      manifest(dir / "crash", {R"({"id": "slow", "args": ["curvature-bench", "--quick", "--out", "x"]})",
                               R"({"id": "after", "args": ["render", )" + kTiny + R"(, "--out", "a.png"]})"});
  const std::string out = (dir / "crash" / "out").string();
  const std::string worker = std::string("\"[b]atch-worker ").append(out).append("\"");
  const Shell crash = shell("nprt batch --manifest " + slow + " --out " + out +
                            " > /dev/null 2>&1 & b=$!; for i in $(seq 200); do pgrep -f " + worker +
                            " > /dev/null && break; sleep 0.05; done; sleep 0.5; pkill -ABRT -f " + worker +
                            "; wait $b; echo batch $?");
  CHECK_THAT(crash.out, Contains("batch 1"));
  const std::vector<nlohmann::json> after = statusLines(dir / "crash" / "out");
  REQUIRE(after.size() == 2);
  CHECK(after[0]["status"] == "failed");
  CHECK_THAT(after[0]["error"].get<std::string>(), Contains("killed by SIGABRT"));
  CHECK(after[1]["status"] == "done");
}

TEST_CASE("batch: a full disk fails the job with its reason, and status.jsonl never keeps a cut line",
          "[reliability][batch]") {
  const auto dir = scratch("batch-full");
  const std::string m = manifest(
      dir,
      {R"({"id": "big", "args": ["render", "--mesh", "camel", "--style", "pencil", "--width", "1920", "--height", "1080", "--out", "big.png"]})",
       R"({"id": "small", "args": ["info", "--mesh", "eight"]})"});
  const std::string out = (dir / "out").string();
  std::filesystem::create_directories(dir / "out");
  std::ofstream(dir / "out" / "status.jsonl") << R"({"id": "old", "status": "done", "exit": 0})"
                                              << "\n{\"id\": \"to"; // torn
  const Shell r = shell("trap \"\" XFSZ; ulimit -f 64; nprt batch --manifest " + m + " --out " + out);
  CHECK(r.status == 1);
  const std::vector<nlohmann::json> lines = statusLines(dir / "out"); // every line parses
  REQUIRE(lines.size() == 3);
  CHECK(lines[0]["id"] == "old");
  CHECK(lines[1]["status"] == "failed");
  CHECK_THAT(lines[1]["error"].get<std::string>(), Contains("cannot write: File too large"));
  CHECK(lines[2]["status"] == "done");
  // The status line itself past the limit: whole lines up to 10 bytes short of 64 KiB, so the
  // next line cannot fit; the batch stops with the reason, the file still whole lines.
  const std::uintmax_t used = std::filesystem::file_size(dir / "out" / "status.jsonl");
  const std::string head = R"({"id": "pad", "status": "failed", "p": ")", tail = "\"}\n";
  const std::string pad(65536 - 10 - used - head.size() - tail.size(), 'x');
  std::ofstream(dir / "out" / "status.jsonl", std::ios::app) << head << pad << tail;
  REQUIRE(std::filesystem::file_size(dir / "out" / "status.jsonl") == 65536 - 10);
  const Shell full = shell("trap \"\" XFSZ; ulimit -f 64; nprt batch --manifest " + m + " --out " + out);
  CHECK(full.status == 1);
  CHECK_THAT(full.out, Contains("status.jsonl: cannot write: "));
  std::ifstream in(dir / "out" / "status.jsonl");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  CHECK((text.empty() || text.back() == '\n'));
}

TEST_CASE("Float options: NaN, infinities, overflow and negative seeds are refused with the option's name",
          "[reliability][cli]") {
  const auto dir = scratch("floats");
  const std::string png = " --out " + (dir / "x.png").string();
  for (const std::string bad :
       {"--fov nan", "--fov inf", "--line-width nan", "--distance 1e39", "--line-width-scale -inf",
        "--crease-angle nan", "--hatch-scale nan", "--curvature-range inf", "--pose 3e38,0,0,0,0,0",
        "--pose nan,0,0,0,0,0", "--seed -1", "--seed 1.5", "--view nan,0", "--light 0,inf", "--paper-above nan",
        "--paper-above 0"}) {
    INFO(bad);
    const Shell r = shell("nprt render --mesh eight --style pencil " + bad + png);
    CHECK(r.status == 2);
    CHECK_THAT(r.out, Contains("nprt: error: --"));
    CHECK_FALSE(std::filesystem::exists(dir / "x.png"));
  }
  for (const char* cmd :
       {"lines --mesh eight --out \"\"", "compare --mesh eight --out \"\"", "render --mesh eight --out \"\""}) {
    INFO(cmd);
    const Shell r = shell(std::string("nprt ") + cmd);
    CHECK(r.status == 2);
    CHECK_THAT(r.out, Contains("--out: expected a path, found an empty string"));
  }
}
