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
  using P = std::vector<glm::vec3>;
  using T = std::vector<Triangle>;
  static const std::vector<EstimatorInfo> table = {
      // name, function, rings, degree, default normals (CURVATURE.md: area for Taubin, the report's
      // choice; Max 1999 for the others, much better on irregular meshes)
      {"taubin1995", [](const P& p, const T& t, const O& o) { return taubin1995(p, t, o.normals); }, false, false,
       NormalWeighting::Area},
      {"rusinkiewicz2004", [](const P& p, const T& t, const O& o) { return rusinkiewicz2004(p, t, o.normals); }},
      {"meyer2003", [](const P& p, const T& t, const O& o) { return meyer2003(p, t, o.normals); }},
      {"quadric", [](const P& p, const T& t, const O& o) { return quadricFit(p, t, o.rings, o.normals); }, true},
      {"cgal-jet",
       [](const P& p, const T& t, const O& o) { return cgalJetFitting(p, t, o.degree, o.rings, o.normals); }, true,
       true},
      {"normal-cycle", [](const P& p, const T& t, const O& o) { return normalCycle(p, t, o.rings, o.normals); }, true},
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

Curvature estimateCurvature(std::string_view estimator, const std::vector<glm::vec3>& positions,
                            const std::vector<Triangle>& triangles, const EstimatorOptions& o) {
  if (o.rings < 1 || o.rings > 8) throw Error("expected rings in 1..8, found " + std::to_string(o.rings));
  if (o.degree < 2 || o.degree > 4) throw Error("expected a jet degree in 2..4, found " + std::to_string(o.degree));
  return estimatorInfo(estimator).estimate(positions, triangles, o);
}

VertexTriangles vertexTriangles(std::size_t vertexCount, const std::vector<Triangle>& triangles) {
  VertexTriangles vt;
  vt.offsets.assign(vertexCount + 1, 0);
  for (const Triangle& t : triangles)
    for (Index v : t) ++vt.offsets[v + 1];
  for (std::size_t v = 0; v < vertexCount; ++v) vt.offsets[v + 1] += vt.offsets[v];
  vt.items.resize(vt.offsets[vertexCount]);
  std::vector<Index> fill(vt.offsets.begin(), vt.offsets.end() - 1);
  for (Index f = 0; f < triangles.size(); ++f)
    for (Index v : triangles[f]) vt.items[fill[v]++] = f;
  return vt;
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

Curvature unestimated(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                      NormalWeighting weighting) {
  const std::size_t nv = positions.size();
  Curvature c;
  c.normal = vertexNormals(positions, triangles, weighting);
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
