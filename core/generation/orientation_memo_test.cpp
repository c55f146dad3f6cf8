#include "generation/orientation_memo.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <vector>

#include "geometry/predicates.hpp"

namespace tetmesh::generation {
namespace {

// A 3x3x3 lattice with coordinates 0.1 * {0, 1, 2} (inexact in binary, so the filter often
// fails on its many coplanar and collinear quadruples), plus two points a rounding step off
// its planes.
std::vector<double> degenerate_lattice() {
  std::vector<double> xyz;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) xyz.insert(xyz.end(), {0.1 * i, 0.1 * j, 0.1 * k});
  xyz.insert(xyz.end(), {0.1, 0.1, 0.1 + 0x1p-55, 0.2 - 0x1p-54, 0.1, 0.0});
  return xyz;
}

// Every permutation of every sampled quadruple, asked of one memo (so later permutations hit
// the entries earlier ones made), gives geometry::orient3d's sign.
TEST(OrientationMemo, SignsMatchOrient3dForAllPermutationsOnADegenerateLattice) {
  const std::vector<double> xyz = degenerate_lattice();
  const int32_t n = static_cast<int32_t>(xyz.size() / 3);
  OrientationMemo memo(6);  // small: collisions replace entries too
  int64_t zero = 0, nonzero = 0;
  for (int32_t a = 0; a < n; ++a)
    for (int32_t b = a + 1; b < n; b += 2)
      for (int32_t c = b + 1; c < n; c += 3)
        for (int32_t d = c + 1; d < n; d += 2) {
          std::array<int32_t, 4> q = {a, b, c, d};
          do {
            const double *pa = &xyz[3 * q[0]], *pb = &xyz[3 * q[1]], *pc = &xyz[3 * q[2]],
                         *pd = &xyz[3 * q[3]];
            const int expected = geometry::orient3d(pa, pb, pc, pd);
            ASSERT_EQ(memo.orient3d(q[0], q[1], q[2], q[3], pa, pb, pc, pd), expected);
            ++(expected == 0 ? zero : nonzero);
          } while (std::next_permutation(q.begin(), q.end()));
        }
  EXPECT_GT(zero, 1000);
  EXPECT_GT(nonzero, 1000);
  EXPECT_GT(memo.hits, 1000);  // the permutations of a filter-failing quadruple hit
  EXPECT_GT(memo.misses, 0);
}

// A repeated node gives 0 in every order, from the memo too.
TEST(OrientationMemo, RepeatedNodeIsFlatInEveryOrder) {
  const std::vector<double> xyz = degenerate_lattice();
  OrientationMemo memo(4);
  std::array<int32_t, 4> q = {1, 5, 5, 13};
  do {
    EXPECT_EQ(memo.orient3d(q[0], q[1], q[2], q[3], &xyz[3 * q[0]], &xyz[3 * q[1]], &xyz[3 * q[2]],
                            &xyz[3 * q[3]]),
              0);
  } while (std::next_permutation(q.begin(), q.end()));
}

// After forget_all a node may have moved: the memo answers for the new coordinates.
TEST(OrientationMemo, ForgetAllAnswersForMovedCoordinates) {
  std::vector<double> xyz = {0, 0, 0, 0.1, 0, 0, 0, 0.1, 0, 0.1, 0.1, 0};  // coplanar
  OrientationMemo memo(4);
  const auto ask = [&] { return memo.orient3d(0, 1, 2, 3, &xyz[0], &xyz[3], &xyz[6], &xyz[9]); };
  ASSERT_EQ(ask(), 0);
  ASSERT_EQ(ask(), 0);
  xyz[11] = 0x1p-60;  // node 3 moves a hair above the plane
  memo.forget_all();
  EXPECT_EQ(ask(), geometry::orient3d(&xyz[0], &xyz[3], &xyz[6], &xyz[9]));
  EXPECT_EQ(ask(), 1);
}

}  // namespace
}  // namespace tetmesh::generation
