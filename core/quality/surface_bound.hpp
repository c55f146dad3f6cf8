// The surface's own lower bound on the max WCN of any tet mesh that keeps it: every boundary
// triangle is the face of some tet, and no apex gives that tet a WCN below the triangle's
// best. So no mesh keeping the surface beats the worst triangle's best WCN (issue 7's target
// "max WCN <= 2.0, or the surface's bound where that is higher").
#pragma once

#include <cstddef>
#include <cstdint>

namespace tetmesh::quality {

// The lowest WCN of a tet (a, b, c, d) over all apexes d: +infinity for a degenerate
// triangle, exactly 1 for an equilateral one (up to rounding). Found by minimizing over d
// (Nelder-Mead in the triangle's frame from the apex above the centroid, then a line
// search along the normal); scale- and rotation-invariant.
double best_apex_wcn(const double* a, const double* b, const double* c,
                     double best_apex[3] = nullptr);

struct SurfaceBound {
  double bound = 0;       // max over the triangles of best_apex_wcn
  int64_t triangle = -1;  // the triangle attaining it (0-based), -1 when there is none
};

// tris: 3 node ids (0-based) a triangle into xyz (3 doubles a node).
SurfaceBound surface_wcn_bound(const double* xyz, const int32_t* tris, size_t ntris);

}  // namespace tetmesh::quality
