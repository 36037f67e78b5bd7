// The on-disk cache (core/cache.hpp): verified entries, least recently used eviction, atomic
// writes under concurrency, and renders that give the same bytes cold, warm and without it.

#include "run_nprt.hpp"

#include "nprt/core/cache.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;
using nprt::cache::Key;
using nprt::cache::KeyBuilder;

namespace {
fs::path freshFolder(const std::string& name) {
  const fs::path d = fs::path(NPRT_BINARY_DIR) / "cache-tests" / name;
  fs::remove_all(d);
  return d;
}
void use(const fs::path& dir, std::uint64_t maxBytes = 1ULL << 30) { nprt::cache::configure({true, dir, maxBytes}); }
Key keyOf(const std::string& s) {
  KeyBuilder k("test");
  k.text(s);
  return k.key();
}
std::string bytesOf(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ".bin";
  return n;
}
} // namespace

TEST_CASE("cache: keys differ with every input, entries come back verified, a damaged one is dropped",
          "[reliability][cache]") {
  CHECK(keyOf("a") == keyOf("a"));
  CHECK_FALSE(keyOf("a") == keyOf("b"));
  {
    KeyBuilder x("test"), y("test");
    x.text("ab").text("c");
    y.text("a").text("bc");
    CHECK_FALSE(x.key() == y.key()); // lengths are hashed with the texts
  }
  CHECK_FALSE(nprt::cache::buildIdentity().empty());
  const fs::path dir = freshFolder("verify");
  use(dir);
  const std::string payload(100000, 'x');
  CHECK_FALSE(nprt::cache::load("t", keyOf("one")));
  nprt::cache::store("t", keyOf("one"), payload);
  REQUIRE(nprt::cache::load("t", keyOf("one")) == payload);
  const fs::path file = dir / ("t-" + keyOf("one").hex() + ".bin");
  REQUIRE(fs::exists(file));
  // One byte of the payload changed: the checksum fails, the entry is removed, nothing returned.
  std::string bytes = bytesOf(file);
  bytes[bytes.size() / 2] ^= 1;
  std::ofstream(file, std::ios::binary) << bytes;
  CHECK_FALSE(nprt::cache::load("t", keyOf("one")));
  CHECK_FALSE(fs::exists(file));
  // Cut short (a writer killed mid-write would never rename, but a disk can lose a tail).
  nprt::cache::store("t", keyOf("one"), payload);
  fs::resize_file(file, fs::file_size(file) - 10);
  CHECK_FALSE(nprt::cache::load("t", keyOf("one")));
  // Another key's entry under this key's name.
  nprt::cache::store("t", keyOf("two"), payload);
  fs::rename(dir / ("t-" + keyOf("two").hex() + ".bin"), file);
  CHECK_FALSE(nprt::cache::load("t", keyOf("one")));
  // Off: nothing read or written.
  nprt::cache::configure({false, dir, 1ULL << 30});
  nprt::cache::store("t", keyOf("three"), payload);
  CHECK_FALSE(fs::exists(dir / ("t-" + keyOf("three").hex() + ".bin")));
  use(dir);
  CHECK_FALSE(nprt::cache::load("t", keyOf("three")));
}

TEST_CASE("cache: the folder is bounded, the least recently used entry goes first, stale temporaries go",
          "[reliability][cache]") {
  const fs::path dir = freshFolder("lru");
  const std::string payload(1000, 'y');
  const std::uint64_t entry = 1000 + 48; // payload and header
  use(dir, 3 * entry);
  for (const char* k : {"a", "b", "c"}) nprt::cache::store("t", keyOf(k), payload);
  REQUIRE(entries(dir) == 3);
  // Ages set apart explicitly (a file system's clock may be coarse): a oldest, then b, then c.
  const auto now = fs::file_time_type::clock::now();
  for (const auto& [k, age] : {std::pair{"a", 30}, {"b", 20}, {"c", 10}})
    fs::last_write_time(dir / ("t-" + keyOf(k).hex() + ".bin"), now - std::chrono::seconds(age));
  REQUIRE(nprt::cache::load("t", keyOf("a"))); // a is used: now the most recent
  std::ofstream(dir / ".tmp-1-0") << "a killed writer's half entry";
  fs::last_write_time(dir / ".tmp-1-0", now - std::chrono::hours(2));
  nprt::cache::store("t", keyOf("d"), payload); // 4 entries over a bound of 3: b goes
  CHECK(entries(dir) == 3);
  CHECK(nprt::cache::load("t", keyOf("a")));
  CHECK_FALSE(nprt::cache::load("t", keyOf("b")));
  CHECK(nprt::cache::load("t", keyOf("c")));
  CHECK(nprt::cache::load("t", keyOf("d")));
  CHECK_FALSE(fs::exists(dir / ".tmp-1-0"));
}

TEST_CASE("cache: concurrent writers and readers of one key only ever see the whole entry", "[reliability][cache]") {
  const fs::path dir = freshFolder("race");
  use(dir);
  std::string payload(1 << 20, '\0');
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<char>(i * 131 % 251);
  std::atomic<int> bad{0}, seen{0}, writing{2};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      if (t % 2 == 0) { // writers: the same key again and again (each a temporary, then a rename)
        for (int i = 0; i < 40; ++i) nprt::cache::store("t", keyOf("shared"), payload);
        --writing;
        return;
      }
      while (writing > 0) // readers: while the writers write, and once after
        if (const auto got = nprt::cache::load("t", keyOf("shared"))) {
          ++seen;
          if (*got != payload) ++bad;
        }
    });
  for (auto& t : threads) t.join();
  REQUIRE(nprt::cache::load("t", keyOf("shared")) == payload);
  CHECK(bad == 0);
  CHECK(seen > 0);
  for (const auto& e : fs::directory_iterator(dir)) CHECK(e.path().filename().string().rfind(".tmp-", 0) != 0);
}

TEST_CASE("cache: every style renders the same bytes without the cache, cold and warm", "[reliability][cache]") {
  const fs::path dir = freshFolder("renders");
  const std::string out = (fs::path(NPRT_BINARY_DIR) / "cache-tests" / "r").string();
  int index = 0;
  for (const char* style : {"pencil", "pencil --hatching report", "pencil --directions smooth", "three-tone",
                            "curvature", "gooch --lines silhouette,crease"}) {
    INFO(style);
    const std::string scene = std::string(" render --mesh horse --width 200 --height 150 --view 30,10 --style ") +
                              style + " --out " + out + std::to_string(index++);
    REQUIRE(nprt::test::runNprt("--no-cache" + scene + "-none.png").status == 0);
    REQUIRE(nprt::test::runNprt("--cache " + dir.string() + scene + "-cold.png").status == 0);
    REQUIRE(nprt::test::runNprt("--cache " + dir.string() + scene + "-warm.png").status == 0);
    const std::string none = bytesOf(out + "-none.png");
    CHECK(bytesOf(out + "-cold.png") == none);
    CHECK(bytesOf(out + "-warm.png") == none);
  }
  // The pencil styles stored their products; each entry damaged, the render is still the same.
  REQUIRE(entries(dir) >= 3);
  for (const auto& e : fs::directory_iterator(dir)) {
    std::string b = bytesOf(e.path());
    b[b.size() - 1] ^= 0x55;
    std::ofstream(e.path(), std::ios::binary) << b;
  }
  const std::string scene = " render --mesh horse --width 200 --height 150 --view 30,10 --style pencil --out " + out;
  REQUIRE(nprt::test::runNprt("--cache " + dir.string() + scene + "-damaged.png").status == 0);
  CHECK(bytesOf(out + "-damaged.png") == bytesOf(out + "0-none.png"));
  // --no-cache writes nothing.
  const fs::path unused = freshFolder("unused");
  REQUIRE(nprt::test::runNprt("--no-cache --cache " + unused.string() + scene + "-x.png").status == 0);
  CHECK_FALSE(fs::exists(unused));
}

TEST_CASE("cache: a mesh read back from the cache is the mesh parsed, in every format", "[reliability][cache]") {
  const fs::path dir = freshFolder("meshes");
  const std::string src = NPRT_SOURCE_DIR;
  for (const std::string& mesh :
       {src + "/../shared/meshes/horse.off", src + "/../shared/meshes/mesh_with_border.off",
        src + "/tests/fuzz/corpus/obj/quad.obj", src + "/tests/fuzz/corpus/ply/tetra_be_extra.ply",
        src + "/tests/fuzz/corpus/stl/tetra_binary.stl"}) {
    INFO(mesh);
    const std::string info = " info --json --mesh " + mesh;
    const nprt::test::Run none = nprt::test::runNprt("--no-cache" + info);
    REQUIRE(none.status == 0);
    CHECK(nprt::test::runNprt("--cache " + dir.string() + info).out == none.out); // cold: parsed, stored
    CHECK(nprt::test::runNprt("--cache " + dir.string() + info).out == none.out); // warm: read back
    const std::string out = (fs::path(NPRT_BINARY_DIR) / "cache-tests" / "c").string();
    const std::string curv = " curvature --estimator rusinkiewicz2004 --mesh " + mesh + " --out " + out;
    REQUIRE(nprt::test::runNprt("--no-cache" + curv + "-none.csv").status == 0);
    REQUIRE(nprt::test::runNprt("--cache " + dir.string() + curv + "-warm.csv").status == 0);
    CHECK(bytesOf(out + "-warm.csv") == bytesOf(out + "-none.csv"));
  }
  // A changed file is another key: its own numbers, not the cached ones.
  const fs::path copy = dir.parent_path() / "changed.off";
  fs::copy_file(src + "/../shared/meshes/eight.off", copy, fs::copy_options::overwrite_existing);
  const std::string before =
      nprt::test::runNprt("--cache " + dir.string() + " info --json --mesh " + copy.string()).out;
  { // the first vertex (the line after the header and the counts) moved
    std::istringstream in(bytesOf(copy));
    std::string text, line;
    for (int k = 0; std::getline(in, line); ++k) text.append(k == 2 ? std::string("9 9 9") : line).append("\n");
    std::ofstream(copy, std::ios::binary) << text;
  }
  const std::string after = nprt::test::runNprt("--cache " + dir.string() + " info --json --mesh " + copy.string()).out;
  CHECK(after == nprt::test::runNprt("--no-cache info --json --mesh " + copy.string()).out);
  CHECK(after != before);
}

TEST_CASE("cache: the memory layer serves what was stored or loaded, bounded, least recently used out",
          "[reliability][cache]") {
  const fs::path dir = freshFolder("memory");
  use(dir);
  const std::string payload(1000, 'm');
  nprt::cache::keepInMemory(2500); // two entries of 1000 bytes, not three
  nprt::cache::store("t", keyOf("a"), payload);
  nprt::cache::store("t", keyOf("b"), payload);
  fs::remove_all(dir);                                  // the files gone: only the memory layer can answer now
  CHECK(nprt::cache::load("t", keyOf("a")) == payload); // a is the most recent now
  nprt::cache::store("t", keyOf("c"), payload);         // the folder is made again; b goes from memory
  fs::remove_all(dir);
  CHECK(nprt::cache::load("t", keyOf("a")) == payload);
  CHECK_FALSE(nprt::cache::load("t", keyOf("b")));
  CHECK(nprt::cache::load("t", keyOf("c")) == payload);
  nprt::cache::configure({false, dir, 1ULL << 30}); // off: not from memory either
  CHECK_FALSE(nprt::cache::load("t", keyOf("a")));
  use(dir);
  nprt::cache::keepInMemory(0); // a one-shot command's setting: nothing kept
  CHECK(nprt::cache::inMemoryBytes() == 0);
  CHECK_FALSE(nprt::cache::load("t", keyOf("a")));
}

TEST_CASE("cache: payloads read back what was written, and refuse short or lying bytes", "[reliability][cache]") {
  const std::vector<float> a{1.5F, -2.0F, 3.25F};
  const std::vector<std::uint8_t> b{7, 8};
  const std::string bytes = nprt::cache::PayloadWriter().array(a).value(std::uint32_t{42}).array(b).bytes;
  CHECK(bytes.size() == 8 + 12 + 4 + 8 + 2);
  std::vector<float> ra;
  std::uint32_t rv = 0;
  std::vector<std::uint8_t> rb;
  CHECK(nprt::cache::PayloadReader(bytes).array(ra).value(rv).array(rb).complete());
  CHECK(ra == a);
  CHECK(rv == 42);
  CHECK(rb == b);
  // One byte short: not ok; one byte over: ok but not complete.
  CHECK_FALSE(nprt::cache::PayloadReader(bytes.substr(0, bytes.size() - 1)).array(ra).value(rv).array(rb).ok());
  CHECK_FALSE(nprt::cache::PayloadReader(bytes + "x").array(ra).value(rv).array(rb).complete());
  // A count larger than the bytes left is refused before anything is allocated.
  const std::string lying = nprt::cache::PayloadWriter().value(std::uint64_t{1} << 60).bytes;
  std::vector<double> huge;
  CHECK_FALSE(nprt::cache::PayloadReader(lying).array(huge).ok());
  CHECK(huge.empty());
}
