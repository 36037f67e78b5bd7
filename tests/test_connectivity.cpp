// Connectivity: counts checked against an independent count over std::map, topology against the
// known genus of each shared mesh, one-ring order, and non-manifold input flagged, not crashing.

#include "nprt/preprocess/connectivity.hpp"
#include "nprt/preprocess/mesh_info.hpp"
#include "nprt/preprocess/mesh_io.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <map>
#include <set>

using namespace nprt::preprocess;

namespace {
struct Independent {
  std::size_t edges = 0, boundary = 0, nonManifold = 0, usedVertices = 0;
};
Independent countIndependently(const Mesh& m) {
  std::map<std::pair<Index, Index>, int> edgeFaces;
  std::set<Index> used;
  for (const Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      Index a = t[k], b = t[(k + 1) % 3];
      ++edgeFaces[{std::min(a, b), std::max(a, b)}];
      used.insert(a);
    }
  Independent r;
  r.edges = edgeFaces.size();
  for (const auto& [e, n] : edgeFaces) {
    r.boundary += n == 1;
    r.nonManifold += n > 2;
  }
  r.usedVertices = used.size();
  return r;
}
} // namespace

TEST_CASE("Every shared mesh: counts agree with an independent count, genus as known", "[preprocess][connectivity]") {
  // Genus from what the meshes are (shared/README.md); nullopt where the mesh has a boundary.
  const std::map<std::string, std::optional<long long>> genus = {{"horse", 0},
                                                                 {"camel", 0},
                                                                 {"bunny", 0},
                                                                 {"fandisk", 0},
                                                                 {"eight", 2},
                                                                 {"cube_quad", 0},
                                                                 {"torus_quad", 1},
                                                                 {"elephant-with-holes", std::nullopt},
                                                                 {"mesh_with_border", std::nullopt}};
  for (const std::string& name : nprt::test::sharedMeshNames()) {
    INFO(name);
    const Mesh m = readMesh(nprt::test::sharedMeshes() / (name + ".off"));
    const MeshInfo i = meshInfo(m);
    const Independent ind = countIndependently(m);
    CHECK(i.edges == ind.edges);
    CHECK(i.boundaryEdges == ind.boundary);
    CHECK(i.nonManifoldEdges == ind.nonManifold);
    CHECK(i.vertices - i.isolatedVertices == ind.usedVertices);
    CHECK(i.eulerCharacteristic == static_cast<long long>(ind.usedVertices) - static_cast<long long>(ind.edges) +
                                       static_cast<long long>(m.triangles.size()));
    CHECK(i.components == 1);
    CHECK(i.genus == genus.at(name));
    if (i.genus) CHECK(i.eulerCharacteristic == 2 - 2 * *i.genus);
  }
}

TEST_CASE("Shared meshes: every manifold vertex's one-ring visits each neighbour once", "[preprocess][connectivity]") {
  for (const std::string& name :
       {std::string("camel"), std::string("elephant-with-holes"), std::string("mesh_with_border")}) {
    INFO(name);
    const Mesh m = readMesh(nprt::test::sharedMeshes() / (name + ".off"));
    const Connectivity c(m.positions.size(), m.triangles);
    std::vector<std::set<Index>> truth(m.positions.size());
    for (const Triangle& t : m.triangles)
      for (int k = 0; k < 3; ++k) truth[t[k]].insert({t[(k + 1) % 3], t[(k + 2) % 3]});
    std::size_t mismatches = 0;
    for (Index v = 0; v < m.positions.size(); ++v) {
      if (!c.isManifoldVertex(v)) continue;
      std::vector<Index> ring;
      c.forEachNeighbour(v, [&](Index n) { ring.push_back(n); });
      std::set<Index> ringSet(ring.begin(), ring.end());
      mismatches += ringSet != truth[v] || ring.size() != truth[v].size();
    }
    CHECK(mismatches == 0);
  }
}

TEST_CASE("One-ring order is counter-clockwise, boundary vertices start on the boundary",
          "[preprocess][connectivity]") {
  // A hexagon fan around vertex 0, counter-clockwise seen from +z, with one wedge missing.
  std::vector<Triangle> tris;
  for (Index k = 1; k <= 5; ++k) tris.push_back({0, k, k + 1});
  const Connectivity open(7, tris);
  std::vector<Index> ring;
  open.forEachNeighbour(0, [&](Index n) { ring.push_back(n); });
  CHECK(ring == std::vector<Index>{1, 2, 3, 4, 5, 6});
  CHECK(open.isBoundaryVertex(0));
  CHECK(open.boundaryLoopCount() == 1);

  tris.push_back({0, 6, 1});
  const Connectivity closed(7, tris);
  ring.clear();
  closed.forEachNeighbour(0, [&](Index n) { ring.push_back(n); });
  REQUIRE(ring.size() == 6);
  for (std::size_t i = 0; i < 6; ++i) CHECK(ring[(i + 1) % 6] == ring[i] % 6 + 1); // cyclic 1..6
  CHECK_FALSE(closed.isBoundaryVertex(0));
}

TEST_CASE("Non-manifold input is flagged, never a crash", "[preprocess][connectivity]") {
  SECTION("bowtie: two triangles sharing only a vertex") {
    const Connectivity c(5, {{0, 1, 2}, {0, 3, 4}});
    CHECK(c.nonManifoldVertexCount() == 1);
    CHECK_FALSE(c.isManifoldVertex(0));
    CHECK(c.nonManifoldEdgeCount() == 0);
    CHECK(c.componentCount() == 1);
    CHECK(c.boundaryLoopCount() == 1); // the boundary edges form one graph through vertex 0
    std::size_t n = 0;
    c.forEachNeighbour(0, [&](Index) { ++n; });
    CHECK(n == 2); // one fan
  }
  SECTION("an edge shared by three triangles") {
    const Connectivity c(5, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
    CHECK(c.nonManifoldEdgeCount() == 1);
    CHECK(c.nonManifoldVertexCount() == 2);
    CHECK(c.boundaryEdgeCount() == 6);
    for (Index h = 0; h < 9; ++h) c.forEachOutgoing(c.from(h), [](Index) {});
  }
  SECTION("two triangles of opposite winding on one edge") {
    const Connectivity c(4, {{0, 1, 2}, {0, 1, 3}});
    CHECK(c.nonManifoldEdgeCount() == 1);
  }
  SECTION("unused vertices") {
    const Connectivity c(6, {{0, 1, 2}});
    CHECK(c.isolatedVertexCount() == 3);
    CHECK(c.vertexHalfEdge(4) == Connectivity::kNone);
    c.forEachNeighbour(4, [](Index) { FAIL("an unused vertex has no neighbours"); });
  }
}

TEST_CASE("Awkward valid files report their counts", "[preprocess][connectivity]") {
  // A tetrahedron plus a bowtie wing and a duplicate face.
  const Mesh m = readMeshFromMemory("OFF\n6 7 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n-1 0 0\n-1 -1 0\n"
                                    "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n3 0 4 5\n3 1 3 0\n3 0 0 4\n",
                                    "awkward.off", "off");
  const MeshInfo i = meshInfo(m);
  CHECK(i.faces == 6);
  CHECK(i.degenerateFaces == 1);
  CHECK(i.duplicateFaces == 1);
  CHECK(i.nonManifoldVertices >= 1);
  CHECK(i.nonManifoldEdges == 3); // the duplicate's three edges are each shared by three triangles
  CHECK_FALSE(i.genus.has_value());
}
