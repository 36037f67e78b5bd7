#pragma once
// Scenes for the cross-check tests: the shared meshes from 8 views, and random triangle soups.

#include "nprt/preprocess/mesh_io.hpp"
#include "nprt/shading/scene.hpp"
#include "raster_support.hpp"
#include "test_support.hpp"

#include <map>

namespace nprt::test {

/// Each shared mesh read once per test process.
inline const preprocess::Mesh& sharedMesh(const std::string& name) {
  static std::map<std::string, preprocess::Mesh> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, preprocess::readMesh(sharedMeshes() / (name + ".off"))).first;
  return it->second;
}

/// Eight views around and above/below the model.
inline std::vector<std::pair<float, float>> eightViews() {
  return {{0, 0}, {45, 20}, {90, 10}, {135, -15}, {180, 35}, {225, 0}, {270, -40}, {315, 60}};
}

inline shading::Scene meshScene(const std::string& mesh, shading::Style style, std::pair<float, float> view, int w,
                                int h) {
  shading::SceneOptions o;
  o.width = w, o.height = h;
  o.style = style;
  o.camera.azimuthDeg = view.first, o.camera.elevationDeg = view.second;
  o.camera.up = mesh == "horse" ? shading::UpAxis::Z : shading::UpAxis::Y;
  return shading::makeScene(sharedMesh(mesh), o);
}

/// A soup of random triangles in the unit sphere: overlapping, intersecting, sub-pixel to large.
inline shading::Scene soupScene(std::uint64_t seed, shading::Style style, int w, int h, std::size_t triangles) {
  Rng rng{seed};
  preprocess::Mesh m;
  for (std::size_t t = 0; t < triangles; ++t) {
    const glm::vec3 c(rng.uniform(-0.8, 0.8), rng.uniform(-0.8, 0.8), rng.uniform(-0.8, 0.8));
    const double r = std::pow(10.0, rng.uniform(-2.5, -0.5));
    for (int k = 0; k < 3; ++k)
      m.positions.push_back(c + glm::vec3(rng.uniform(-r, r), rng.uniform(-r, r), rng.uniform(-r, r)));
    const auto i = static_cast<preprocess::Index>(3 * t);
    m.triangles.push_back({i, i + 1, i + 2});
  }
  shading::SceneOptions o;
  o.width = w, o.height = h;
  o.style = style;
  o.camera.azimuthDeg = 30, o.camera.elevationDeg = 20;
  return shading::makeScene(m, o);
}

} // namespace nprt::test
