// Line extraction (see lines.hpp). Every curve through faces is a zero set of a per-vertex
// quantity f, interpolated linearly along the edges: a face whose corners differ in the sign of f
// holds one segment between the crossings on two of its edges. A crossing is computed from the
// edge's two vertices in index order, so the two faces of an edge put it at the same point, bit
// for bit, and chaining can join them by key. A test quantity (kr for contours, Dw kr for
// suggestive contours, |km| for ridges) interpolated the same way clips the segment to where it is
// positive, as rtsc's draw_isolines does with its test; rtsc fades lines near the threshold,
// nprt draws them solid up to it.

#include "nprt/preprocess/lines.hpp"

#include "nprt/core/error.hpp"
#include "nprt/core/parallel.hpp"
#include "nprt/preprocess/curvature_derivatives.hpp"
#include "nprt/preprocess/geometry.hpp"
#include "nprt/preprocess/symmetric2.hpp"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>

namespace nprt::preprocess {

namespace {
constexpr auto kNames = namesOf(LineType{});

// Keys: 2 bits of kind, 62 of payload.
enum KeyKind : std::uint64_t { kVertex = 0, kEdge = 1, kFace = 2, kClip = 3 };
std::uint64_t key(KeyKind kind, std::uint64_t payload) { return kind << 62 | payload; }
std::uint64_t edgeKey(Index a, Index b) {
  const std::uint64_t lo = std::min(a, b), hi = std::max(a, b);
  return key(kEdge, lo << 31 | hi);
}

/// Where f crosses zero on the edge (a, b): from the lower index, so both faces agree.
struct Crossing {
  glm::vec3 p;
  float w; ///< weight of the higher-index vertex
  Index lo, hi;
};
Crossing cross(const std::vector<glm::vec3>& pos, Index a, Index b, float fa, float fb) {
  if (b < a) std::swap(a, b), std::swap(fa, fb);
  const float w = fa / (fa - fb);
  return {pos[a] + w * (pos[b] - pos[a]), w, a, b};
}
float lerp(float x, float y, float w) { return x + w * (y - x); }

/// The part of [0, 1] where the linear function from s0 to s1 is positive, intersected into [t0, t1].
void clipPositive(float s0, float s1, float& t0, float& t1) {
  if (s0 > 0 && s1 > 0) return;
  if (!(s0 > 0) && !(s1 > 0)) {
    t1 = t0 - 1; // empty
    return;
  }
  const float z = s0 / (s0 - s1);
  if (s0 > 0)
    t1 = std::min(t1, z);
  else
    t0 = std::max(t0, z);
}

/// Appends the segment p -> q with its keys, clipped to [t0, t1] of it; a clipped end gets a key of
/// its own (face * 8 + slot: unique).
void emit(LineSegments& out, LineType type, glm::vec3 p, glm::vec3 q, std::uint64_t kp, std::uint64_t kq, float t0,
          float t1, Index face, unsigned slot) {
  if (!(t1 > t0)) return;
  const glm::vec3 d = q - p;
  const glm::vec3 a = t0 > 0 ? p + t0 * d : p, b = t1 < 1 ? p + t1 * d : q;
  out.points.push_back(a), out.points.push_back(b);
  out.types.push_back(type);
  out.ends.push_back({t0 > 0 ? key(kClip, std::uint64_t{face} * 8 + slot) : kp,
                      t1 < 1 ? key(kClip, std::uint64_t{face} * 8 + slot + 1) : kq});
}

/// Where a derivative e vanishes on the edge (a, b), as rtsc places it (weights |e|, since e's
/// sign is the direction's, not the quantity's), from the lower index; `value` interpolated
/// there (its magnitude) into `vp`. Returns the edge's key.
std::uint64_t extremumCrossing(const std::vector<glm::vec3>& pos, Index a, Index b, const std::vector<float>& e,
                               const std::vector<float>& value, glm::vec3& p, float& vp) {
  if (b < a) std::swap(a, b);
  const float ea = std::abs(e[a]), eb = std::abs(e[b]);
  const float w = ea + eb > 0 ? ea / (ea + eb) : 0.5F;
  p = pos[a] + w * (pos[b] - pos[a]);
  vp = std::abs(lerp(value[a], value[b], w));
  return edgeKey(a, b);
}

/// Per face in parallel, in fixed chunks whose outputs are joined in order.
template <class Body> void forFaces(std::size_t faces, LineSegments& out, const Body& body) {
  constexpr std::size_t kChunk = 8192;
  const std::size_t chunks = (faces + kChunk - 1) / kChunk;
  std::vector<LineSegments> parts(chunks);
  parallel::forRange<std::size_t>(0, chunks, 1, [&](const auto& r) {
    for (std::size_t c = r.begin(); c != r.end(); ++c)
      for (std::size_t f = c * kChunk; f < std::min(faces, (c + 1) * kChunk); ++f)
        body(static_cast<Index>(f), parts[c]);
  });
  for (const LineSegments& p : parts) out.append(p);
}

/// The zero set of f in face `face` (corners t), clipped where both tests are positive (a test
/// that is null is not applied).
void isolineInFace(const LineMesh& m, Index face, LineType type, const std::vector<float>& f,
                   const std::vector<float>* test1, const std::vector<float>* test2, LineSegments& out) {
  const Triangle& t = m.triangles[face];
  const bool neg[3] = {f[t[0]] < 0, f[t[1]] < 0, f[t[2]] < 0};
  if (neg[0] == neg[1] && neg[1] == neg[2]) return;
  Crossing c[2];
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const Index a = t[i], b = t[(i + 1) % 3];
    if (neg[i] != neg[(i + 1) % 3]) c[n++] = cross(m.positions, a, b, f[a], f[b]);
  }
  float t0 = 0, t1 = 1;
  for (const std::vector<float>* test : {test1, test2})
    if (test)
      clipPositive(lerp((*test)[c[0].lo], (*test)[c[0].hi], c[0].w), lerp((*test)[c[1].lo], (*test)[c[1].hi], c[1].w),
                   t0, t1);
  emit(out, type, c[0].p, c[1].p, edgeKey(c[0].lo, c[0].hi), edgeKey(c[1].lo, c[1].hi), t0, t1, face, 0);
}

} // namespace

std::string_view lineTypeName(LineType t) { return kNames[static_cast<int>(t)]; }

const std::vector<std::string_view>& lineTypeNames() {
  static const std::vector<std::string_view> names(kNames.begin(), kNames.end());
  return names;
}

std::optional<LineType> findLineType(std::string_view name) {
  for (int i = 0; i < kLineTypeCount; ++i)
    if (kNames[i] == name) return static_cast<LineType>(i);
  return std::nullopt;
}

bool LineTypeSet::needsCurvature() const {
  for (int t = 0; t < kLineTypeCount; ++t)
    if (has(static_cast<LineType>(t)) && throughFaces(static_cast<LineType>(t))) return true;
  return false;
}

void LineSegments::append(const LineSegments& o) {
  points.insert(points.end(), o.points.begin(), o.points.end());
  types.insert(types.end(), o.types.begin(), o.types.end());
  ends.insert(ends.end(), o.ends.begin(), o.ends.end());
}

void checkThresholds(const LineThresholds& t) {
  if (!(std::isfinite(t.suggestive) && t.suggestive >= 0))
    throw Error("suggestive contour threshold: expected a finite number >= 0");
  if (!(std::isfinite(t.ridge) && t.ridge >= 0)) throw Error("ridge threshold: expected a finite number >= 0");
  if (!(std::isfinite(t.apparent) && t.apparent >= 0))
    throw Error("apparent ridge threshold: expected a finite number >= 0");
  if (!(t.creaseDegrees >= 0 && t.creaseDegrees <= 180)) throw Error("crease angle: expected degrees in [0, 180]");
}

float medianEdgeLength(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles) {
  if (triangles.empty()) return 0.0F;
  std::vector<float> sq(3 * triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const glm::vec3 d = positions[triangles[f][(k + 1) % 3]] - positions[triangles[f][k]];
      sq[3 * f + k] = glm::dot(d, d);
    }
  auto mid = sq.begin() + static_cast<std::ptrdiff_t>(sq.size() / 2);
  std::nth_element(sq.begin(), mid, sq.end());
  return std::sqrt(*mid);
}

bool needsFeatureEdges(LineTypeSet types) {
  return types.has(LineType::Silhouette) || types.has(LineType::Boundary) || types.has(LineType::Crease);
}

LineMesh makeLineMesh(const std::vector<glm::vec3>& positions, const std::vector<Triangle>& triangles,
                      LineTypeSet types, const LineThresholds& thresholds, const FeatureEdges* edges) {
  checkThresholds(thresholds);
  LineMesh m;
  m.positions = positions;
  m.triangles = triangles;
  m.types = types;
  m.thresholds = thresholds;
  MeshGeometry g(m.positions, m.triangles);
  if (needsFeatureEdges(types)) m.edges = edges ? *edges : featureEdges(g, thresholds.creaseDegrees);
  if (types.needsCurvature()) {
    m.curvature = rusinkiewicz2004(g, NormalWeighting::Max1999);
    m.derivatives = curvatureDerivatives(g, m.curvature);
    m.featureSize = medianEdgeLength(m.positions, m.triangles);
  }
  if (types.has(LineType::ApparentRidge)) m.vertexFaces = g.vertexTriangles();
  if (types.has(LineType::Ridge) || types.has(LineType::Valley)) m.ridges = ridgesAndValleys(m);
  return m;
}

LineSegments ridgesAndValleys(const LineMesh& m) {
  LineSegments out;
  if (m.curvature.k1.empty()) return out;
  const float thresh = m.featureSize > 0 ? m.thresholds.ridge / m.featureSize : 0.0F;
  const Curvature& c = m.curvature;
  // Per vertex, rtsc's convention: km the principal curvature of larger magnitude, tm its
  // direction, em = dkm/dtm.
  const std::size_t nv = m.positions.size();
  std::vector<float> km(nv), em(nv);
  std::vector<glm::vec3> tm(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    const bool first = std::abs(c.k1[i]) >= std::abs(c.k2[i]);
    km[i] = first ? c.k1[i] : c.k2[i];
    tm[i] = first ? c.t1[i] : c.t2[i];
    em[i] = first ? m.derivatives[i][0] : m.derivatives[i][3];
  }
  for (const LineType type : {LineType::Ridge, LineType::Valley}) {
    if (!m.types.has(type)) continue;
    const float sign = type == LineType::Ridge ? 1.0F : -1.0F;
    forFaces(m.triangles.size(), out, [&](Index face, LineSegments& part) {
      const Triangle& t = m.triangles[face];
      for (int k = 0; k < 3; ++k)
        if (!c.valid[t[k]] || !(sign * km[t[k]] > 0)) return;
      // The directions in which km grows (ridges) or falls (valleys): a zero crossing of em on
      // an edge where they point against each other (Ohtake et al. 2004's test, as rtsc has it).
      glm::vec3 g[3];
      for (int k = 0; k < 3; ++k) g[k] = sign * em[t[k]] * tm[t[k]];
      bool z[3]; // z[k]: a crossing on the edge (t[k], t[k + 1])
      for (int k = 0; k < 3; ++k) {
        const int j = (k + 1) % 3;
        const glm::vec3 e = m.positions[t[j]] - m.positions[t[k]];
        // The right flavour of extremum: km rises towards the crossing from both sides.
        z[k] = glm::dot(g[k], g[j]) <= 0 && (glm::dot(g[k], e) >= 0 || glm::dot(g[j], e) <= 0);
      }
      if (z[0] + z[1] + z[2] < 2) return;
      auto crossing = [&](int k, glm::vec3& p, float& kp) {
        return extremumCrossing(m.positions, t[k], t[(k + 1) % 3], em, km, p, kp);
      };
      if (z[0] + z[1] + z[2] == 2) {
        const int first = !z[0] ? 1 : 0, second = !z[2] ? 1 : 2; // the two edges with crossings
        glm::vec3 p, q;
        float kp, kq;
        const std::uint64_t a = crossing(first, p, kp), b = crossing(second, q, kq);
        float t0 = 0, t1 = 1;
        clipPositive(kp - thresh, kq - thresh, t0, t1);
        emit(part, type, p, q, a, b, t0, t1, face, 0);
        return;
      }
      // All three edges: each crossing joined to the face's centre (rtsc).
      const glm::vec3 centre = (m.positions[t[0]] + m.positions[t[1]] + m.positions[t[2]]) / 3.0F;
      const float kc = std::abs(km[t[0]] + km[t[1]] + km[t[2]]) / 3.0F;
      for (int k = 0; k < 3; ++k) {
        glm::vec3 p;
        float kp;
        const std::uint64_t a = crossing(k, p, kp);
        float t0 = 0, t1 = 1;
        clipPositive(kp - thresh, kc - thresh, t0, t1);
        emit(part, type, p, centre, a, key(kFace, face), t0, t1, face, 2 * static_cast<unsigned>(k));
      }
    });
  }
  return out;
}

namespace {

/// Judd et al. 2007, as rtsc computes it: per vertex the view-dependent curvature q1 and its
/// direction t1 (world), then Dt1 q1 from the one ring; per face the zero crossings of Dt1 q1
/// where q1 is a maximum along t1 and above the threshold.
void apparentRidges(const LineMesh& m, const Viewpoint& view, LineSegments& out) {
  const std::size_t nv = m.positions.size();
  const Curvature& c = m.curvature;
  std::vector<float> q1(nv, 0.0F), ndotv(nv, 0.0F), dq(nv, 0.0F);
  std::vector<glm::vec3> t1(nv, glm::vec3(0.0F));
  parallel::forRange<std::size_t>(0, nv, 4096, [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const glm::vec3 v = glm::normalize(view.from(m.positions[i]));
      const float nd = glm::dot(v, m.curvature.normal[i]);
      const float u = glm::dot(v, c.t1[i]), w = glm::dot(v, c.t2[i]), sin2 = u * u + w * w;
      ndotv[i] = nd;
      if (!c.valid[i]) continue;
      // Q = S P^-1 = S (I + (sec theta - 1) w w^T), w the unit projected view direction; seen
      // along the normal (w = 0) P = I.
      const bool frontal = !(sin2 > 0);
      const float u2 = frontal ? 0 : u * u / sin2, uv = frontal ? 0 : u * w / sin2, v2 = frontal ? 0 : w * w / sin2;
      const float sec1 = 1.0F / std::max(std::abs(nd), 1e-6F) - 1.0F;
      const float q11 = c.k1[i] * (1 + sec1 * u2), q12 = c.k1[i] * sec1 * uv;
      const float q21 = c.k2[i] * sec1 * uv, q22 = c.k2[i] * (1 + sec1 * v2);
      const Symmetric2Eigen e = symmetricEigen2(q11 * q11 + q21 * q21, q11 * q12 + q21 * q22, q12 * q12 + q22 * q22);
      q1[i] = static_cast<float>(e.l1);
      t1[i] = static_cast<float>(e.e1.x) * c.t1[i] + static_cast<float>(e.e1.y) * c.t2[i];
    }
  });
  // Dt1 q1: towards the point of each opposite edge that lies along t1, the difference of q1 over
  // the distance projected onto the image (times |n.v|); the two such estimates averaged.
  parallel::forRange<std::size_t>(0, nv, 4096, [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const glm::vec3 t2 = glm::cross(m.curvature.normal[i], t1[i]);
      const float p0 = glm::dot(m.positions[i], t2);
      float sum = 0;
      int n = 0;
      for (Index k = m.vertexFaces.offsets[i]; k < m.vertexFaces.offsets[i + 1] && n < 2; ++k) {
        const Triangle& t = m.triangles[m.vertexFaces.items[k]];
        const int at = t[0] == i ? 0 : (t[1] == i ? 1 : 2);
        const Index i1 = t[(at + 1) % 3], i2 = t[(at + 2) % 3];
        const float d1 = glm::dot(m.positions[i1], t2), d2 = glm::dot(m.positions[i2], t2);
        const float w1 = (d2 - p0) / (d2 - d1);
        if (!(w1 >= 0.0F && w1 < 1.0F)) continue;
        const glm::vec3 p = w1 * m.positions[i1] + (1 - w1) * m.positions[i2];
        const float dist = glm::dot(p - m.positions[i], t1[i]) * std::abs(ndotv[i]);
        if (!(std::abs(dist) > 0)) continue;
        sum += (w1 * q1[i1] + (1 - w1) * q1[i2] - q1[i]) / dist;
        ++n;
      }
      dq[i] = n == 2 ? 0.5F * sum : sum;
    }
  });
  const float thresh = m.featureSize > 0 ? m.thresholds.apparent / (m.featureSize * m.featureSize) : 0.0F;
  forFaces(m.triangles.size(), out, [&](Index face, LineSegments& part) {
    const Triangle& t = m.triangles[face];
    if (q1[t[0]] <= thresh && q1[t[1]] <= thresh && q1[t[2]] <= thresh) return;
    glm::vec3 g[3]; // t1 turned towards growing q1
    for (int k = 0; k < 3; ++k) g[k] = dq[t[k]] * t1[t[k]];
    bool z[3];
    for (int k = 0; k < 3; ++k) z[k] = glm::dot(g[k], g[(k + 1) % 3]) <= 0;
    if (z[0] + z[1] + z[2] < 2) return;
    const glm::vec3 n = glm::cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]);
    auto crossing = [&](int k, glm::vec3& p, float& qp) {
      return extremumCrossing(m.positions, t[k], t[(k + 1) % 3], dq, q1, p, qp);
    };
    // One piece from the crossing on edge (a, mid) to q (the next crossing, or the centre): a
    // maximum when the directions of growth at a and b point across it towards the piece and the
    // middle vertex's away (rtsc's Fig. 6 test).
    auto piece = [&](int edge, int a, int mid, int b, glm::vec3 q, float qq, std::uint64_t kq, unsigned slot) {
      glm::vec3 p;
      float qp;
      const std::uint64_t kp = crossing(edge, p, qp);
      const glm::vec3 perp = glm::cross(n, p - q);
      if (!(glm::dot(g[a], perp) > 0) || !(glm::dot(g[mid], perp) < 0) || !(glm::dot(g[b], perp) > 0)) return;
      float t0 = 0, t1c = 1;
      clipPositive(qp - thresh, qq - thresh, t0, t1c);
      emit(part, LineType::ApparentRidge, p, q, kp, kq, t0, t1c, face, slot);
    };
    if (z[0] + z[1] + z[2] == 2) {
      const int none = !z[0] ? 0 : (!z[1] ? 1 : 2); // the edge (t[none], t[none + 1]) has no crossing
      const int a = (none + 1) % 3, mid = (none + 2) % 3, b = none;
      glm::vec3 q;
      float qq;
      const std::uint64_t kq = crossing(mid, q, qq); // edge (mid, b)
      piece(a, a, mid, b, q, qq, kq, 0);             // edge (a, mid)
      return;
    }
    const glm::vec3 centre = (m.positions[t[0]] + m.positions[t[1]] + m.positions[t[2]]) / 3.0F;
    const float qc = std::abs(q1[t[0]] + q1[t[1]] + q1[t[2]]) / 3.0F;
    for (int k = 0; k < 3; ++k)
      piece(k, k, (k + 1) % 3, (k + 2) % 3, centre, qc, key(kFace, face), 2 * static_cast<unsigned>(k));
  });
}

} // namespace

float segmentCurvature(const LineMesh& m, const LineSegments& s, std::size_t i) {
  if (m.curvature.k1.empty()) return 0.0F;
  float sum = 0;
  int n = 0;
  auto add = [&](Index v) {
    sum += std::max(std::abs(m.curvature.k1[v]), std::abs(m.curvature.k2[v]));
    ++n;
  };
  for (const std::uint64_t k : s.ends[i]) {
    const std::uint64_t kind = k >> 62, payload = k & ((std::uint64_t{1} << 62) - 1);
    if (kind == kVertex) {
      add(static_cast<Index>(payload));
    } else if (kind == kEdge) {
      add(static_cast<Index>(payload >> 31)), add(static_cast<Index>(payload & 0x7FFFFFFFU));
    } else { // a face centre, or a clipped end inside a face
      const Triangle& t = m.triangles[kind == kFace ? payload : payload / 8];
      add(t[0]), add(t[1]), add(t[2]);
    }
  }
  return n ? sum / static_cast<float>(n) : 0.0F;
}

void extractLines(const LineMesh& m, const Viewpoint& view, LineSegments& out) {
  out.clear();
  const LineTypeSet types = m.types;
  // Mesh-edge lines in edge order, each edge once, typed by the first that applies (silhouette,
  // boundary, crease): the segments the renderers drew before the other types existed.
  if (types.has(LineType::Silhouette) || types.has(LineType::Boundary) || types.has(LineType::Crease)) {
    const std::vector<std::uint8_t> sil = types.has(LineType::Silhouette)
                                              ? silhouetteEdges(m.edges, m.positions, m.triangles, view)
                                              : std::vector<std::uint8_t>(m.edges.vertices.size(), 0);
    const bool boundaries = types.has(LineType::Boundary), creases = types.has(LineType::Crease);
    for (std::size_t e = 0; e < sil.size(); ++e) {
      const LineType type = sil[e]                              ? LineType::Silhouette
                            : boundaries && m.edges.boundary[e] ? LineType::Boundary
                            : creases && m.edges.crease[e]      ? LineType::Crease
                                                                : LineType::Contour; // none
      if (type == LineType::Contour) continue;
      const Index a = m.edges.vertices[e][0], b = m.edges.vertices[e][1];
      out.points.push_back(m.positions[a]), out.points.push_back(m.positions[b]);
      out.types.push_back(type);
      out.ends.push_back({key(kVertex, a), key(kVertex, b)});
    }
  }
  if (types.has(LineType::Contour) || types.has(LineType::Suggestive)) {
    // Per vertex for this eye: n.v, kr sin^2(theta) (the radial curvature: II of the view vector's
    // tangent part) and the suggestive contours' test.
    const std::size_t nv = m.positions.size();
    const bool sc = types.has(LineType::Suggestive);
    const float scThresh = m.featureSize > 0 ? m.thresholds.suggestive / (m.featureSize * m.featureSize) : 0.0F;
    std::vector<float> ndotv(nv), kr(nv), scTest(sc ? nv : 0);
    const Curvature& c = m.curvature;
    parallel::forRange<std::size_t>(0, nv, 4096, [&](const auto& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        const glm::vec3 v = glm::normalize(view.from(m.positions[i]));
        const float nd = glm::dot(v, m.curvature.normal[i]);
        const float u = glm::dot(v, c.t1[i]), w = glm::dot(v, c.t2[i]), u2 = u * u, w2 = w * w;
        ndotv[i] = nd;
        kr[i] = c.k1[i] * u2 + c.k2[i] * w2;
        if (!sc) continue;
        // DeCarlo et al. 2004: Dw kr sin(theta) / cos(theta) = (C(w, w, w) / |w|^2 - 2 n.v tau_r^2) / n.v,
        // tau_r = (k2 - k1) u w / |w|^2 the geodesic torsion; the threshold subtracted times n.v.
        const std::array<float, 4>& d = m.derivatives[i];
        const float sin2 = u2 + w2;
        if (!(sin2 > 0)) {
          scTest[i] = -1;
          continue;
        }
        float num = (u2 * (u * d[0] + 3 * w * d[1]) + w2 * (3 * u * d[2] + w * d[3])) / sin2;
        const float tr = (c.k2[i] - c.k1[i]) * u * w / sin2;
        num -= 2 * nd * tr * tr;
        scTest[i] = num - scThresh * nd;
      }
    });
    if (types.has(LineType::Contour))
      forFaces(m.triangles.size(), out, [&](Index face, LineSegments& part) {
        isolineInFace(m, face, LineType::Contour, ndotv, m.thresholds.contourTest ? &kr : nullptr, nullptr, part);
      });
    if (sc)
      forFaces(m.triangles.size(), out, [&](Index face, LineSegments& part) {
        // Front faces only: the test's n.v > 0 at the crossings, and Dw kr above the threshold.
        isolineInFace(m, face, LineType::Suggestive, kr, &ndotv, &scTest, part);
      });
  }
  if (types.has(LineType::Ridge) || types.has(LineType::Valley)) out.append(m.ridges);
  if (types.has(LineType::ApparentRidge)) apparentRidges(m, view, out);
}

} // namespace nprt::preprocess
