// Wavefront OBJ: "v x y z [w]" and "f a b c ..." where each corner is "i", "i/t", "i//n" or "i/t/n";
// indices are 1-based, negative ones count back from the last vertex defined so far (the OBJ
// specification's relative indices). Other statements (vt, vn, g, o, s, usemtl, mtllib, l, p) are
// ignored. Positive indices may refer to vertices defined later, so faces are checked at the end.

#include "mesh_builder.hpp"
#include "readers.hpp"
#include "text_lines.hpp"

#include <charconv>
#include <vector>

namespace nprt::preprocess::detail {

Mesh readObj(std::string_view bytes, const std::string& file) {
  TextLines in(bytes, file, /*hashComments=*/true);
  MeshBuilder mesh(file);
  struct Face {
    std::size_t line;
    std::size_t begin, end;
  };
  std::vector<Face> faces;
  std::vector<std::int64_t> corners;
  while (in.next()) {
    const std::string_view kw = in.tokens()[0];
    if (kw == "v") {
      mesh.vertex(in.real(1, "an x coordinate"), in.real(2, "a y coordinate"), in.real(3, "a z coordinate"), in.line());
    } else if (kw == "f") {
      if (in.tokens().size() < 4)
        in.fail("expected a face of at least 3 vertices, found " + std::to_string(in.tokens().size() - 1));
      Face f{in.line(), corners.size(), 0};
      for (std::size_t k = 1; k < in.tokens().size(); ++k) {
        std::string_view t = in.tokens()[k];
        t = t.substr(0, t.find('/'));
        std::int64_t i = 0;
        auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), i);
        if (ec != std::errc() || p != t.data() + t.size() || t.empty())
          in.fail("expected a vertex index, found '" + std::string(in.tokens()[k]) + "'");
        if (i == 0) in.fail("expected a vertex index other than 0 (OBJ indices start at 1)");
        // Relative indices resolve against the vertices read so far; positive ones are 1-based.
        corners.push_back(i < 0 ? static_cast<std::int64_t>(mesh.vertexCount()) + i : i - 1);
        if (i < 0 && corners.back() < 0)
          in.fail("expected a relative index within the " + std::to_string(mesh.vertexCount()) +
                  " vertices read so far, found " + std::to_string(i));
      }
      f.end = corners.size();
      faces.push_back(f);
    }
  }
  for (const Face& f : faces) mesh.polygon(std::span(corners).subspan(f.begin, f.end - f.begin), f.line);
  return mesh.finish();
}

} // namespace nprt::preprocess::detail
