// Exact predicates through CGAL's filtered kernel (Epick: a static and an interval filter,
// exact arithmetic as the fallback). The only translation unit of tetmesh that includes CGAL.
#include "geometry/predicates.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>

#include "geometry/expansion.hpp"

namespace tetmesh::geometry {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Point2 = Kernel::Point_2;

Point3 point(const double* p) { return Point3(p[0], p[1], p[2]); }

// Forward error bounds of the plain floating-point determinants below, relative to their
// permanents (Shewchuk, "Adaptive precision floating-point arithmetic and fast robust
// geometric predicates", 1997: the A bounds of orient3d and insphere). When |det| exceeds
// the bound its sign is exact; otherwise (or on overflow: the comparisons fail on inf and
// NaN) CGAL decides. Underflow adds at most a few 2^-1074 to the error, far under the bound
// whenever the bound is above kTinyPermanent.
constexpr double kEps = 1.0 / 9007199254740992.0;  // 2^-53
constexpr double kOrientBound = (7.0 + 56.0 * kEps) * kEps;
constexpr double kInsphereBound = (16.0 + 224.0 * kEps) * kEps;
constexpr double kTinyPermanent = 1e-250;

}  // namespace

int orient3d_filtered(const double* a, const double* b, const double* c, const double* d) {
  // det(a-d, b-d, c-d) = -det(b-a, c-a, d-a).
  const double adx = a[0] - d[0], bdx = b[0] - d[0], cdx = c[0] - d[0];
  const double ady = a[1] - d[1], bdy = b[1] - d[1], cdy = c[1] - d[1];
  const double adz = a[2] - d[2], bdz = b[2] - d[2], cdz = c[2] - d[2];
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  const double det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
  const double permanent = (std::fabs(bdxcdy) + std::fabs(cdxbdy)) * std::fabs(adz) +
                           (std::fabs(cdxady) + std::fabs(adxcdy)) * std::fabs(bdz) +
                           (std::fabs(adxbdy) + std::fabs(bdxady)) * std::fabs(cdz);
  const double bound = kOrientBound * permanent;
  if (!(permanent > kTinyPermanent)) return 2;
  if (det > bound) return -1;
  if (-det > bound) return 1;
  return 2;
}

int insphere_filtered(const double* a, const double* b, const double* c, const double* d,
                      const double* e) {
  const double aex = a[0] - e[0], bex = b[0] - e[0], cex = c[0] - e[0], dex = d[0] - e[0];
  const double aey = a[1] - e[1], bey = b[1] - e[1], cey = c[1] - e[1], dey = d[1] - e[1];
  const double aez = a[2] - e[2], bez = b[2] - e[2], cez = c[2] - e[2], dez = d[2] - e[2];
  const double aexbey = aex * bey, bexaey = bex * aey;
  const double bexcey = bex * cey, cexbey = cex * bey;
  const double cexdey = cex * dey, dexcey = dex * cey;
  const double dexaey = dex * aey, aexdey = aex * dey;
  const double aexcey = aex * cey, cexaey = cex * aey;
  const double bexdey = bex * dey, dexbey = dex * bey;
  const double ab = aexbey - bexaey, bc = bexcey - cexbey, cd = cexdey - dexcey;
  const double da = dexaey - aexdey, ac = aexcey - cexaey, bd = bexdey - dexbey;
  const double abc = aez * bc - bez * ac + cez * ab;
  const double bcd = bez * cd - cez * bd + dez * bc;
  const double cda = cez * da + dez * ac + aez * cd;
  const double dab = dez * ab + aez * bd + bez * da;
  const double alift = aex * aex + aey * aey + aez * aez;
  const double blift = bex * bex + bey * bey + bez * bez;
  const double clift = cex * cex + cey * cey + cez * cez;
  const double dlift = dex * dex + dey * dey + dez * dez;
  const double det = (dlift * abc - clift * dab) + (blift * cda - alift * bcd);
  const double fab = std::fabs(aexbey) + std::fabs(bexaey);
  const double fbc = std::fabs(bexcey) + std::fabs(cexbey);
  const double fcd = std::fabs(cexdey) + std::fabs(dexcey);
  const double fda = std::fabs(dexaey) + std::fabs(aexdey);
  const double fac = std::fabs(aexcey) + std::fabs(cexaey);
  const double fbd = std::fabs(bexdey) + std::fabs(dexbey);
  const double faz = std::fabs(aez), fbz = std::fabs(bez), fcz = std::fabs(cez),
               fdz = std::fabs(dez);
  const double permanent =
      (fcd * fbz + fbd * fcz + fbc * fdz) * alift + (fda * fcz + fac * fdz + fcd * faz) * blift +
      (fab * fdz + fbd * faz + fda * fbz) * clift + (fbc * faz + fac * fbz + fab * fcz) * dlift;
  if (!(permanent > kTinyPermanent)) return 2;
  const double bound = kInsphereBound * permanent;
  // Shewchuk's insphere is positive inside for his positive orientation, which is
  // orient3d < 0 here: the opposite sign of insphere_exact.
  if (det > bound) return -1;
  if (-det > bound) return 1;
  return 2;
}

int compare_xyz(const double* a, const double* b) {
  for (int k = 0; k < 3; ++k) {
    if (a[k] < b[k]) return -1;
    if (a[k] > b[k]) return 1;
  }
  return 0;
}

int orient3d_cgal(const double* a, const double* b, const double* c, const double* d) {
  static const Kernel::Orientation_3 orientation = Kernel().orientation_3_object();
  return static_cast<int>(orientation(point(a), point(b), point(c), point(d)));
}

namespace {

// Our own expansion arithmetic (expansion.cpp) where it is exact, CGAL beyond. Out of line
// so that the filter's path in orient3d stays as short as before (no extra register saves).
__attribute__((noinline)) int orient3d_exact(const double* a, const double* b, const double* c,
                                             const double* d) {
  const int exact = orient3d_expansion(a, b, c, d);
  if (exact != 2) return exact;
  return orient3d_cgal(a, b, c, d);
}

}  // namespace

int orient3d(const double* a, const double* b, const double* c, const double* d) {
  const int fast = orient3d_filtered(a, b, c, d);
  if (fast != 2) return fast;
  return orient3d_exact(a, b, c, d);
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
  const int fast = insphere_filtered(a, b, c, d, e);
  if (fast != 2) return fast;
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
