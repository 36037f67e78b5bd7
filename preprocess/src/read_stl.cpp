// STL: binary (80-byte header, uint32 count N, N records of 12 floats + uint16, 84 + 50 N bytes in
// all) or ASCII ("solid", then "facet normal ... outer loop vertex x y z ... endloop endfacet",
// "endsolid"). A file whose size is exactly 84 + 50 N is binary, whatever its first bytes say (many
// binary exporters begin the header with "solid"). STL stores no shared vertices: exactly equal
// positions are merged, in order of first appearance, so that connectivity exists. The facet
// normals are ignored: the winding defines the front face, as in GL.

#include "mesh_builder.hpp"
#include "readers.hpp"
#include "text_lines.hpp"

#include <cstring>
#include <unordered_map>

namespace nprt::preprocess::detail {

namespace {

struct Welder {
  std::unordered_map<std::uint64_t, std::vector<Index>> buckets;
  std::vector<glm::vec3> seen;

  std::int64_t index(MeshBuilder& mesh, float x, float y, float z, std::size_t line) {
    // -0 and +0 are the same point.
    glm::vec3 p(x + 0.0F, y + 0.0F, z + 0.0F);
    std::uint32_t b[3];
    std::memcpy(b, &p, sizeof b);
    const std::uint64_t h =
        (std::uint64_t{b[0]} * 0x9E3779B97F4A7C15ULL) ^ (std::uint64_t{b[1]} * 0xC2B2AE3D27D4EB4FULL) ^ b[2];
    auto& bucket = buckets[h];
    for (Index i : bucket)
      if (seen[i] == p) return i;
    mesh.vertex(p.x, p.y, p.z, line);
    seen.push_back(p);
    bucket.push_back(static_cast<Index>(seen.size() - 1));
    return static_cast<std::int64_t>(seen.size() - 1);
  }
};

Mesh readBinary(std::string_view bytes, const std::string& file, std::uint32_t n) {
  MeshBuilder mesh(file);
  Welder weld;
  std::int64_t tri[3];
  for (std::uint32_t f = 0; f < n; ++f) {
    const char* rec = bytes.data() + 84 + std::size_t{f} * 50;
    for (int c = 0; c < 3; ++c) {
      float v[3];
      std::memcpy(v, rec + 12 + 12 * c, sizeof v); // STL is little-endian, as is every target here
      if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
        throw FileError(file, 0, "facet " + std::to_string(f) + ": expected finite vertex coordinates");
      tri[c] = weld.index(mesh, v[0], v[1], v[2], 0);
    }
    mesh.polygon(tri, 0);
  }
  return mesh.finish();
}

Mesh readAscii(std::string_view bytes, const std::string& file) {
  TextLines in(bytes, file, /*hashComments=*/false);
  MeshBuilder mesh(file);
  Welder weld;
  std::vector<std::int64_t> loop;
  auto expect = [&](std::string_view kw) {
    if (!in.next()) in.fail("expected '" + std::string(kw) + "', found the end of the file");
    if (in.tokens()[0] != kw)
      in.fail("expected '" + std::string(kw) + "', found '" + std::string(in.tokens()[0]) + "'");
  };
  expect("solid");
  for (;;) {
    if (!in.next()) in.fail("expected 'facet' or 'endsolid', found the end of the file");
    std::string_view kw = in.tokens()[0];
    if (kw == "endsolid") {
      if (!in.next()) break; // another solid may follow
      if (in.tokens()[0] != "solid") in.fail("expected 'solid' or the end of the file");
      continue;
    }
    if (kw != "facet") in.fail("expected 'facet' or 'endsolid', found '" + std::string(kw) + "'");
    expect("outer");
    loop.clear();
    std::size_t line = in.line();
    for (;;) {
      if (!in.next()) in.fail("expected 'vertex' or 'endloop', found the end of the file");
      if (in.tokens()[0] == "endloop") break;
      if (in.tokens()[0] != "vertex")
        in.fail("expected 'vertex' or 'endloop', found '" + std::string(in.tokens()[0]) + "'");
      const double x = in.real(1, "an x coordinate"), y = in.real(2, "a y coordinate"),
                   z = in.real(3, "a z coordinate");
      loop.push_back(weld.index(mesh, static_cast<float>(x), static_cast<float>(y), static_cast<float>(z), in.line()));
      line = in.line();
    }
    mesh.polygon(loop, line);
    expect("endfacet");
  }
  return mesh.finish();
}

} // namespace

Mesh readStl(std::string_view bytes, const std::string& file) {
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (bytes.size() == 84 + std::uint64_t{n} * 50) return readBinary(bytes, file, n);
  }
  std::size_t i = 0;
  while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
  if (bytes.substr(i, 5) == "solid") return readAscii(bytes, file);
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    throw FileError(file, 0,
                    "expected a binary STL of 84 + 50 x " + std::to_string(n) + " = " +
                        std::to_string(84 + std::uint64_t{n} * 50) + " bytes, the file has " +
                        std::to_string(bytes.size()) + " (or an ASCII STL beginning with 'solid')");
  }
  throw FileError(file, 0, "expected an ASCII STL beginning with 'solid' or a binary STL of at least 84 bytes");
}

} // namespace nprt::preprocess::detail
