#include <gtest/gtest.h>

#include <vector>

#include "mesh/mesh_builders.hpp"
#include "mesh/mesh_test_util.hpp"
#include "mesh/tet_mesh.hpp"

namespace tetmesh {
namespace {

// Every observable part of two meshes, slot by slot and node by node.
void expect_same_mesh(const TetMesh& a, const TetMesh& b) {
  ASSERT_EQ(a.tet_slot_count(), b.tet_slot_count());
  ASSERT_EQ(a.live_tet_count(), b.live_tet_count());
  ASSERT_EQ(a.node_count(), b.node_count());
  EXPECT_EQ(a.reoriented(), b.reoriented());
  for (int32_t t = 0; t < a.tet_slot_count(); ++t) {
    ASSERT_EQ(a.tet_alive(t), b.tet_alive(t)) << "slot " << t;
    if (!a.tet_alive(t)) continue;
    EXPECT_EQ(a.region(t), b.region(t));
    EXPECT_EQ(a.tet_origin(t), b.tet_origin(t));
    for (int f = 0; f < 4; ++f) {
      EXPECT_EQ(a.tet(t)[f], b.tet(t)[f]);
      EXPECT_EQ(a.neighbor(t, f), b.neighbor(t, f)) << "slot " << t << " face " << f;
      EXPECT_EQ(a.face_tag(t, f), b.face_tag(t, f)) << "slot " << t << " face " << f;
    }
  }
  for (int32_t v = 0; v < a.node_count(); ++v) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(a.node(v)[k], b.node(v)[k]);
    EXPECT_EQ(a.node_fixed(v), b.node_fixed(v));
    EXPECT_EQ(a.node_on_boundary(v), b.node_on_boundary(v));
    EXPECT_EQ(a.node_nonmanifold(v), b.node_nonmanifold(v));
    EXPECT_EQ(a.node_tet(v), b.node_tet(v));
  }
}

// Two regions, a declared interface tag, fixed nodes, and dead slots (a tet split at its
// centroid and merged back leaves three, and an isolated node).
TetMesh mesh_with_dead_slots() {
  MeshArrays a = structured_box_mesh(3, 3, 3, 0.15, 5);
  for (size_t t = 0; t < a.tet_refs.size(); ++t) a.tet_refs[t] = t % 7 == 0 ? 2 : 1;
  TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
  std::vector<int32_t> tris, tags;
  m.boundary_faces(tris, tags);
  for (size_t i = 0; i < tags.size(); ++i) tags[i] = static_cast<int32_t>(10 + i % 3);
  m.set_boundary_triangles(tris, tags);
  m.set_fixed_nodes({5, 17});
  split_and_merge_back(m, 40);
  return m;
}

TEST(TetMeshSnapshot, RestoreGivesBackEveryArrayOfAMeshWithDeadSlots) {
  TetMesh m = mesh_with_dead_slots();
  ASSERT_TRUE(m.check().ok) << m.check().message;
  ASSERT_LT(m.live_tet_count(), m.tet_slot_count());
  const TetMesh copy = m;
  TetMeshSnapshot s = m.snapshot();
  EXPECT_EQ(s.tet_region.size(), static_cast<size_t>(m.tet_slot_count()));  // two regions
  EXPECT_EQ(s.tet_origin.size(), static_cast<size_t>(m.tet_slot_count()));  // split tets: -1
  // Change it: a node moved, the dead slots compacted away, nodes renumbered.
  m.node(13)[0] += 0.01;
  m.compact_spatially();
  m.renumber_nodes(m.spatial_node_order());
  m.restore(std::move(s));
  expect_same_mesh(m, copy);
  EXPECT_TRUE(m.check().ok) << m.check().message;
  EXPECT_TRUE(s.tet_nodes.empty());
  EXPECT_TRUE(s.boundary_codes.empty());
  // The restored mesh works like the original: the same compaction.
  TetMesh again = copy;
  again.compact_by_origin();
  m.compact_by_origin();
  expect_same_mesh(m, again);
}

TEST(TetMeshSnapshot, KeepsOnlyTheTaggedFaces) {
  MeshArrays a = structured_box_mesh(4, 4, 4, 0.1, 3);
  const TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
  const TetMeshSnapshot s = m.snapshot();
  std::vector<int32_t> tris, tags;
  m.boundary_faces(tris, tags);
  EXPECT_EQ(s.boundary_codes.size(), tags.size());  // hull faces: one side each
  EXPECT_EQ(s.tet_nodes.size(), 4 * static_cast<size_t>(m.tet_slot_count()));
  // One region and origin t at slot t: no per-tet arrays for them.
  EXPECT_EQ(s.tet_region.size(), 1u);
  EXPECT_TRUE(s.tet_origin.empty());
  TetMesh back;
  back.restore(TetMeshSnapshot(s));
  expect_same_mesh(back, m);
}

}  // namespace
}  // namespace tetmesh
