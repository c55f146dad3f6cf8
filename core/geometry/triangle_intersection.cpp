// Exact triangle-triangle tests. Two closed, non-coplanar triangles meet iff an edge of one
// meets the other (the ends of their common segment lie on edges). Coplanar cases are
// decided in the coordinate plane where the triangle does not degenerate.
#include "geometry/triangle_intersection.hpp"

#include <algorithm>

#include "geometry/predicates.hpp"

namespace tetmesh::geometry {
namespace {

// The projection axis to drop for triangle (a, b, c): one where it keeps its area.
int drop_axis(const double* a, const double* b, const double* c) {
  for (int k = 2; k >= 0; --k) {
    if (orient2d_projected(a, b, c, k) != 0) return k;
  }
  return 2;  // degenerate: callers exclude this
}

// Closed 2D point-in-triangle in the projection dropping `drop` (p coplanar with abc).
bool point_in_triangle(const double* p, const double* a, const double* b, const double* c,
                       int drop) {
  const int s = orient2d_projected(a, b, c, drop);
  return s * orient2d_projected(a, b, p, drop) >= 0 && s * orient2d_projected(b, c, p, drop) >= 0 &&
         s * orient2d_projected(c, a, p, drop) >= 0;
}

// p on the closed segment (a, b), all three collinear in the projection.
bool between(const double* p, const double* a, const double* b, int drop) {
  for (int k = 0; k < 3; ++k) {
    if (k == drop) continue;
    if (p[k] < std::min(a[k], b[k]) || p[k] > std::max(a[k], b[k])) return false;
  }
  return true;
}

// Closed 2D segment-segment test in the projection dropping `drop`.
bool segments_intersect(const double* p, const double* q, const double* a, const double* b,
                        int drop) {
  const int o1 = orient2d_projected(p, q, a, drop), o2 = orient2d_projected(p, q, b, drop);
  const int o3 = orient2d_projected(a, b, p, drop), o4 = orient2d_projected(a, b, q, drop);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && between(a, p, q, drop)) || (o2 == 0 && between(b, p, q, drop)) ||
         (o3 == 0 && between(p, a, b, drop)) || (o4 == 0 && between(q, a, b, drop));
}

// Closed segment (p, q) against closed triangle t.
bool segment_meets_triangle(const double* p, const double* q, const double* const t[3]) {
  const int op = orient3d(t[0], t[1], t[2], p), oq = orient3d(t[0], t[1], t[2], q);
  if (op * oq > 0) return false;
  if (op == 0 && oq == 0) {  // coplanar
    const int drop = drop_axis(t[0], t[1], t[2]);
    if (point_in_triangle(p, t[0], t[1], t[2], drop) ||
        point_in_triangle(q, t[0], t[1], t[2], drop)) {
      return true;
    }
    for (int e = 0; e < 3; ++e) {
      if (segments_intersect(p, q, t[e], t[(e + 1) % 3], drop)) return true;
    }
    return false;
  }
  // The segment's line crosses the plane at one point, inside the segment: it is in the
  // triangle iff the line passes on the same side of all three edges (or on them).
  const int s1 = orient3d(p, q, t[0], t[1]), s2 = orient3d(p, q, t[1], t[2]),
            s3 = orient3d(p, q, t[2], t[0]);
  return (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
}

// Whether the closed segment from the shared vertex u to p enters triangle (u, q, r) beyond
// u: p must be in that triangle's plane and in its closed angle at u.
bool enters_corner(const double* u, const double* p, const double* q, const double* r) {
  if (orient3d(u, q, r, p) != 0) return false;
  const int drop = drop_axis(u, q, r);
  const int s = orient2d_projected(u, q, r, drop);
  return s * orient2d_projected(u, q, p, drop) >= 0 && s * orient2d_projected(u, p, r, drop) >= 0;
}

// Whether every point of `points` lies strictly on one side of triangle t's plane.
bool strictly_one_side(const double* const t[3], const double* const* points, int n) {
  const int first = orient3d(t[0], t[1], t[2], points[0]);
  if (first == 0) return false;
  for (int i = 1; i < n; ++i) {
    if (orient3d(t[0], t[1], t[2], points[i]) != first) return false;
  }
  return true;
}

}  // namespace

bool triangles_intersect(const double* const a[3], const double* const b[3]) {
  // Most candidate pairs are separated by one of the two planes: a quick exit.
  if (strictly_one_side(a, b, 3) || strictly_one_side(b, a, 3)) return false;
  for (int e = 0; e < 3; ++e) {
    if (segment_meets_triangle(a[e], a[(e + 1) % 3], b)) return true;
    if (segment_meets_triangle(b[e], b[(e + 1) % 3], a)) return true;
  }
  return false;
}

bool triangles_improperly_intersect(const double* const a[3], const int32_t ia[3],
                                    const double* const b[3], const int32_t ib[3]) {
  int shared = 0, sa[3] = {-1, -1, -1}, sb[3] = {-1, -1, -1};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (ia[i] == ib[j]) {
        sa[shared] = i;
        sb[shared] = j;
        ++shared;
      }
    }
  }
  if (shared == 0) return triangles_intersect(a, b);
  if (shared >= 3) return true;
  if (shared == 2) {
    // Apexes c (of a) and r (of b) opposite the shared edge (u, v): the triangles overlap
    // iff they are coplanar and on the same side of the edge.
    const int ca = 3 - sa[0] - sa[1], cb = 3 - sb[0] - sb[1];
    const double* u = a[sa[0]];
    const double* v = a[sa[1]];
    if (orient3d(u, v, a[ca], b[cb]) != 0) return false;
    const int drop = drop_axis(u, v, a[ca]);
    return orient2d_projected(u, v, a[ca], drop) == orient2d_projected(u, v, b[cb], drop);
  }
  // One shared vertex u: a = (u, p1, p2), b = (u, q1, q2).
  const double* u = a[sa[0]];
  const double* p1 = a[(sa[0] + 1) % 3];
  const double* p2 = a[(sa[0] + 2) % 3];
  const double* q1 = b[(sb[0] + 1) % 3];
  const double* q2 = b[(sb[0] + 2) % 3];
  // If b's other corners are strictly on one side of a's plane, b meets that plane only at
  // u (and the same the other way round).
  const double* const qs[2] = {q1, q2};
  const double* const ps[2] = {p1, p2};
  if (strictly_one_side(a, qs, 2) || strictly_one_side(b, ps, 2)) return false;
  if (segment_meets_triangle(p1, p2, b) || segment_meets_triangle(q1, q2, a)) return true;
  return enters_corner(u, p1, q1, q2) || enters_corner(u, p2, q1, q2) ||
         enters_corner(u, q1, p1, p2) || enters_corner(u, q2, p1, p2);
}

}  // namespace tetmesh::geometry
