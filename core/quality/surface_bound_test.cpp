// Tests of the surface's WCN bound: 1 for an equilateral triangle, never above a brute-force
// grid search over the apex (and close to it), invariant under scaling, +inf for degenerate
// triangles, and the max over a surface.
#include "quality/surface_bound.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "quality/quality.hpp"

namespace tetmesh::quality {
namespace {

// The lowest WCN over a grid of apexes around the triangle (both sides: WCN is
// reflection-invariant, and the positive side is the one with J > 0).
double brute_force_bound(const double* a, const double* b, const double* c, int n) {
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::min({a[k], b[k], c[k]});
    hi[k] = std::max({a[k], b[k], c[k]});
  }
  double extent = 0;
  for (int k = 0; k < 3; ++k) extent = std::max(extent, hi[k] - lo[k]);
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int l = 0; l <= n; ++l) {
        const double d[3] = {lo[0] - extent + 3 * extent * i / n,
                             lo[1] - extent + 3 * extent * j / n,
                             lo[2] - extent + 3 * extent * l / n};
        best = std::min({best, wcn(a, b, c, d), wcn(a, c, b, d)});
      }
  return best;
}

TEST(SurfaceBound, EquilateralTriangleGivesOne) {
  const double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0.5, std::sqrt(3.0) / 2, 0};
  double apex[3];
  EXPECT_NEAR(best_apex_wcn(a, b, c, apex), 1.0, 1e-9);
  // The regular tet's apex: above the centroid at height sqrt(2/3).
  EXPECT_NEAR(apex[0], 0.5, 1e-5);
  EXPECT_NEAR(apex[1], std::sqrt(3.0) / 6, 1e-5);
  EXPECT_NEAR(std::fabs(apex[2]), std::sqrt(2.0 / 3.0), 1e-5);
}

TEST(SurfaceBound, NeverAboveABruteForceGridAndCloseToIt) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 12; ++trial) {
    double p[3][3];
    for (auto& q : p)
      for (double& x : q) x = u(rng);
    const double bound = best_apex_wcn(p[0], p[1], p[2]);
    const double grid = brute_force_bound(p[0], p[1], p[2], 60);
    ASSERT_TRUE(std::isfinite(bound));
    EXPECT_GE(bound, 1.0 - 1e-12);
    EXPECT_LE(bound, grid * (1 + 1e-12)) << "trial " << trial;
    EXPECT_GE(bound, grid * (1 - 0.02)) << "trial " << trial;
  }
}

TEST(SurfaceBound, ObtuseSliverTriangleHasAHighBound) {
  // A 150-degree triangle: no apex makes a good tet on it.
  const double a[3] = {0, 0, 0}, b[3] = {2, 0, 0}, c[3] = {1, std::tan(M_PI / 12), 0};
  const double bound = best_apex_wcn(a, b, c);
  EXPECT_GT(bound, 1.5);
  EXPECT_LE(bound, brute_force_bound(a, b, c, 60) * (1 + 1e-12));
}

TEST(SurfaceBound, ScaleAndTranslationInvariant) {
  const double a[3] = {0, 0, 0}, b[3] = {1, 0.2, 0}, c[3] = {0.3, 0.7, 0.1};
  const double s = 1e-4, t = 1e3;
  const double as[3] = {a[0] * s + t, a[1] * s, a[2] * s},
               bs[3] = {b[0] * s + t, b[1] * s, b[2] * s},
               cs[3] = {c[0] * s + t, c[1] * s, c[2] * s};
  EXPECT_NEAR(best_apex_wcn(a, b, c), best_apex_wcn(as, bs, cs), 1e-6);
}

TEST(SurfaceBound, DegenerateTriangleIsInfinite) {
  const double a[3] = {0, 0, 0}, b[3] = {1, 1, 1}, c[3] = {2, 2, 2};
  EXPECT_TRUE(std::isinf(best_apex_wcn(a, b, c)));
  EXPECT_TRUE(std::isinf(best_apex_wcn(a, a, b)));
}

TEST(SurfaceBound, SurfaceBoundIsTheWorstTriangle) {
  // A regular tet's four faces (bound 1) plus one separate flat-ish triangle.
  const double xyz[] = {1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1, 5, 0, 0, 7, 0, 0, 6, 0.2, 0};
  const int32_t tris[] = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2, 4, 5, 6};
  const SurfaceBound regular = surface_wcn_bound(xyz, tris, 4);
  EXPECT_NEAR(regular.bound, 1.0, 1e-9);
  const SurfaceBound all = surface_wcn_bound(xyz, tris, 5);
  EXPECT_EQ(all.triangle, 4);
  EXPECT_NEAR(all.bound, best_apex_wcn(xyz + 12, xyz + 15, xyz + 18), 0);
  EXPECT_EQ(surface_wcn_bound(xyz, tris, 0).triangle, -1);
}

}  // namespace
}  // namespace tetmesh::quality
