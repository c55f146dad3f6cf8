// Exact predicates through CGAL's filtered kernel (Epick: a static and an interval filter,
// exact arithmetic as the fallback). The only translation unit of tetmesh that includes CGAL.
#include "geometry/predicates.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>

namespace tetmesh::geometry {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Point2 = Kernel::Point_2;

Point3 point(const double* p) { return Point3(p[0], p[1], p[2]); }

}  // namespace

int compare_xyz(const double* a, const double* b) {
  for (int k = 0; k < 3; ++k) {
    if (a[k] < b[k]) return -1;
    if (a[k] > b[k]) return 1;
  }
  return 0;
}

int orient3d(const double* a, const double* b, const double* c, const double* d) {
  static const Kernel::Orientation_3 orientation = Kernel().orientation_3_object();
  return static_cast<int>(orientation(point(a), point(b), point(c), point(d)));
}

int orient2d_projected(const double* a, const double* b, const double* c, int drop) {
  const int i = drop == 0 ? 1 : 0;
  const int j = drop == 2 ? 1 : 2;
  static const Kernel::Orientation_2 orientation = Kernel().orientation_2_object();
  return static_cast<int>(orientation(Point2(a[i], a[j]), Point2(b[i], b[j]), Point2(c[i], c[j])));
}

bool collinear(const double* a, const double* b, const double* c) {
  static const Kernel::Collinear_3 is_collinear = Kernel().collinear_3_object();
  return is_collinear(point(a), point(b), point(c));
}

int insphere_exact(const double* a, const double* b, const double* c, const double* d,
                   const double* e) {
  // CGAL's side_of_oriented_sphere: ON_POSITIVE_SIDE is inside for a positive (a, b, c, d).
  static const Kernel::Side_of_oriented_sphere_3 side = Kernel().side_of_oriented_sphere_3_object();
  return static_cast<int>(side(point(a), point(b), point(c), point(d), point(e)));
}

int insphere(const double* a, const double* b, const double* c, const double* d, const double* e) {
  const int exact = insphere_exact(a, b, c, d, e);
  if (exact != 0) return exact;
  // Degenerate: the sign of the perturbed determinant is the sign of the first non-zero
  // coefficient of eps^k, taken over the points from the most perturbed (lexicographically
  // largest) down. The coefficient of point p's lift is the cofactor of its row: for the
  // query e it is -orient3d(a, b, c, d), for any other point orient3d with e put in its
  // place (raising e's lift moves it out of the sphere).
  const double* pts[5] = {a, b, c, d, e};
  int order[5] = {0, 1, 2, 3, 4};
  std::sort(order, order + 5, [&](int i, int j) { return compare_xyz(pts[i], pts[j]) > 0; });
  for (int k = 0; k + 1 < 5; ++k) {
    if (compare_xyz(pts[order[k]], pts[order[k + 1]]) == 0) return 0;  // repeated point
  }
  for (const int who : order) {
    int sign = 0;
    if (who == 4) {
      sign = -orient3d(a, b, c, d);
    } else {
      const double* q[4] = {a, b, c, d};
      q[who] = e;
      sign = orient3d(q[0], q[1], q[2], q[3]);
    }
    if (sign != 0) return sign;
  }
  return 0;  // all five coplanar
}

}  // namespace tetmesh::geometry
