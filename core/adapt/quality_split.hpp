// Splits for quality: a tet left above the quality bound on an obtuse boundary triangle (one
// angle above min_angle_deg) whose long edge no flip can swap (a ridge, or a neighbour that is
// not coplanar) has no better shape while that triangle stays. Cutting the triangle's long
// edge on the surface, at the foot of its obtuse corner (or nearer the midpoint, whichever cut
// has the better pieces), leaves two near-right triangles, and the local cycle can then go
// on. The cut point lies on the edge, so the discrete surface, its tags and ridges, the
// region volumes and the fixed nodes are unchanged.
// Worst tet first, an independent set of edge cavities; a split is taken only if every piece
// is positive and its WCN is below the worst tet of the cavity by margin.
#pragma once

#include <cstdint>
#include <vector>

#include "mesh/tet_mesh.hpp"

namespace tetmesh::adapt {

struct QualitySplitReport {
  int64_t tried = 0;               // bad tets with an obtuse boundary triangle
  int64_t splits = 0;              // of those, split
  int64_t conflicts = 0;           // of those, left: the cavity touched one split before
  std::vector<int32_t> new_nodes;  // the cut points, in order
};

QualitySplitReport split_for_quality(TetMesh& mesh, const std::vector<int32_t>& bad_tets,
                                     double min_angle_deg = 100.0, double margin = 1e-3);

}  // namespace tetmesh::adapt
