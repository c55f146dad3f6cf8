// Rasterization of sizes given on a surface or at points into a dense box (not yet graded).
// No OpenVDB here: vdb_sizing.cpp turns the box into a sparse grid.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sizing/dense_field.hpp"
#include "sizing/sizing_field.hpp"

namespace tetmesh::sizing {

// Per node: the mean length of the surface edges at it (each triangle side counted once per
// triangle, so on a closed surface every edge counts twice, evenly). 0 for unused nodes.
// Throws Error(kInvalidArgument) naming the triangle when a node id is out of range.
std::vector<double> node_edge_lengths(const double* xyz, size_t nnodes, const int32_t* tris,
                                      size_t ntris);

// The voxel size for sizes down to `hsmall` in the world box [lo, hi]: params.voxel_size when
// set, else hsmall / 2, made coarser (by 5 % steps) until the box plus `margin` voxels a side
// holds at most params.max_voxels voxels.
double choose_voxel_size(const double lo[3], const double hi[3], double hsmall, int64_t margin,
                         const SizingParams& params);

// The surface's local edge length (node_edge_lengths, clamped to [hmin, hmax]) sampled on
// every triangle at spacing <= voxel/2 by linear interpolation of its nodes' sizes and
// splatted (min) into the 8 voxels around each sample. The box is the surface's bounding box
// plus 2 voxels; other voxels hold hmax. Resolves params: hmax = 0 becomes
// max(bbox diagonal / 5, largest node size), and voxel_size is chosen as above.
DenseField rasterize_surface(const double* xyz, size_t nnodes, const int32_t* tris, size_t ntris,
                             SizingParams& params);

// Each point's size (clamped to [hmin, hmax]) splatted (min) into the 8 voxels around it.
// The box is the points' bounding box plus 2 voxels. hmax = 0 becomes the largest size;
// the voxel size comes from the smallest size. Throws Error(kInvalidArgument) naming the
// point when a size is <= 0 or not finite, or a coordinate is not finite.
DenseField rasterize_points(const double* xyz, const double* sizes, size_t npoints,
                            SizingParams& params);

}  // namespace tetmesh::sizing
