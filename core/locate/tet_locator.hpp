// Point location in a tet mesh: an Embree BVH over the tets' bounding boxes (float, slightly
// enlarged) proposes candidates, and a double-precision barycentric test decides. Built
// once, immutable afterwards: locate() is safe to call from several threads. Implemented in
// embree_bvh.cpp, the one translation unit that includes Embree.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>

namespace tetmesh::locate {

struct TetHit {
  int32_t tet = -1;              // -1: the point is in no tet
  std::array<double, 4> bary{};  // barycentric coordinates of the point in that tet
};

class TetLocator {
 public:
  // xyz: 3 * nnodes doubles; tets: 4 * ntets 0-based node ids, in range. The arrays must
  // outlive the locator. Errors as for SurfaceBvh.
  TetLocator(const double* xyz, size_t nnodes, const int32_t* tets, size_t ntets);
  ~TetLocator();
  TetLocator(const TetLocator&) = delete;
  TetLocator& operator=(const TetLocator&) = delete;

  // The tet that contains p: one where every barycentric coordinate is >= 0 if there is
  // one, else the candidate whose smallest coordinate is largest provided it is above
  // -tolerance (points on faces between tets, rounding), else tet -1.
  TetHit locate(const double* p, double tolerance = 1e-12) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tetmesh::locate
