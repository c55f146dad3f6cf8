#include "smoothing/untangle.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "mesh/mesh_builders.hpp"

namespace tetmesh {
namespace {

// A shell: the 6^3 grid with its central 2^3 cubes taken out. The hole's surface is the inner
// body (fixed nodes); the outer box is the outer wall.
TetMesh shell() {
  const MeshArrays g = structured_box_mesh(6, 6, 6, 0.2, 5);
  std::vector<int32_t> tets, id(g.xyz.size() / 3, -1);
  std::vector<double> xyz;
  for (size_t t = 0; t < g.tets.size() / 4; ++t) {
    double c[3] = {0, 0, 0};
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 3; ++k) c[k] += 0.25 * g.xyz[3 * g.tets[4 * t + j] + k];
    if (c[0] > 2 && c[0] < 4 && c[1] > 2 && c[1] < 4 && c[2] > 2 && c[2] < 4) continue;
    for (int j = 0; j < 4; ++j) {
      int32_t& v = id[g.tets[4 * t + j]];
      if (v < 0) {
        v = static_cast<int32_t>(xyz.size() / 3);
        for (int k = 0; k < 3; ++k) xyz.push_back(g.xyz[3 * g.tets[4 * t + j] + k]);
      }
      tets.push_back(v);
    }
  }
  TetMesh mesh = TetMesh::from_arrays(xyz, tets, {});
  std::vector<int32_t> inner;
  for (int32_t v = 0; v < mesh.node_count(); ++v) {
    const double* p = mesh.node(v);
    bool on_outer_wall = false;  // the grid's hull nodes are not jittered
    for (int k = 0; k < 3; ++k) on_outer_wall = on_outer_wall || p[k] == 0 || p[k] == 6;
    if (mesh.node_on_boundary(v) && !on_outer_wall) inner.push_back(v);
  }
  mesh.set_fixed_nodes(inner);
  return mesh;
}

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
