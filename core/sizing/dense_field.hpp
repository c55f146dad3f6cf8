// A dense box of voxel values: the working form of a sizing grid while it is rasterized and
// graded (plain arrays, no OpenVDB). Voxel (i, j, k) of the box is the grid's index
// lo + (i, j, k), whose centre lies at world offset + voxel_size * index.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tetmesh::sizing {

struct DenseField {
  std::array<int64_t, 3> lo{};    // grid index of the box's first voxel
  std::array<int64_t, 3> dims{};  // voxels per axis
  double voxel_size = 1.0;
  std::array<double, 3> offset{};  // world position of grid index (0, 0, 0)
  std::vector<float> values;       // x fastest, then y, then z

  size_t count() const { return static_cast<size_t>(dims[0] * dims[1] * dims[2]); }
  size_t index(int64_t i, int64_t j, int64_t k) const {
    return static_cast<size_t>(i + dims[0] * (j + dims[1] * k));
  }
};

// A box of voxel size dx covering the world box [lo, hi] plus `margin` voxels on every side,
// filled with `fill`. Throws Error(kInvalidArgument) when it would exceed max_voxels.
DenseField make_dense_box(const double lo[3], const double hi[3], double dx, int64_t margin,
                          float fill, int64_t max_voxels);

// Writes min(current, h) into the 8 voxels around world point p (the corners of the
// trilinear cell that holds p), those inside the box.
void splat_min(DenseField& field, const double p[3], float h);

// Lowers values so that h(x) <= h(y) + (g - 1)|x - y| between voxel centres: a Dijkstra-like
// sweep (bucket queue) from the smallest values outward over the 26 neighbours, where each voxel
// carries the voxel its value came from, so values are Euclidean cones h(s) + (g - 1)|x - s| and
// not the longer chamfer paths. Values never rise. g = 1 makes the field constant per component of
// voxels below the maximum, as it should.
void grade(DenseField& field, double hgrad);

}  // namespace tetmesh::sizing
