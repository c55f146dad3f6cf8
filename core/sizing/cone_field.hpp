// The graded default field of a surface, evaluated exactly: the lower envelope of cones
//   c(x) = min over sources s of h_s + (hgrad - 1)|x - s|
// where the sources sample the surface with the local edge length interpolated linearly over
// each triangle. Grading on a grid converges to this same field (a voxel's value is a cone
// from the voxel it came from), so c is what the sparse multi-level grid of vdb_sizing.cpp
// stores, evaluated only at its voxels. No grid and no OpenVDB
// here: a k-d tree over the sources, searched branch-and-bound (a box's bound is its smallest h
// plus the slope times the distance to it), so a query costs about a nearest-neighbour search.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace tetmesh::sizing {

class ConeField {
 public:
  struct Source {
    double x[3];
    double h;
  };

  // slope = hgrad - 1 >= 0. Throws Error(kInvalidArgument) when there are no sources, or a
  // source is not finite or its h is <= 0.
  ConeField(std::vector<Source> sources, double slope);

  // min(bound, c(p)); `hint` (a source index, or -1) starts the search with that source's
  // cone, which prunes most of the tree when it is near the answer. When `which` is given it
  // gets the index of the minimizing source (-1 when the result is `bound`).
  double value(const double p[3], double bound, int32_t hint = -1, int32_t* which = nullptr) const;

  double slope() const { return slope_; }
  size_t size() const { return sources_.size(); }
  const Source& source(size_t i) const { return sources_[i]; }
  double smallest() const { return smallest_; }  // smallest h_s
  const double* lo() const { return lo_; }       // the sources' bounding box
  const double* hi() const { return hi_; }

 private:
  struct Node {
    double lo[3], hi[3];
    double hmin;
    int32_t begin, end;  // sources [begin, end) (reordered), for a leaf
    int32_t left = -1, right = -1;
  };
  int32_t build(int32_t begin, int32_t end);

  std::vector<Source> sources_;
  std::vector<Node> nodes_;
  double slope_;
  double smallest_ = 0.0;
  double lo_[3] = {0, 0, 0}, hi_[3] = {0, 0, 0};
};

// The sources of a surface's default field: every node with its local edge length (the mean
// of the lengths of the triangle sides at it, clamped to [hmin, hmax]), and on every triangle
// the points of a barycentric subdivision fine enough that neighbouring samples are closer
// than the smallest size at the triangle's nodes, with linearly interpolated sizes (each
// shared edge sampled once). Throws Error(kInvalidArgument) naming the triangle when a node
// id is out of range.
std::vector<ConeField::Source> surface_sources(const double* xyz, size_t nnodes,
                                               const int32_t* tris, size_t ntris, double hmin,
                                               double hmax);

}  // namespace tetmesh::sizing
