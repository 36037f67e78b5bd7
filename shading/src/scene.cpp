#include "nprt/shading/scene.hpp"

#include "nprt/preprocess/error.hpp"
#include "nprt/preprocess/mesh.hpp"
#include "nprt/preprocess/normals.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace nprt::shading {

Style parseStyle(std::string_view name) {
  for (Style s : {Style::Normals, Style::Depth, Style::PrimitiveId, Style::Flat, Style::ThreeTone})
    if (styleName(s) == name) return s;
  throw Error("expected a style normals, depth, primid, flat or three-tone, found '" + std::string(name) + "'");
}

std::string_view styleName(Style s) {
  switch (s) {
  case Style::Normals: return "normals";
  case Style::Depth: return "depth";
  case Style::PrimitiveId: return "primid";
  case Style::Flat: return "flat";
  case Style::ThreeTone: return "three-tone";
  }
  return "?";
}

Scene makeScene(const preprocess::Mesh& mesh, const SceneOptions& o) {
  Scene s;
  s.width = o.width;
  s.height = o.height;
  s.positions = preprocess::applyNormalisation(mesh.positions, preprocess::unitSphereNormalisation(mesh.positions));
  s.normals = preprocess::vertexNormals(s.positions, mesh.triangles, preprocess::NormalWeighting::Area);
  s.indices.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles) s.indices.insert(s.indices.end(), t.begin(), t.end());
  s.camera = orbitCamera(o.camera, static_cast<float>(o.width) / static_cast<float>(o.height));
  s.style = o.style;
  s.state.cull = o.cull;
  const bool npr = o.style == Style::ThreeTone;
  s.background = npr ? glm::vec4(1.0F) : glm::vec4(0.0F);
  s.diffuse = o.diffuse;
  // The light: a point far out in the given direction from the eye's line of sight, in eye space.
  const float az = glm::radians(o.lightAzimuthDeg), el = glm::radians(o.lightElevationDeg);
  s.lightEye = 100.0F * glm::vec3(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
  return s;
}

} // namespace nprt::shading
