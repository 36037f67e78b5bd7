// Reliability: inputs found by fuzzing and by reading the readers as an attacker would. Each case
// here failed before its fix (a heap read out of bounds under ASan, undefined behaviour under
// UBSan, an unbounded loop, or a wrong answer) and must now give one clear error, fast.

#include "nprt/preprocess/error.hpp"
#include "nprt/preprocess/mesh_io.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cstring>
#include <string>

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
