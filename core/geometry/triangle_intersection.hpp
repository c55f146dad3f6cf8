// Exact intersection tests between closed triangles, built on the exact predicates. Used by
// the surface validation to find self-intersections.
#pragma once

#include <cstdint>

namespace tetmesh::geometry {

// Whether closed triangles (a0, a1, a2) and (b0, b1, b2) have a common point. Both must be
// non-degenerate (not collinear). Exact.
bool triangles_intersect(const double* const a[3], const double* const b[3]);

// Whether two triangles of one surface intersect other than in what their shared node ids
// make them share: ia and ib are the node ids of the corners (a[k] is node ia[k]). Sharing
// one id, they may touch only at that vertex; sharing two, only along that edge; sharing
// three (a duplicate triangle) always counts as an intersection. Exact.
bool triangles_improperly_intersect(const double* const a[3], const int32_t ia[3],
                                    const double* const b[3], const int32_t ib[3]);

}  // namespace tetmesh::geometry
