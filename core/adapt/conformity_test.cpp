#include "adapt/conformity.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "adapt/adapt_test_util.hpp"

namespace tetmesh::adapt {
namespace {

TEST(RatioStats, QuantilesAndFractions) {
  const RatioStats s = ratio_stats({0.5, 1.0, 1.0, 2.0, 1.2});
  EXPECT_EQ(s.edges, 5);
  EXPECT_EQ(s.min, 0.5);
  EXPECT_EQ(s.max, 2.0);
  EXPECT_EQ(s.median, 1.0);
  EXPECT_DOUBLE_EQ(s.mean, 5.7 / 5);
  EXPECT_DOUBLE_EQ(s.within, 0.6);
  EXPECT_DOUBLE_EQ(s.too_short, 0.2);
  EXPECT_DOUBLE_EQ(s.too_long, 0.2);
  EXPECT_DOUBLE_EQ(s.q25, 1.0);
  EXPECT_DOUBLE_EQ(s.q75, 1.2);
  EXPECT_DOUBLE_EQ(s.q10, 0.7);  // between 0.5 and 1.0 at 0.4
  EXPECT_EQ(ratio_stats({}).edges, 0);
}

TEST(SizeConformity, UnitCubeEdgesAgainstAUniformSize) {
  // 12 cube edges (1), 6 face diagonals (sqrt2), one main diagonal (sqrt3).
  const TetMesh m = adapt_test::tagged_box(1, 0.0);
  const RatioStats s = size_conformity(m, sizing::UniformSizing(1.0));
  EXPECT_EQ(s.edges, 19);
  EXPECT_DOUBLE_EQ(s.max, std::sqrt(3.0));
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.within, 18.0 / 19.0);
  int64_t inverted = -1;
  EXPECT_GT(max_wcn(m, &inverted), 1.0);
  EXPECT_EQ(inverted, 0);
}

}  // namespace
}  // namespace tetmesh::adapt
