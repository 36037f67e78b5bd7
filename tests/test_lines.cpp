// Line drawings against exact geometry: curvature derivatives on the torus, contours of the
// sphere, suggestive contours of a bump, ridges and valleys of a corrugation, nothing on a plane
// or (suggestive) on a sphere; chaining.

#include "nprt/core/parallel.hpp"
#include "nprt/preprocess/chains.hpp"
#include "nprt/preprocess/curvature_derivatives.hpp"
#include "nprt/preprocess/lines.hpp"
#include "nprt/preprocess/mesh_io.hpp"
#include "nprt/surfaces/surfaces.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <glm/glm.hpp>

#include <cmath>
#include <cstring>

using namespace nprt;
using preprocess::LineType;
using preprocess::LineTypeSet;

namespace {

preprocess::LineSegments linesOf(const preprocess::Mesh& mesh, LineTypeSet types, glm::vec3 eye,
                                 preprocess::LineThresholds th = {}) {
  const preprocess::LineMesh m = preprocess::makeLineMesh(mesh.positions, mesh.triangles, types, th);
  preprocess::LineSegments s;
  preprocess::extractLines(m, eye, s);
  return s;
}

LineTypeSet only(LineType t) { return LineTypeSet{}.add(t); }

/// The largest distance of the segments' points (ends and midpoints) from a curve given by its
/// distance function.
template <class Distance> double maxDistance(const preprocess::LineSegments& s, Distance d) {
  double worst = 0;
  for (std::size_t i = 0; i < s.points.size(); i += 2)
    for (const glm::vec3 p : {s.points[i], s.points[i + 1], 0.5F * (s.points[i] + s.points[i + 1])})
      worst = std::max(worst, d(glm::dvec3(p)));
  return worst;
}

double totalLength(const preprocess::LineSegments& s) {
  double l = 0;
  for (std::size_t i = 0; i < s.points.size(); i += 2) l += glm::length(s.points[i + 1] - s.points[i]);
  return l;
}

} // namespace

TEST_CASE("curvature derivatives on a torus converge to the exact dk2/dT1 and to 0 elsewhere", "[lines]") {
  // Torus R = 1, r = 0.4: k1 = 1/r along the tube (constant), k2 = cos v / (R + r cos v) around the
  // axis, so C(T1, T1, T1) = C(T1, T1, T2) = C(T2, T2, T2) = 0 and
  // C(T1, T2, T2) = dk2/ds_v = -R sin v / (r (R + r cos v)^2) (s_v = r v, sign by T1's orientation).
  const double R = 1, r = 0.4, scale = R / (r * (R - r) * (R - r)); // the largest |dk2/ds_v|
  double previous = 1e9;
  for (const int n : {48, 96, 192}) {
    const surfaces::TestSurface t = surfaces::torus(R, r, n, n * 2 / 5);
    preprocess::MeshGeometry g(t.mesh.positions, t.mesh.triangles);
    const preprocess::Curvature c = preprocess::rusinkiewicz2004(g);
    const auto d = preprocess::curvatureDerivatives(g, c);
    double err = 0, others = 0;
    for (std::size_t i = 0; i < d.size(); ++i) {
      const glm::dvec3 p(t.mesh.positions[i]);
      const double u = std::atan2(p.y, p.x), v = std::atan2(p.z, std::hypot(p.x, p.y) - R);
      const glm::dvec3 dirV(-std::sin(v) * std::cos(u), -std::sin(v) * std::sin(u), std::cos(v));
      const double sign = glm::dot(glm::dvec3(c.t1[i]), dirV) > 0 ? 1.0 : -1.0;
      const double exact = sign * -R * std::sin(v) / (r * std::pow(R + r * std::cos(v), 2));
      err += std::pow((d[i][2] - exact) / scale, 2);
      others += (std::pow(d[i][0], 2) + std::pow(d[i][1], 2) + std::pow(d[i][3], 2)) / (scale * scale);
    }
    err = std::sqrt(err / d.size()), others = std::sqrt(others / d.size());
    INFO("n " << n << ": RMS error of dk2/dT1 " << err << ", RMS of the others " << others << " (of " << scale << ")");
    CHECK(err < 0.05);
    CHECK(others < 0.05);
    CHECK(err < 0.3 * previous); // converging as h^2 (observed: 4x per halving)
    previous = err;
  }
}

TEST_CASE("the contour of a sphere is the exact circle p.e = r^2, closed, converging", "[lines]") {
  // Eye at (0, 0, 3) outside the unit sphere: the contour is the circle z = 1/3, rho = sqrt(8/9).
  const glm::vec3 eye(0, 0, 3);
  double previous = 1e9;
  for (const int levels : {3, 4, 5}) {
    const surfaces::TestSurface s = surfaces::sphere(1.0, levels);
    const preprocess::LineSegments l = linesOf(s.mesh, only(LineType::Contour), eye);
    REQUIRE(l.size() > 0);
    const double d = maxDistance(
        l, [](glm::dvec3 p) { return std::hypot(std::hypot(p.x, p.y) - std::sqrt(8.0 / 9.0), p.z - 1.0 / 3.0); });
    INFO("levels " << levels << ": " << l.size() << " segments, max distance " << d);
    CHECK(d < 0.03);
    CHECK(d < 0.3 * previous); // as h^2
    previous = d;
    CHECK(std::abs(totalLength(l) - 2 * M_PI * std::sqrt(8.0 / 9.0)) < 0.02 * 2 * M_PI);
    const std::vector<preprocess::Polyline> chains = preprocess::chainSegments(l);
    REQUIRE(chains.size() == 1);
    CHECK(chains[0].closed);
    CHECK(chains[0].points.size() == l.size());
  }
}

TEST_CASE("the whole contour of a closed mesh chains into closed loops, with no junction", "[lines]") {
  // n.v is linear along each edge: its zero set crosses a face on exactly two edges, and the two
  // faces of an edge meet at the same crossing, so on a closed manifold mesh every chain closes.
  preprocess::LineThresholds all;
  all.contourTest = false;
  for (const char* name : {"horse", "bunny", "eight", "torus_quad"}) {
    INFO(name);
    const preprocess::Mesh mesh = preprocess::readMesh(test::sharedMeshes() / (std::string(name) + ".off"));
    for (const glm::vec3 eye : {glm::vec3(0, 0, 3), glm::vec3(2, 1, -1.5F)}) {
      const preprocess::LineSegments l = linesOf(mesh, only(LineType::Contour), eye, all);
      REQUIRE(l.size() > 0);
      const std::vector<preprocess::Polyline> chains = preprocess::chainSegments(l);
      std::size_t points = 0;
      for (const auto& c : chains) {
        CHECK(c.closed);
        points += c.points.size();
      }
      CHECK(points == l.size()); // a closed chain of n segments has n points
    }
  }
}

TEST_CASE("a sphere has no suggestive contours, ridges or valleys, a plane no lines", "[lines]") {
  LineTypeSet curved;
  curved.add(LineType::Suggestive).add(LineType::Ridge).add(LineType::Valley);
  const surfaces::TestSurface s = surfaces::sphere(1.0, 4);
  preprocess::LineThresholds zero;
  zero.suggestive = zero.ridge = 0; // not even unfiltered ones
  CHECK(linesOf(s.mesh, only(LineType::Suggestive), {0, 0, 3}, zero).size() == 0);
  CHECK(linesOf(s.mesh, only(LineType::Valley), {0, 0, 3}, zero).size() == 0);
  // The sphere's ridges at threshold 0 are noise in a constant k1; rtsc's default threshold removes them.
  CHECK(linesOf(s.mesh, curved, {0, 0, 3}).size() == 0);

  const surfaces::TestSurface plane = surfaces::corrugated(33, 0.0, 1.0); // z = 0
  LineTypeSet all = curved;
  all.add(LineType::Contour).add(LineType::Silhouette).add(LineType::Crease);
  for (const glm::vec3 eye : {glm::vec3(0, 0, 3), glm::vec3(2, 1, 0.5F)})
    CHECK(linesOf(plane.mesh, all, eye, zero).size() == 0);
  // Its boundary is all there is.
  const preprocess::LineSegments b = linesOf(plane.mesh, only(LineType::Boundary), {0, 0, 3});
  CHECK(b.size() == 4 * 32);
  const std::vector<preprocess::Polyline> chains = preprocess::chainSegments(b);
  REQUIRE(chains.size() == 1);
  CHECK(chains[0].closed);
}

TEST_CASE("suggestive contours of a bump seen from above lie on its inflection circle r = sigma", "[lines]") {
  const double sigma = 0.35;
  double previous = 1e9;
  preprocess::LineThresholds unfiltered;
  unfiltered.suggestive = 0;
  for (const int n : {41, 81, 161}) {
    const surfaces::TestSurface s = surfaces::gaussianBump(n, 0.3, sigma);
    const preprocess::LineSegments l = linesOf(s.mesh, only(LineType::Suggestive), {0, 0, 4}, unfiltered);
    REQUIRE(l.size() > 0);
    const double d = maxDistance(l, [&](glm::dvec3 p) { return std::abs(std::hypot(p.x, p.y) - sigma); });
    INFO("n " << n << ": " << l.size() << " segments, max distance from r = sigma " << d);
    CHECK(d < 0.02);
    CHECK(d < 0.3 * previous); // as h^2
    previous = d;
    CHECK(totalLength(l) > 0.95 * 2 * M_PI * sigma);
    const std::vector<preprocess::Polyline> chains = preprocess::chainSegments(l);
    CHECK(chains.size() == 1);
    CHECK(chains[0].closed);
    // From above no contour at all: the bump faces the eye everywhere.
    CHECK(linesOf(s.mesh, only(LineType::Contour), {0, 0, 4}).size() == 0);
  }
}

/// The share of the segments' length whose midpoints lie within `within` of a curve.
template <class Distance> double shareWithin(const preprocess::LineSegments& s, double within, Distance d) {
  double near = 0, all = 0;
  for (std::size_t i = 0; i < s.points.size(); i += 2) {
    const double l = glm::length(s.points[i + 1] - s.points[i]);
    all += l;
    if (d(glm::dvec3(0.5F * (s.points[i] + s.points[i + 1]))) <= within) near += l;
  }
  return all > 0 ? near / all : 0;
}

TEST_CASE("ridges of a corrugation lie on its crests, valleys in its troughs", "[lines]") {
  // z = 0.1 cos(2 pi x): crests at x = -1, 0, 1, troughs at x = +-0.5. Within 0.1 of the boundary
  // the estimates are one-sided: left out of the distances.
  const double w = 2 * M_PI;
  auto fromCrest = [](glm::dvec3 p) { return std::max(std::abs(p.x), std::abs(p.y)) > 0.9 ? 0.0 : std::abs(p.x); };
  auto fromTrough = [](glm::dvec3 p) {
    return std::max(std::abs(p.x), std::abs(p.y)) > 0.9 ? 0.0 : std::abs(std::abs(p.x) - 0.5);
  };
  for (const surfaces::Sampling sampling : {surfaces::Sampling::Regular, surfaces::Sampling::Jittered})
    for (const int n : {41, 81, 161}) {
      const surfaces::TestSurface s = surfaces::corrugated(n, 0.1, w, sampling);
      const double h = 2.0 / (n - 1);
      const glm::vec3 eye(0.3F, -0.2F, 4);
      // rtsc's threshold is t / featureSize (the median edge length): finer meshes ask for more.
      // Here |k| > 1 on every mesh (the crests have 0.1 w^2 = 3.9).
      preprocess::LineThresholds th;
      th.ridge = preprocess::medianEdgeLength(s.mesh.positions, s.mesh.triangles);
      const preprocess::LineSegments ridges = linesOf(s.mesh, only(LineType::Ridge), eye, th);
      const preprocess::LineSegments valleys = linesOf(s.mesh, only(LineType::Valley), eye, th);
      REQUIRE(ridges.size() > 0);
      REQUIRE(valleys.size() > 0);
      const double dr = maxDistance(ridges, fromCrest), dv = maxDistance(valleys, fromTrough);
      const double sr = shareWithin(ridges, std::max(h, 0.025), fromCrest),
                   sv = shareWithin(valleys, std::max(h, 0.025), fromTrough);
      INFO(surfaces::samplingName(sampling)
           << " n " << n << ": ridges " << ridges.size() << " segments, " << dr << " from x = 0, " << sr
           << " of their length within max(h, 0.025); valleys " << valleys.size() << ", " << dv << ", " << sv);
      if (sampling == surfaces::Sampling::Regular) {
        // The crests run through vertices: a face with crossings on all three edges joins them at
        // its centre, a third of a step away.
        CHECK(dr <= h / 3 + 1e-6);
        CHECK(dv <= h / 3 + 1e-6);
      } else {
        // Third derivatives on a jittered mesh are noisy and do not converge: nearly all of the
        // length lies within 0.025 (a fortieth of the period), with stray pieces (at n = 161,
        // 98% of the ridges' length, 94% of the valleys').
        CHECK(sr > 0.9);
        CHECK(sv > 0.9);
      }
      CHECK(totalLength(ridges) > 0.9 * 2); // at least the crest x = 0, y in [-1, 1]
      CHECK(totalLength(valleys) > 0.9 * 4);
    }
}

TEST_CASE("apparent ridges of a corrugation seen from straight above lie on its crests and troughs", "[lines]") {
  // Judd et al. 2007: seen along the normal, P = I and Q = S, so q1 = k^2 whatever its sign: its
  // maxima along the curvature direction are the crests and the troughs. The eye is far up the z
  // axis: the view is all but orthographic and frontal wherever the surface is level.
  const double w = 2 * M_PI;
  for (const int n : {41, 81, 161}) {
    const surfaces::TestSurface s = surfaces::corrugated(n, 0.1, w);
    const double h = 2.0 / (n - 1);
    preprocess::LineThresholds th;
    const double fs = preprocess::medianEdgeLength(s.mesh.positions, s.mesh.triangles);
    th.apparent = static_cast<float>(fs * fs); // q1 > 1, the crests' q1 = 3.9^2
    const preprocess::LineSegments l = linesOf(s.mesh, only(LineType::ApparentRidge), {0.0F, 0.0F, 200.0F}, th);
    REQUIRE(l.size() > 0);
    auto fromExtremum = [](glm::dvec3 p) {
      if (std::max(std::abs(p.x), std::abs(p.y)) > 0.9) return 0.0; // one-sided at the boundary
      return std::min(std::abs(p.x), std::abs(std::abs(p.x) - 0.5));
    };
    const double d = maxDistance(l, fromExtremum);
    INFO("n " << n << ": " << l.size() << " segments, max distance from a crest or trough " << d << ", h " << h);
    CHECK(d <= h / 3 + 1e-6);            // as the ridges: a face crossed on all three edges joins at its centre
    CHECK(totalLength(l) > 0.9 * 2 * 3); // x = 0 and x = +-0.5, y in [-1, 1]
  }
}

TEST_CASE("every line type comes out the same, in the same order, on 1, 2 and 3 threads", "[lines]") {
  const preprocess::Mesh mesh = preprocess::readMesh(test::sharedMeshes() / "bunny.off");
  LineTypeSet all;
  for (int t = 0; t < preprocess::kLineTypeCount; ++t) all.add(static_cast<LineType>(t));
  auto run = [&](int threads) {
    return parallel::withThreads(threads, [&] {
      const preprocess::LineMesh m = preprocess::makeLineMesh(mesh.positions, mesh.triangles, all);
      preprocess::LineSegments s;
      preprocess::extractLines(m, glm::vec3(0.3F, 0.2F, 0.4F), s);
      return s;
    });
  };
  const preprocess::LineSegments one = run(1);
  REQUIRE(one.size() > 1000);
  for (const int threads : {2, 3}) {
    const preprocess::LineSegments other = run(threads);
    REQUIRE(other.size() == one.size());
    CHECK(std::memcmp(other.points.data(), one.points.data(), one.points.size() * sizeof(glm::vec3)) == 0);
    CHECK(other.types == one.types);
    CHECK(other.ends == one.ends);
  }
}

TEST_CASE("line types by name, thresholds checked", "[lines]") {
  REQUIRE(preprocess::lineTypeNames().size() == preprocess::kLineTypeCount);
  for (int i = 0; i < preprocess::kLineTypeCount; ++i)
    CHECK(preprocess::findLineType(preprocess::lineTypeNames()[i]) == static_cast<LineType>(i));
  CHECK(!preprocess::findLineType("ridges"));
  preprocess::LineThresholds t;
  t.suggestive = -1;
  CHECK_THROWS_WITH(preprocess::checkThresholds(t), Catch::Contains("expected a finite number >= 0"));
  t = {};
  t.ridge = NAN;
  CHECK_THROWS(preprocess::checkThresholds(t));
}
