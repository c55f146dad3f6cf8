#include "locate/tet_locator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace tetmesh::locate {
namespace {

// n^3 cells of [0, 1]^3, each split into the 6 Kuhn tets along its main diagonal.
struct Grid {
  std::vector<double> xyz;
  std::vector<int32_t> tets;
};

Grid kuhn_grid(int n) {
  Grid g;
  const auto id = [n](int i, int j, int k) { return int32_t((k * (n + 1) + j) * (n + 1) + i); };
  for (int k = 0; k <= n; ++k) {
    for (int j = 0; j <= n; ++j) {
      for (int i = 0; i <= n; ++i) {
        g.xyz.insert(g.xyz.end(), {double(i) / n, double(j) / n, double(k) / n});
      }
    }
  }
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        for (const auto& perm : perms) {
          int c[3] = {i, j, k};
          g.tets.push_back(id(c[0], c[1], c[2]));
          for (int step = 0; step < 3; ++step) {
            ++c[perm[step]];
            g.tets.push_back(id(c[0], c[1], c[2]));
          }
        }
      }
    }
  }
  return g;
}

TEST(TetLocator, FindsTheTetOfRandomPointsWithExactBarycentrics) {
  const Grid g = kuhn_grid(5);
  const TetLocator locator(g.xyz.data(), g.xyz.size() / 3, g.tets.data(), g.tets.size() / 4);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 3000; ++trial) {
    const double p[3] = {u(rng), u(rng), u(rng)};
    const TetHit hit = locator.locate(p);
    ASSERT_GE(hit.tet, 0) << trial;
    double sum = 0, q[3] = {0, 0, 0};
    for (int c = 0; c < 4; ++c) {
      EXPECT_GE(hit.bary[c], 0.0);
      sum += hit.bary[c];
      const double* x = &g.xyz[3 * g.tets[4 * hit.tet + c]];
      for (int k = 0; k < 3; ++k) q[k] += hit.bary[c] * x[k];
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(q[k], p[k], 1e-12);
  }
}

TEST(TetLocator, NodesFacesAndOutsidePoints) {
  const Grid g = kuhn_grid(3);
  const TetLocator locator(g.xyz.data(), g.xyz.size() / 3, g.tets.data(), g.tets.size() / 4);
  // A node and a point on a shared face belong to some tet, with one coordinate 1 or 0.
  const double node[3] = {1.0 / 3, 2.0 / 3, 1.0 / 3};
  const TetHit at_node = locator.locate(node);
  ASSERT_GE(at_node.tet, 0);
  EXPECT_NEAR(*std::max_element(at_node.bary.begin(), at_node.bary.end()), 1.0, 1e-12);
  const double on_face[3] = {0.5, 0.5, 0.5};  // on the cells' diagonal planes
  EXPECT_GE(locator.locate(on_face).tet, 0);
  const double outside[][3] = {{1.1, 0.5, 0.5}, {-1e-6, 0.2, 0.2}, {5, 5, 5}};
  for (const auto& p : outside) EXPECT_EQ(locator.locate(p).tet, -1);
  // Within the tolerance of the boundary counts as inside.
  const double grazing[3] = {1 + 1e-14, 0.5, 0.5};
  EXPECT_GE(locator.locate(grazing, 1e-12).tet, 0);
  EXPECT_EQ(locator.locate(grazing, 0).tet, -1);
}

}  // namespace
}  // namespace tetmesh::locate
