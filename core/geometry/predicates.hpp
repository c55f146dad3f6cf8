// Exact geometric predicates on double coordinates (3 doubles per point). The only user of
// CGAL is predicates.cpp; callers never see CGAL types.
//
// Signs follow the convention of common/geometry.hpp: orient3d(a, b, c, d) > 0 when
// det(b-a, c-a, d-a) > 0 (the orientation tetmesh stores for a tet). The results are exact
// (a floating-point filter first, exact arithmetic only when the filter cannot decide).
#pragma once

namespace tetmesh::geometry {

// Sign (-1, 0, +1) of det(b-a, c-a, d-a), exact: 0 means exactly coplanar.
int orient3d(const double* a, const double* b, const double* c, const double* d);

// Sign of the 2D orientation of (a, b, c) projected on the coordinate plane that drops
// axis `drop` (0, 1 or 2): exact, 0 means exactly collinear in that projection.
int orient2d_projected(const double* a, const double* b, const double* c, int drop);

// True when a, b, c are exactly collinear (in 3D).
bool collinear(const double* a, const double* b, const double* c);

// Sign of the insphere test without perturbation: for orient3d(a, b, c, d) > 0, +1 when e is
// strictly inside the sphere through a, b, c, d, -1 outside, 0 on it. The sign flips with
// every swap of two arguments (it is a 5x5 determinant of lifted points).
int insphere_exact(const double* a, const double* b, const double* c, const double* d,
                   const double* e);

// insphere with symbolic perturbation: each point p is lifted to |p|^2 + eps^k(p), where the
// rank k(p) orders points lexicographically by (x, y, z), so the result is never 0 unless
// all five points are coplanar or two coincide. Antisymmetric under argument swaps and
// consistent for every ordering of the same five points (the perturbation belongs to the
// points, not to the argument positions).
int insphere(const double* a, const double* b, const double* c, const double* d, const double* e);

// The floating-point filters in front of orient3d and insphere_exact: the exact sign when
// the plain determinant is farther from 0 than its forward error bound, else 2.
int orient3d_filtered(const double* a, const double* b, const double* c, const double* d);
int insphere_filtered(const double* a, const double* b, const double* c, const double* d,
                      const double* e);

// CGAL's exact orient3d alone (its own filters, then exact arithmetic): orient3d's fallback
// outside orient3d_expansion's range, and the reference that tests check it against.
int orient3d_cgal(const double* a, const double* b, const double* c, const double* d);

// Lexicographic (x, then y, then z) comparison: -1, 0, +1.
int compare_xyz(const double* a, const double* b);

}  // namespace tetmesh::geometry
