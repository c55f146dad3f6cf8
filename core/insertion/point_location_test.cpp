#include "insertion/point_location.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "insertion/insertion_test_util.hpp"
#include "mesh/mesh_builders.hpp"

namespace tetmesh {
namespace {

TetMesh grid(int n) {
  MeshArrays a = structured_box_mesh(n, n, n, 0.2, 7);
  return TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
}

TEST(PointLocation, WalkFindsTheContainingTetFromEveryStart) {
  const TetMesh m = grid(4);
  PointLocator locator;
  const std::vector<double> pts = insertion_test::random_points(50, 3, 0.3, 3.7);
  for (size_t i = 0; i < 50; ++i) {
    const double* p = &pts[3 * i];
    for (int32_t start = 0; start < m.tet_slot_count(); start += 17) {
      const PointLocation loc = locator.locate(m, p, start);
      ASSERT_EQ(loc.where, Location::kInside);
      PointLocation again;
      EXPECT_TRUE(classify_in_tet(m, loc.tet, p, again));
      EXPECT_FALSE(loc.scanned);
    }
  }
}

TEST(PointLocation, ClassifiesVertexEdgeFaceAndOutside) {
  const TetMesh m = TetMesh::from_arrays({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1},
                                         {0, 1, 2, 3, 1, 2, 3, 4}, {});
  ASSERT_TRUE(m.check().ok);
  PointLocator locator;
  const double vertex[3] = {1, 0, 0}, edge[3] = {0.5, 0, 0}, face[3] = {0.1, 0.1, 0};
  const double shared_face[3] = {0.5, 0.25, 0.25}, outside[3] = {-1, 0, 0};
  PointLocation loc = locator.locate(m, vertex, 1);
  EXPECT_EQ(loc.where, Location::kOnVertex);
  EXPECT_EQ(loc.vertex, 1);
  loc = locator.locate(m, edge, 1);
  EXPECT_EQ(loc.where, Location::kOnEdge);
  EXPECT_EQ(std::min(loc.edge_a, loc.edge_b), 0);
  EXPECT_EQ(std::max(loc.edge_a, loc.edge_b), 1);
  loc = locator.locate(m, face, 1);
  EXPECT_EQ(loc.where, Location::kOnFace);
  EXPECT_EQ(loc.tet, 0);
  EXPECT_EQ(m.tet(0)[loc.face], 3);  // the face z = 0 is opposite node 3
  loc = locator.locate(m, shared_face, 0);
  EXPECT_EQ(loc.where, Location::kOnFace);
  EXPECT_GE(m.neighbor(loc.tet, loc.face), 0);
  loc = locator.locate(m, outside, 1);
  EXPECT_EQ(loc.where, Location::kOutside);
}

TEST(PointLocation, NonConvexMeshFallsBackToTheScan) {
  // An L of two cubes: from the far arm, the straight route to the other arm leaves the mesh.
  MeshArrays a = structured_box_mesh(2, 2, 1);
  std::vector<int32_t> kept;
  for (size_t t = 0; t < a.tets.size() / 4; ++t) {
    double cx = 0, cy = 0;
    for (int i = 0; i < 4; ++i) {
      cx += a.xyz[3 * a.tets[4 * t + i]] / 4;
      cy += a.xyz[3 * a.tets[4 * t + i] + 1] / 4;
    }
    if (cx > 1 && cy > 1) continue;
    kept.insert(kept.end(), &a.tets[4 * t], &a.tets[4 * t] + 4);
  }
  std::vector<double> xyz = a.xyz;
  const TetMesh m = TetMesh::from_arrays(xyz, kept, {});
  PointLocator locator;
  const double p[3] = {1.9, 0.1, 0.5}, q[3] = {0.1, 1.9, 0.5};
  const PointLocation lp = locator.locate(m, p, -1);
  ASSERT_EQ(lp.where, Location::kInside);
  const PointLocation lq = locator.locate(m, q, lp.tet);
  ASSERT_EQ(lq.where, Location::kInside);
  PointLocation check;
  EXPECT_TRUE(classify_in_tet(m, lq.tet, q, check));
  const double hole[3] = {1.5, 1.5, 0.5};
  EXPECT_EQ(locator.locate(m, hole, lq.tet).where, Location::kOutside);
}

}  // namespace
}  // namespace tetmesh
