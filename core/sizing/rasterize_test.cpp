#include "sizing/rasterize.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/status.hpp"

namespace tetmesh::sizing {
namespace {

TEST(NodeEdgeLengths, MeanOfTheIncidentEdges) {
  // A tetrahedron's surface with edges of length 1 (0-1, 0-2, 0-3... not all equal): the
  // right-angle corner at node 0 has edges 1, 1, 1; the others 1, sqrt2, sqrt2.
  const std::vector<double> xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::vector<int32_t> tris = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  const std::vector<double> h = node_edge_lengths(xyz.data(), 4, tris.data(), 4);
  ASSERT_EQ(h.size(), 4u);
  EXPECT_NEAR(h[0], 1.0, 1e-15);
  for (int v = 1; v < 4; ++v) EXPECT_NEAR(h[v], (1.0 + 2.0 * std::sqrt(2.0)) / 3.0, 1e-15);
}

TEST(NodeEdgeLengths, NamesTheTriangleWithAnOutOfRangeNode) {
  const std::vector<double> xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::vector<int32_t> tris = {0, 1, 2, 0, 1, 3};
  try {
    node_edge_lengths(xyz.data(), 3, tris.data(), 2);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("triangle 1"), std::string::npos);
  }
}

TEST(ChooseVoxelSize, HalfTheSmallestSizeWithinTheBudget) {
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  SizingParams p;
  EXPECT_DOUBLE_EQ(choose_voxel_size(lo, hi, 0.1, 2, p), 0.05);
  p.max_voxels = 1000;  // 0.05 would need 25^3
  const double dx = choose_voxel_size(lo, hi, 0.1, 2, p);
  EXPECT_GT(dx, 0.05);
  const double per_axis = std::ceil(1.0 / dx) + 5.0;
  EXPECT_LE(per_axis * per_axis * per_axis, 1000.0);
  p.voxel_size = 0.3;
  EXPECT_EQ(choose_voxel_size(lo, hi, 0.1, 2, p), 0.3);
}

TEST(RasterizePoints, EachPointsSizeReachesTheVoxelsAroundIt) {
  const std::vector<double> xyz = {0, 0, 0, 1, 1, 1, 0.5, 0.5, 0.5};
  const std::vector<double> sizes = {0.2, 0.4, 0.1};
  SizingParams p;
  const DenseField f = rasterize_points(xyz.data(), sizes.data(), 3, p);
  EXPECT_DOUBLE_EQ(p.hmax, 0.4);
  EXPECT_DOUBLE_EQ(p.voxel_size, 0.05);
  int at_smallest = 0;
  for (float v : f.values) {
    EXPECT_GE(v, 0.1f);
    EXPECT_LE(v, 0.4f);
    at_smallest += v == 0.1f;
  }
  EXPECT_GE(at_smallest, 1);
  EXPECT_LE(at_smallest, 8);
}

TEST(RasterizePoints, NamesThePointWithABadSize) {
  const std::vector<double> xyz = {0, 0, 0, 1, 1, 1, 0.5, 0.5, 0.5};
  for (double bad : {-0.1, 0.0, std::nan("")}) {
    const std::vector<double> sizes = {0.2, bad, 0.1};
    SizingParams p;
    try {
      rasterize_points(xyz.data(), sizes.data(), 3, p);
      ADD_FAILURE() << "accepted size " << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.status(), Status::kInvalidArgument);
      EXPECT_NE(std::string(e.what()).find("point 1"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace tetmesh::sizing
