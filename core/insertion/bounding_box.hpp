// The initial mesh of the seed's pipeline (§2.5.2, Fig. 2.11): a box of 8 corners split into
// tets around given points, plus the points themselves as isolated nodes waiting to be
// inserted.
#pragma once

#include <cstdint>
#include <vector>

#include "mesh/tet_mesh.hpp"

namespace tetmesh {

enum class BoxSplit : int {
  // The box's Delaunay split under the perturbed insphere (6 tets): the start Bowyer-Watson
  // needs to stay Delaunay on cospherical lattices.
  kDelaunay = 0,
  // The seed's 5 tets (Fig. 2.11). No 5-tet split of a box is Delaunay under the perturbation
  // (the corners are cospherical), so faces near the corners may stay non-Delaunay.
  kFiveTets = 1,
};

// Box corners are nodes 0..7 (bit 0: x, bit 1: y, bit 2: z of the high side), the n points
// follow as nodes 8..8+n-1 with no tet. The box is the points' bounding box enlarged by
// `margin` times its largest extent on every side (an extent of 0 counts as 1). Hull faces
// get kDefaultBoundaryTag. Throws Error(kInvalidArgument) on non-finite coordinates or a
// margin <= 0.
TetMesh bounding_box_mesh(const std::vector<double>& points, double margin = 0.1,
                          BoxSplit split = BoxSplit::kDelaunay);

inline constexpr int32_t kBoxCornerCount = 8;

// Appends isolated nodes (3 doubles each) to the mesh and returns the id of the first one
// (TetMesh::add_nodes: tets, slots, tags and flags are untouched).
int32_t append_nodes(TetMesh& mesh, const std::vector<double>& xyz);

}  // namespace tetmesh
