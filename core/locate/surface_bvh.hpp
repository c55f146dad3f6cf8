// A bounding volume hierarchy over a triangle surface, built with Embree (implemented in
// embree_bvh.cpp, the one translation unit that includes Embree). Embree works in single precision
// on float copies of the coordinates, so it only proposes candidates; every answer is decided in
// double precision or with the exact predicates of core/geometry.
//
// Built once, immutable afterwards: the queries are safe to call from several threads.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace tetmesh::locate {

enum class Side { kOutside = -1, kOnSurface = 0, kInside = 1 };

struct ClosestPoint {
  double distance = 0.0;          // Euclidean distance to the surface
  std::array<double, 3> point{};  // the closest point on the surface
  int32_t triangle = -1;          // the triangle it lies on
};

class SurfaceBvh {
 public:
  // xyz: 3 * nnodes doubles; tris: 3 * ntris 0-based node ids, in range (not checked
  // here: core/surface validates). The arrays must outlive the BVH. Throws
  // Error(kInternal) when Embree fails, Error(kOutOfMemory) when it runs out of memory.
  SurfaceBvh(const double* xyz, size_t nnodes, const int32_t* tris, size_t ntris);
  ~SurfaceBvh();
  SurfaceBvh(const SurfaceBvh&) = delete;
  SurfaceBvh& operator=(const SurfaceBvh&) = delete;

  // Pairs (i < j) of distinct triangles whose bounding boxes overlap (boxes slightly
  // enlarged, so no truly touching pair is missed), sorted.
  std::vector<std::pair<int32_t, int32_t>> overlapping_pairs() const;

  // Inside/outside of a point for a closed surface: the parity of exact ray crossings,
  // by majority over several rays (a ray that grazes an edge or vertex abstains).
  // kOnSurface when the point lies exactly on a triangle. With nested shells, "inside"
  // is an odd number of shells around the point.
  Side classify(const double* p) const;

  // The closest point of the surface to p (double-precision point-triangle distance).
  ClosestPoint closest(const double* p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tetmesh::locate
