#include "smoothing/untangle.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "smoothing/shell_mesh_test_util.hpp"

namespace tetmesh {
namespace {

// Moves the inner body by d along the main diagonal (a moving boundary), as set_nodes would.
void move_inner_body(TetMesh& mesh, double d) {
  std::vector<double> xyz = mesh.coordinates();
  for (int32_t v = 0; v < mesh.node_count(); ++v)
    if (mesh.node_fixed(v))
      for (int k = 0; k < 3; ++k) xyz[3 * static_cast<size_t>(v) + k] += d;
  mesh.set_coordinates(xyz.data());
}

TEST(Untangle, MovingTheInnerBodyOfAShellInvertsTetsAndUntangleFixesAllOfThem) {
  TetMesh mesh = shell();
  ASSERT_TRUE(mesh.check().ok);
  move_inner_body(mesh, 1.2);
  const int64_t inverted = mesh.inverted_count();
  EXPECT_GE(inverted, mesh.live_tet_count() / 20);  // at least 5% of the tets
  EXPECT_TRUE(mesh.check(false).ok);                // tangled, but combinatorially valid
  EXPECT_FALSE(mesh.check(true).ok);
  const std::vector<double> before = mesh.coordinates();

  const UntangleStats stats = untangle(mesh);
  EXPECT_EQ(stats.initial_inverted, inverted);
  EXPECT_EQ(stats.final_inverted, 0);
  EXPECT_EQ(mesh.inverted_count(), 0);
  const MeshCheck c = mesh.check();
  EXPECT_TRUE(c.ok) << c.message;
  for (int32_t v = 0; v < mesh.node_count(); ++v) {
    if (mesh.node_movable(v)) continue;
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(mesh.node(v)[k], before[3 * static_cast<size_t>(v) + k]) << "node " << v;
    }
  }
}

TEST(Untangle, AnUntangledMeshIsLeftAlone) {
  TetMesh mesh = shell();
  const std::vector<double> before = mesh.coordinates();
  const UntangleStats stats = untangle(mesh);
  EXPECT_EQ(stats.initial_inverted, 0);
  EXPECT_EQ(stats.sweeps, 0);
  EXPECT_EQ(mesh.coordinates(), before);
}

TEST(Untangle, ATetWithOnlyBoundaryNodesCannotBeUntangledAndIsReported) {
  // One tet: all four nodes on the hull, none may move.
  TetMesh mesh = TetMesh::from_arrays({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, 1, 2, 3}, {});
  const double flipped[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, -1};
  mesh.set_coordinates(flipped);
  const UntangleStats stats = untangle(mesh);
  EXPECT_EQ(stats.initial_inverted, 1);
  EXPECT_EQ(stats.final_inverted, 1);
  EXPECT_EQ(mesh.node(3)[2], -1.0);
}

}  // namespace
}  // namespace tetmesh
