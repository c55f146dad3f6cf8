#include "topology/ring_triangulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include "quality/quality.hpp"

namespace tetmesh {
namespace {

// Ring of n nodes around the z axis edge a = (0,0,h), b = (0,0,-h), wobbled radially and
// vertically, in the orientation orient3d(a, b, r_i, r_{i+1}) > 0.
std::vector<double> ring_points(int n, double h, uint32_t seed) {
  std::vector<double> xyz = {0, 0, h, 0, 0, -h};
  uint32_t s = seed;
  auto rnd = [&s]() {
    s = s * 1664525u + 1013904223u;
    return (s >> 8) / 16777216.0;
  };
  for (int i = 0; i < n; ++i) {
    const double angle = -2 * M_PI * (i + 0.3 * (rnd() - 0.5)) / n;
    const double r = 1 + 0.3 * (rnd() - 0.5);
    xyz.insert(xyz.end(), {r * std::cos(angle), r * std::sin(angle), 0.3 * (rnd() - 0.5)});
  }
  return xyz;
}

// Min-max over every triangulation of the polygon i..j, by brute-force recursion.
double brute_force(RingTriangulator& t, int i, int j) {
  if (j - i < 2) return 0;
  double best = std::numeric_limits<double>::infinity();
  for (int k = i + 1; k < j; ++k) {
    const double c = t.triangle_cost(i, k, j);
    if (c >= 1) continue;
    best = std::min(best, std::max({c, brute_force(t, i, k), brute_force(t, k, j)}));
  }
  return best;
}

TEST(RingTriangulation, OptimalMatchesBruteForceOnRandomRings) {
  for (int n = 3; n <= 8; ++n)
    for (uint32_t seed = 1; seed <= 20; ++seed) {
      const std::vector<double> xyz = ring_points(n, 0.8, seed * 31 + n);
      std::vector<int32_t> ring(n);
      for (int i = 0; i < n; ++i) ring[i] = 2 + i;
      RingTriangulator t(xyz.data(), 0, 1, ring, quality::cost);
      const double expected = brute_force(t, 0, n - 1);
      RingTriangulation result;
      const bool ok = t.optimal(std::numeric_limits<double>::infinity(), result);
      ASSERT_EQ(ok, std::isfinite(expected)) << "n=" << n << " seed=" << seed;
      if (!ok) continue;
      EXPECT_DOUBLE_EQ(result.max_cost, expected);
      EXPECT_EQ(result.triangles.size(), static_cast<size_t>(n - 2));
      std::vector<int32_t> tets;
      t.tets_of(result, tets);
      for (size_t k = 0; k < tets.size(); k += 4) {
        const double* p[4];
        for (int i = 0; i < 4; ++i) p[i] = &xyz[3 * tets[k + i]];
        EXPECT_LT(quality::cost(p[0], p[1], p[2], p[3]), 1) << "new tet " << k / 4 << " not valid";
      }
      // The seed's ear clipping + swaps is never better than the optimum.
      RingTriangulation seed_result;
      if (t.ear_clip_then_swap(1e-9, seed_result)) {
        EXPECT_GE(seed_result.max_cost, result.max_cost);
      }
    }
}

// The dynamic program without any pruning, on triangle_cost() (both tets of every triangle):
// what optimal() must give bit for bit, whatever it skips.
bool unpruned_optimal(RingTriangulator& t, int n, double bound, RingTriangulation& out) {
  std::vector<double> best(n * n, 0.0);
  std::vector<int> split(n * n, -1);
  for (int len = 2; len < n; ++len)
    for (int i = 0; i + len < n; ++i) {
      const int j = i + len;
      double value = std::numeric_limits<double>::infinity();
      for (int k = i + 1; k < j; ++k) {
        const double c = std::max({best[i * n + k], best[k * n + j], t.triangle_cost(i, k, j)});
        if (c < value && c < bound && c < 1) {
          value = c;
          split[i * n + j] = k;
        }
      }
      best[i * n + j] = value;
    }
  if (!(best[n - 1] < bound)) return false;
  out.max_cost = best[n - 1];
  out.triangles.clear();
  std::vector<std::pair<int, int>> stack = {{0, n - 1}};
  while (!stack.empty()) {
    auto [i, j] = stack.back();
    stack.pop_back();
    if (j - i < 2) continue;
    const int k = split[i * n + j];
    out.triangles.push_back({i, k, j});
    stack.push_back({i, k});
    stack.push_back({k, j});
  }
  return true;
}

// quality::cost through a pointer that is not &quality::cost: the triangulator calls it.
double called_cost(const double* p0, const double* p1, const double* p2, const double* p3) {
  return quality::cost(p0, p1, p2, p3);
}

// optimal() skips a triangle's second tet when the first alone reaches the best so far or
// the bound, tries only the splits whose two sub-polygons are below the bound (bit masks)
// and evaluates quality::cost inline: none may change the triangulation, its cost's bits or
// the tie-breaks, at any bound.
TEST(RingTriangulation, PrunedInlineSearchMatchesTheUnprunedOneBitForBit) {
  RingWorkspace workspace;
  int found = 0, refused = 0;
  // Up to 12 nodes (the default max_ring), and rings of more than 64 (no split masks).
  for (int n : {3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 65, 70})
    for (uint32_t seed = 1; seed <= (n > 12 ? 3u : 25u); ++seed) {
      const std::vector<double> xyz = ring_points(n, 0.5 + 0.05 * (seed % 7), seed * 13 + n);
      std::vector<int32_t> ring(n);
      for (int i = 0; i < n; ++i) ring[i] = 2 + i;
      RingTriangulator reference(xyz.data(), 0, 1, ring, called_cost);
      RingTriangulation optimum;
      const bool any =
          unpruned_optimal(reference, n, std::numeric_limits<double>::infinity(), optimum);
      const double top = any ? optimum.max_cost : 0.9;
      for (double bound : {std::numeric_limits<double>::infinity(), 1.0, top + 1e-12, top,
                           0.5 * top, top + 0.5 * (1 - top)}) {
        RingTriangulation expected, inlined, called;
        const bool ok = unpruned_optimal(reference, n, bound, expected);
        RingTriangulator fast(xyz.data(), 0, 1, ring, quality::cost, &workspace);
        RingTriangulator slow(xyz.data(), 0, 1, ring, called_cost);
        ASSERT_EQ(fast.optimal(bound, inlined), ok) << "n=" << n << " seed=" << seed;
        ASSERT_EQ(slow.optimal(bound, called), ok) << "n=" << n << " seed=" << seed;
        (ok ? found : refused) += 1;
        if (!ok) continue;
        EXPECT_EQ(std::memcmp(&inlined.max_cost, &expected.max_cost, sizeof(double)), 0);
        EXPECT_EQ(std::memcmp(&called.max_cost, &expected.max_cost, sizeof(double)), 0);
        EXPECT_EQ(inlined.triangles, expected.triangles);
        EXPECT_EQ(called.triangles, expected.triangles);
      }
    }
  EXPECT_GT(found, 0);
  EXPECT_GT(refused, 0);
}

TEST(RingTriangulation, BoundPrunesTriangulations) {
  const std::vector<double> xyz = ring_points(6, 0.8, 5);
  std::vector<int32_t> ring = {2, 3, 4, 5, 6, 7};
  RingTriangulator t(xyz.data(), 0, 1, ring, quality::cost);
  RingTriangulation result;
  ASSERT_TRUE(t.optimal(std::numeric_limits<double>::infinity(), result));
  RingTriangulation bounded;
  EXPECT_FALSE(t.optimal(result.max_cost, bounded));  // strictly below the optimum: none
  EXPECT_TRUE(t.optimal(result.max_cost + 1e-12, bounded));
}

// optimal() may leave triangles marked "out at this bound" (only their first tet evaluated):
// a later call with a looser bound, a shared workspace and triangle_cost() must all still see
// the exact costs.
TEST(RingTriangulation, TightBoundThenLooseBoundMatchesAFreshSearch) {
  RingWorkspace workspace;
  for (int n = 4; n <= 9; ++n)
    for (uint32_t seed = 1; seed <= 10; ++seed) {
      const std::vector<double> xyz = ring_points(n, 0.8, seed * 17 + n);
      std::vector<int32_t> ring(n);
      for (int i = 0; i < n; ++i) ring[i] = 2 + i;
      RingTriangulator fresh(xyz.data(), 0, 1, ring, quality::cost);
      RingTriangulation expected;
      const bool ok = fresh.optimal(std::numeric_limits<double>::infinity(), expected);
      RingTriangulator reused(xyz.data(), 0, 1, ring, quality::cost, &workspace);
      RingTriangulation tight, loose;
      EXPECT_FALSE(reused.optimal(ok ? expected.max_cost * 0.5 : 0.05, tight));
      ASSERT_EQ(reused.optimal(std::numeric_limits<double>::infinity(), loose), ok)
          << "n=" << n << " seed=" << seed;
      if (ok) {
        EXPECT_EQ(loose.max_cost, expected.max_cost);
        EXPECT_EQ(loose.triangles, expected.triangles);
      }
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
          for (int k = j + 1; k < n; ++k)
            EXPECT_EQ(reused.triangle_cost(i, j, k), fresh.triangle_cost(i, j, k));
    }
}

}  // namespace
}  // namespace tetmesh
