// Mesh readers: awkward but valid files load with their counts; every malformed file is rejected
// with file:line and what was expected, quickly and without a large allocation.

#include "nprt/core/error.hpp"
#include "nprt/preprocess/mesh_io.hpp"

#include <catch2/catch.hpp>

#include <cstring>
#include <random>
#include <string>

using namespace nprt::preprocess;
using Catch::Matchers::Contains;

namespace {
Mesh load(const std::string& text, const char* ext) {
  return readMeshFromMemory(text, "test." + std::string(ext), ext);
}

std::string errorOf(const std::string& text, const char* ext) {
  try {
    (void)load(text, ext);
  } catch (const nprt::FileError& e) {
    return e.what();
  }
  return "(no error)";
}

template <class T> void put(std::string& s, T v) {
  char b[sizeof v];
  std::memcpy(b, &v, sizeof v);
  s.append(b, sizeof v);
}

std::string binaryStl(const std::vector<std::array<float, 9>>& tris, const char* header = "binary stl") {
  std::string s(80, '\0');
  std::memcpy(s.data(), header, std::strlen(header));
  put(s, static_cast<std::uint32_t>(tris.size()));
  for (const auto& t : tris) {
    for (int i = 0; i < 3; ++i) put(s, 0.0F);
    for (float f : t) put(s, f);
    put(s, std::uint16_t{0});
  }
  return s;
}
} // namespace

const std::string kTetraOff = "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

TEST_CASE("OFF: vertices in file order, fan triangulation of polygons", "[preprocess][io]") {
  const Mesh m = load("OFF\n5 1 0\n0 0 0\n1 0 0\n2 1 0\n1 2 0\n0 1 0\n5 0 1 2 3 4\n", "off");
  REQUIRE(m.positions.size() == 5);
  CHECK(m.positions[2] == glm::vec3(2, 1, 0));
  REQUIRE(m.triangles.size() == 3);
  CHECK(m.triangles[0] == Triangle{0, 1, 2});
  CHECK(m.triangles[1] == Triangle{0, 2, 3});
  CHECK(m.triangles[2] == Triangle{0, 3, 4});
  CHECK(m.inputFaces == 1);
}

TEST_CASE("OFF: comments, CRLF, blank lines, counts on the magic line, colours", "[preprocess][io]") {
  const Mesh m = load("# a comment\r\nOFF 4 4 123\r\n\r\n0 0 0 # origin\r\n1 0 0\r\n0 1 0\r\n0 0 1 0.5 0.5 0.5\r\n"
                      "3 0 2 1 255 0 0\r\n3 0 1 3\r\n# between faces\r\n3 0 3 2\r\n3 1 2 3",
                      "off");
  CHECK(m.positions.size() == 4);
  CHECK(m.triangles.size() == 4);
  CHECK(m.positions[3] == glm::vec3(0, 0, 1));
}

TEST_CASE("Degenerate and duplicate faces among good ones load and are counted", "[preprocess][io]") {
  const Mesh m =
      load("OFF\n4 7 0\n0 0 0\n1 0 0\n0 1 0\n2 0 0\n3 0 1 2\n3 0 0 1\n3 0 1 3\n3 2 1 0\n3 0 1 2\n4 0 1 2 2\n3 1 2 3\n",
           "off");
  // 0 0 1: repeated index; 0 1 3: collinear; 4 0 1 2 2 gives (0 1 2) and (0 2 2), the second degenerate.
  CHECK(m.inputFaces == 7);
  CHECK(m.degenerateFaces == 3);
  CHECK(m.triangles.size() == 5);
  CHECK(m.duplicateFaces == 3); // (2 1 0), (0 1 2), (0 1 2) repeat the first triangle's vertex set
}

TEST_CASE("OBJ: corners with texture and normal indices, relative indices, polygons", "[preprocess][io]") {
  const Mesh m = load("# cube corner\r\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
                      "g quad\nusemtl x\nf 1/1/1 2/1/1 3//1 4\nf -4 -2 -1\n",
                      "obj");
  CHECK(m.positions.size() == 4);
  REQUIRE(m.triangles.size() == 3);
  CHECK(m.triangles[1] == Triangle{0, 2, 3});
  CHECK(m.triangles[2] == Triangle{0, 2, 3});
  CHECK(m.inputFaces == 2);
  CHECK(m.duplicateFaces == 1);
}

TEST_CASE("PLY: ascii, binary little and big endian, extra elements and properties", "[preprocess][io]") {
  const std::string head =
      "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nelement face 2\nproperty list uchar int vertex_indices\n"
      "property int flags\nelement edge 1\nproperty int v1\nproperty int v2\nend_header\n";
  const Mesh a = load(head + "0 0 0 1\n1 0 0 2\n1 1 0 3\n0 1 0 4\n3 0 1 2 7\n3 0 2 3 7\n0 1\n", "ply");
  CHECK(a.positions.size() == 4);
  CHECK(a.positions[2] == glm::vec3(1, 1, 0));
  CHECK(a.triangles.size() == 2);

  for (bool big : {false, true}) {
    std::string s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
                    "element face 1\nproperty list uchar uint vertex_indices\nend_header\n";
    auto putBE = [&](auto v) {
      char b[sizeof v];
      std::memcpy(b, &v, sizeof v);
      if (big) std::reverse(b, b + sizeof v);
      s.append(b, sizeof v);
    };
    const double xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0.5};
    for (double d : xyz) putBE(d);
    putBE(std::uint8_t{3});
    for (std::uint32_t i : {0u, 1u, 2u}) putBE(i);
    const Mesh b = load(s, "ply");
    CHECK(b.positions.size() == 3);
    CHECK(b.positions[2] == glm::vec3(0, 1, 0.5F));
    CHECK(b.triangles.size() == 1);
  }
}

TEST_CASE("STL: ascii and binary, equal positions merged in order of first appearance", "[preprocess][io]") {
  const Mesh a =
      load("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
           "facet normal 0 0 1\n outer loop\n  vertex 1 0 0\n  vertex 1 1 0\n  vertex 0 1 0\n "
           "endloop\nendfacet\nendsolid t\n",
           "stl");
  CHECK(a.positions.size() == 4);
  CHECK(a.positions[3] == glm::vec3(1, 1, 0));
  REQUIRE(a.triangles.size() == 2);
  CHECK(a.triangles[1] == Triangle{1, 3, 2});
  // A binary file whose header starts with "solid" is still binary: its size says so.
  const Mesh b =
      load(binaryStl({{0, 0, 0, 1, 0, 0, 0, 1, 0}, {1, 0, 0, 1, 1, 0, -0.0F, 1, 0}}, "solid but binary"), "stl");
  CHECK(b.positions.size() == 4);
  CHECK(b.triangles[1] == Triangle{1, 3, 2});
}

TEST_CASE("Malformed files: one clear message each", "[preprocess][io][bad-input]") {
  struct Case {
    const char* name;
    std::string text;
    const char* ext;
    const char* expect;
  };
  std::string hugeValence = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n";
  const std::vector<Case> cases = {
      {"truncated vertices", "OFF\n4 1 0\n0 0 0\n1 0 0\n", "off",
       "test.off:4: expected 4 vertices, found the end of the file after 2"},
      {"truncated face", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "off",
       "test.off:6: expected 3 vertex indices on the line, found 2"},
      {"truncated faces", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "off",
       "expected 2 faces, found the end of the file after 1"},
      {"NaN coordinate", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", "off",
       "test.off:4: expected an x coordinate that is finite"},
      {"infinite coordinate", "OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n", "off",
       "test.off:4: expected a y coordinate that is finite"},
      {"float overflow", "OFF\n3 1 0\n0 0 0\n1e300 0 0\n0 1 0\n3 0 1 2\n", "off",
       "test.off:4: expected finite vertex coordinates (single precision)"},
      {"index out of range", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "off",
       "test.off:6: expected vertex indices in [0, 2], found 3"},
      {"negative index", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "off",
       "test.off:6: expected vertex indices in [0, 2], found -1"},
      {"negative count", "OFF\n-3 1 0\n", "off", "test.off:2: expected non-negative counts"},
      {"huge header count", "OFF\n2000000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "off",
       "test.off:2: the header claims 2000000000 vertices"},
      {"count overflow", "OFF\n99999999999999999999 1 0\n", "off", "test.off:2: a vertex count out of range"},
      {"face of 2", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "off",
       "test.off:6: expected a face of at least 3 vertices, found 2"},
      {"valence 1e9", hugeValence, "off", "test.off:6: expected 1000000000 vertex indices on the line, found 3"},
      {"text for a number", "OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", "off",
       "test.off:4: expected a y coordinate, found 'zero'"},
      {"text for an index", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 two\n", "off",
       "test.off:6: expected a vertex index (an integer), found 'two'"},
      {"wrong magic", "OFX\n3 1 0\n", "off", "test.off:1: expected the OFF magic"},
      {"empty file", "", "off", "expected the OFF magic"},
      {"header only", "OFF\n", "off", "expected the counts"},
      {"no faces", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "off", "test.off: expected at least one face, found none"},
      {"only degenerate", "OFF\n3 2 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n3 0 0 1\n", "off",
       "expected at least one non-degenerate face, found only 2 degenerate ones"},
      {"obj index 0", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "obj",
       "test.obj:4: expected a vertex index other than 0"},
      {"obj out of range", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "obj",
       "test.obj:4: expected vertex indices in [0, 2], found 3"},
      {"obj relative too far", "v 0 0 0\nf -1 -2 -3\n", "obj",
       "test.obj:2: expected a relative index within the 1 vertices"},
      {"obj missing coordinate", "v 0 0\n", "obj", "test.obj:1: expected a z coordinate, found the end of the line"},
      {"obj no faces", "v 0 0 0\n", "obj", "expected at least one face"},
      {"ply wrong magic", "plx\n", "ply", "test.ply:1: expected the PLY magic"},
      {"ply no end_header", "ply\nformat ascii 1.0\nelement vertex 1\n", "ply", "expected 'end_header'"},
      {"ply bad type", "ply\nformat ascii 1.0\nelement vertex 1\nproperty flaot x\nend_header\n", "ply",
       "test.ply:4: expected a property type"},
      {"ply no xyz",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nelement face 0\nproperty list uchar int "
       "vertex_indices\nend_header\n0\n",
       "ply", "expected a 'vertex' element with properties x, y and z"},
      {"ply huge count",
       "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\nproperty float y\nproperty "
       "float z\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0123456789",
       "ply", "element counts need at least 24000000001 bytes of data"},
      {"ply truncated binary",
       std::string("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float "
                   "y\nproperty float z\n"
                   "element face 1\nproperty list uchar int vertex_indices\nend_header\n") +
           std::string(36, '\0') + "\x03" + std::string(4, '\0'),
       "ply", "element 'face' 0: a list of 3 values does not fit in the remaining data"},
      {"ply truncated ascii",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n",
       "ply", "test.ply:13: expected a list of 3 values on the line"},
      {"ply ascii NaN",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n",
       "ply", "test.ply:11: expected a finite number, found 'nan'"},
      {"stl neither", "garbage that is not an stl file", "stl", "expected an ASCII STL beginning with 'solid'"},
      {"stl ascii truncated", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n", "stl",
       "test.stl:5: expected 'vertex' or 'endloop', found the end of the file"},
      {"stl binary wrong size", binaryStl({{0, 0, 0, 1, 0, 0, 0, 1, 0}}) + "x", "stl",
       "expected a binary STL of 84 + 50 x 1 = 134 bytes, the file has 135"},
      {"stl binary NaN", binaryStl({{0, 0, 0, std::numeric_limits<float>::quiet_NaN(), 0, 0, 0, 1, 0}}), "stl",
       "facet 0: expected finite vertex coordinates"},
      {"unknown extension", "OFF\n", "xyz", "expected a mesh file ending in .off, .obj, .ply or .stl"},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    CHECK_THAT(errorOf(c.text, c.ext), Contains(c.expect));
  }
}

TEST_CASE("Random bytes never crash a reader, and fail with a message", "[preprocess][io][bad-input]") {
  std::mt19937_64 rng(12345); // raw 64-bit output: the same bytes on every standard library
  for (int trial = 0; trial < 200; ++trial) {
    std::string bytes(static_cast<std::size_t>(rng() % 4096), '\0');
    for (char& c : bytes) c = static_cast<char>(rng() & 0xff);
    for (const char* ext : {"off", "obj", "ply", "stl"}) {
      INFO(ext << " trial " << trial);
      CHECK_THROWS_AS(load(bytes, ext), nprt::FileError);
    }
  }
}

TEST_CASE("A file that cannot be opened, and a name that is not found", "[preprocess][io][bad-input]") {
  CHECK_THROWS_WITH(readMesh("/nonexistent/x.off"), Contains("/nonexistent/x.off: cannot open"));
  CHECK_THROWS_WITH(resolveMesh("no-such-mesh-name"), Contains("no mesh of that name in NPRT_MODEL_PATH"));
}
