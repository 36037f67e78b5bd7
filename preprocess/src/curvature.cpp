// What every estimator shares: the estimator registry (by name), the starting point (normals,
// tangent frames, every vertex invalid) and the one place where an estimate is checked and stored
// under the conventions of CURVATURE.md.

#include "nprt/preprocess/curvature.hpp"

#include "nprt/core/error.hpp"

#include <glm/glm.hpp>

#include <cmath>
#include <string>

namespace nprt::preprocess {

const std::vector<EstimatorInfo>& estimators() {
  using O = EstimatorOptions;
  using G = MeshGeometry;
  static const std::vector<EstimatorInfo> table = {
      // name, function, rings, degree, default normals (CURVATURE.md: area for Taubin, the report's
      // choice; Max 1999 for the others, much better on irregular meshes)
      {"taubin1995", [](G& g, const O& o) { return taubin1995(g, o.normals); }, false, false, NormalWeighting::Area},
      {"rusinkiewicz2004", [](G& g, const O& o) { return rusinkiewicz2004(g, o.normals); }},
      {"meyer2003", [](G& g, const O& o) { return meyer2003(g, o.normals); }},
      {"quadric", [](G& g, const O& o) { return quadricFit(g, o.rings, o.normals); }, true},
      {"cgal-jet", [](G& g, const O& o) { return cgalJetFitting(g, o.degree, o.rings, o.normals); }, true, true},
      {"normal-cycle", [](G& g, const O& o) { return normalCycle(g, o.rings, o.normals); }, true},
  };
  return table;
}

const EstimatorInfo& estimatorInfo(std::string_view name) {
  for (const EstimatorInfo& e : estimators())
    if (e.name == name) return e;
  std::string names;
  for (const EstimatorInfo& e : estimators()) names.append(names.empty() ? "" : ", ").append(e.name);
  throw Error(std::string("expected an estimator (").append(names).append("), found '").append(name) + "'");
}

const std::vector<std::string_view>& estimatorNames() {
  static const std::vector<std::string_view> names = [] {
    std::vector<std::string_view> n;
    for (const EstimatorInfo& e : estimators()) n.push_back(e.name);
    return n;
  }();
  return names;
}

NormalWeighting defaultNormalWeighting(std::string_view estimator) {
  for (const EstimatorInfo& e : estimators())
    if (e.name == estimator) return e.defaultNormals;
  return NormalWeighting::Max1999;
}

Curvature estimateCurvature(std::string_view estimator, MeshGeometry& geometry, const EstimatorOptions& o) {
  if (o.rings < 1 || o.rings > 8) throw Error("expected rings in 1..8, found " + std::to_string(o.rings));
  if (o.degree < 2 || o.degree > 4) throw Error("expected a jet degree in 2..4, found " + std::to_string(o.degree));
  return estimatorInfo(estimator).estimate(geometry, o);
}

bool storeEstimate(Curvature& c, std::size_t i, double k1, double k2, const glm::dvec3& d1) {
  const double len = glm::length(d1);
  if (!std::isfinite(k1) || !std::isfinite(k2) || !(len > 0) || !std::isfinite(len)) return false;
  c.k1[i] = static_cast<float>(k1), c.k2[i] = static_cast<float>(k2);
  c.t1[i] = glm::vec3(d1 / len);
  c.t2[i] = glm::cross(c.normal[i], c.t1[i]);
  c.valid[i] = 1;
  return true;
}

bool storeEstimate(Curvature& c, std::size_t i, double k1, double k2, const glm::dvec3& d1, const glm::vec3& normal) {
  if (!std::isfinite(normal.x) || !std::isfinite(normal.y) || !std::isfinite(normal.z)) return false;
  const glm::vec3 vertexNormal = c.normal[i];
  c.normal[i] = normal;
  if (storeEstimate(c, i, k1, k2, d1)) return true;
  c.normal[i] = vertexNormal; // invalid: the vertex normal and its frame stay
  return false;
}

Curvature unestimated(MeshGeometry& geometry, NormalWeighting weighting) {
  const std::size_t nv = geometry.vertexCount();
  Curvature c;
  c.normal = geometry.vertexNormals(weighting);
  c.k1.assign(nv, 0.0F), c.k2.assign(nv, 0.0F), c.t1.resize(nv), c.t2.resize(nv), c.valid.assign(nv, 0);
  for (std::size_t i = 0; i < nv; ++i) tangentFrame(c.normal[i], c.t1[i], c.t2[i]);
  return c;
}

void tangentFrame(const glm::vec3& n, glm::vec3& t1, glm::vec3& t2) {
  // The axis least aligned with n, projected: never degenerate for a unit n.
  const glm::vec3 a =
      std::abs(n.x) < 0.57F ? glm::vec3(1, 0, 0) : (std::abs(n.y) < 0.57F ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1));
  t1 = glm::normalize(a - glm::dot(a, n) * n);
  t2 = glm::cross(n, t1);
}

} // namespace nprt::preprocess
