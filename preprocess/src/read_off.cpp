// OFF (Geomview): "OFF" magic, "V F E" counts, V lines "x y z [colour...]", F lines
// "n i0 ... in-1 [colour...]". Each vertex and face is read from one line; trailing values (colours)
// are ignored; '#' starts a comment. The edge count E is read and ignored, as readers do.

#include "mesh_builder.hpp"
#include "readers.hpp"
#include "text_lines.hpp"

#include <vector>

namespace nprt::preprocess::detail {

namespace {
bool isOffMagic(std::string_view t) {
  // [ST][C][N]OFF: texture coordinates, colours and normals change only what follows x y z on a
  // vertex line, which we ignore. nOFF (other dimensions) and 4OFF (homogeneous) are not 3D.
  if (t.size() < 3 || t.substr(t.size() - 3) != "OFF") return false;
  std::string_view prefix = t.substr(0, t.size() - 3);
  for (std::string_view p : {"", "C", "N", "CN", "ST", "STC", "STN", "STCN"})
    if (prefix == p) return true;
  return false;
}
} // namespace

Mesh readOff(std::string_view bytes, const std::string& file) {
  TextLines in(bytes, file, /*hashComments=*/true);
  if (!in.next() || !isOffMagic(in.tokens()[0])) in.fail("expected the OFF magic 'OFF' at the start of the file");
  std::size_t first = 1; // the counts may follow the magic on the same line
  if (in.tokens().size() == 1) {
    if (!in.next()) in.fail("expected the counts 'vertices faces edges', found the end of the file");
    first = 0;
  }
  if (in.tokens().size() - first < 2) in.fail("expected the counts 'vertices faces edges'");
  const std::int64_t nv = in.integer(first, "a vertex count");
  const std::int64_t nf = in.integer(first + 1, "a face count");
  if (in.tokens().size() - first >= 3) (void)in.integer(first + 2, "an edge count");
  if (nv < 0 || nf < 0) in.fail("expected non-negative counts");
  // Nothing is reserved from the counts, so memory stays bounded by the file's size anyway; this
  // only says early and clearly that the counts are impossible (every line takes 2 bytes or more).
  const std::size_t room = in.remaining() + 1;
  if ((static_cast<double>(nv) + static_cast<double>(nf)) * 2 > static_cast<double>(room)) // no int64 overflow
    in.fail("the header claims " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
            " faces, more than the remaining " + std::to_string(room) + " bytes can hold");

  MeshBuilder mesh(file);
  for (std::int64_t v = 0; v < nv; ++v) {
    if (!in.next())
      in.fail("expected " + std::to_string(nv) + " vertices, found the end of the file after " + std::to_string(v));
    mesh.vertex(in.real(0, "an x coordinate"), in.real(1, "a y coordinate"), in.real(2, "a z coordinate"), in.line());
  }
  std::vector<std::int64_t> indices;
  for (std::int64_t f = 0; f < nf; ++f) {
    if (!in.next())
      in.fail("expected " + std::to_string(nf) + " faces, found the end of the file after " + std::to_string(f));
    const std::int64_t n = in.integer(0, "a face's vertex count");
    if (n < 3) in.fail("expected a face of at least 3 vertices, found " + std::to_string(n));
    if (static_cast<std::size_t>(n) > in.tokens().size() - 1)
      in.fail("expected " + std::to_string(n) + " vertex indices on the line, found " +
              std::to_string(in.tokens().size() - 1));
    indices.resize(static_cast<std::size_t>(n));
    for (std::size_t k = 0; k < indices.size(); ++k) indices[k] = in.integer(k + 1, "a vertex index");
    mesh.polygon(indices, in.line());
  }
  return mesh.finish();
}

} // namespace nprt::preprocess::detail
