#pragma once
// Visibility by ray casting with Embree 3: an independent check of the rasterizer's coverage and
// depth test. The Embree scene holds the triangles as the rasterizer sees them, in window space:
// x and y snapped to 1/256 pixel exactly as setup.hpp snaps them, z the window depth (linear in
// window space, as GL interpolates it). One ray per pixel centre along +z from depth 0 to 1 (what
// the near and far clip planes keep), in packets of 8, in parallel (TBB). Where the two disagree,
// the pixel centre must lie within float distance of an edge (explain.hpp): Embree's watertight
// test and GL's tie-break rule may then decide differently.

#include "nprt/raster/framebuffer.hpp"
#include "nprt/shading/scene.hpp"

#include <glm/vec3.hpp>

#include <memory>
#include <vector>

namespace nprt::reference {

/// The scene's vertices in window space as the CPU rasterizer computes them (the vertex stage's
/// float mvp, the viewport transform, 1/256-pixel snapping of x and y). Vertices behind the eye
/// (w <= 0), which the rasterizer would clip, are flagged with NaN and their triangles skipped.
std::vector<glm::vec3> windowSpaceVertices(const shading::Scene& scene);

class EmbreeScene {
public:
  EmbreeScene(const std::vector<glm::vec3>& positions, const std::vector<std::uint32_t>& indices);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  /// Primitive id of the first hit along each segment (from[i] -> to[i]); kNoPrimitive on a miss.
  void firstHits(const std::vector<glm::vec3>& from, const std::vector<glm::vec3>& to,
                 std::vector<std::uint32_t>& ids) const;

  /// Quantitative invisibility: per segment (from[i] -> to[i]), how many surfaces it crosses
  /// (every hit with t in (0, 1), counted up to `cap`), by repeated first hits, each next search
  /// starting just past the last hit.
  void crossingCounts(const std::vector<glm::vec3>& from, const std::vector<glm::vec3>& to, int cap,
                      std::vector<std::uint8_t>& counts) const;

  /// True where the segment is unoccluded: no hit with t in (0, 1 - tolerance] (for line visibility).
  bool segmentClear(glm::vec3 from, glm::vec3 to, float tolerance) const;

  /// A framebuffer whose primitive ids are the first hits of rays along +z through each pixel centre
  /// (x + 0.5, y + 0.5), for a scene built from windowSpaceVertices().
  raster::Framebuffer primitiveIdImage(int width, int height) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace nprt::reference
