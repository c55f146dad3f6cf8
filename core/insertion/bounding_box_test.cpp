#include "insertion/bounding_box.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/status.hpp"
#include "insertion/insertion_test_util.hpp"
#include "mesh/mesh_builders.hpp"

namespace tetmesh {
namespace {

TEST(BoundingBox, EnclosesPointsWithMargin) {
  const std::vector<double> pts = {0, 0, 0, 2, 1, 0.5, 1, -1, 3};
  for (BoxSplit split : {BoxSplit::kDelaunay, BoxSplit::kFiveTets}) {
    const TetMesh m = bounding_box_mesh(pts, 0.25, split);
    ASSERT_TRUE(m.check().ok) << m.check().message;
    EXPECT_EQ(m.live_tet_count(), split == BoxSplit::kFiveTets ? 5 : 6);
    EXPECT_EQ(m.node_count(), kBoxCornerCount + 3);
    // extent 3 (z), margin 0.75 on every side
    EXPECT_DOUBLE_EQ(m.node(0)[0], -0.75);
    EXPECT_DOUBLE_EQ(m.node(7)[2], 3.75);
    EXPECT_NEAR(m.total_volume(), 3.5 * 3.5 * 4.5, 1e-12);
    for (int32_t t = 0; t < 5; ++t) EXPECT_GT(m.tet_volume(t), 0);
    for (int32_t v = kBoxCornerCount; v < m.node_count(); ++v) {
      EXPECT_EQ(m.node_tet(v), -1);
      EXPECT_DOUBLE_EQ(m.node(v)[0], pts[3 * (v - kBoxCornerCount)]);
    }
    std::vector<int32_t> tris, tags;
    m.boundary_faces(tris, tags);
    EXPECT_EQ(tags.size(), 12u);
  }
}

TEST(BoundingBox, DelaunaySplitIsDelaunayUnderThePerturbation) {
  const TetMesh m = bounding_box_mesh({0, 0, 0, 1, 1, 1});
  EXPECT_EQ(insertion_test::first_non_delaunay_face(m), "");
  // The seed's 5-tet split is not: this is why it is not the default.
  EXPECT_NE(insertion_test::first_non_delaunay_face(
                bounding_box_mesh({0, 0, 0, 1, 1, 1}, 0.1, BoxSplit::kFiveTets)),
            "");
}

TEST(BoundingBox, SinglePointGetsAUnitExtent) {
  const TetMesh m = bounding_box_mesh({5, 5, 5}, 0.5);
  ASSERT_TRUE(m.check().ok);
  EXPECT_NEAR(m.total_volume(), 1.0, 1e-12);  // 5 +- 0.5 * 1
}

TEST(BoundingBox, BadInputIsRefused) {
  EXPECT_THROW(bounding_box_mesh({0, 0}), Error);
  EXPECT_THROW(bounding_box_mesh({0, 0, 0}, 0.0), Error);
  EXPECT_THROW(bounding_box_mesh({0, 0, std::nan("")}), Error);
}

TEST(AppendNodes, KeepsTagsRegionsAndFixedNodes) {
  MeshArrays a = structured_box_mesh(2, 1, 1);
  a.tet_refs.clear();
  for (size_t t = 0; t < a.tets.size() / 4; ++t) {
    double cx = 0;
    for (int i = 0; i < 4; ++i) cx += a.xyz[3 * a.tets[4 * t + i]] / 4;
    a.tet_refs.push_back(cx < 1 ? 1 : 2);
  }
  TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
  std::vector<int32_t> tris, tags;
  m.boundary_faces(tris, tags);
  for (int32_t& tag : tags) tag = 3;
  m.set_boundary_triangles(tris, tags);
  m.set_fixed_nodes({1});
  const double volume = m.total_volume();
  const int32_t first = append_nodes(m, {0.5, 0.5, 0.5, 1.5, 0.5, 0.5});
  ASSERT_TRUE(m.check().ok) << m.check().message;
  EXPECT_EQ(first, static_cast<int32_t>(a.xyz.size() / 3));
  EXPECT_EQ(m.node_count(), first + 2);
  EXPECT_EQ(m.node_tet(first + 1), -1);
  EXPECT_DOUBLE_EQ(m.node(first + 1)[0], 1.5);
  EXPECT_TRUE(m.node_fixed(1));
  EXPECT_DOUBLE_EQ(m.total_volume(), volume);
  std::vector<int32_t> tris2, tags2;
  m.boundary_faces(tris2, tags2);
  EXPECT_EQ(tris2, tris);
  EXPECT_EQ(tags2, tags);
  std::vector<int32_t> regions = m.live_tet_regions();
  EXPECT_EQ(std::count(regions.begin(), regions.end(), 1), 6);
}

}  // namespace
}  // namespace tetmesh
