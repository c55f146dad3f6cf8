#include "adapt/edge_split.hpp"

#include <gtest/gtest.h>

#include "adapt/adapt_test_util.hpp"
#include "adapt/mesh_edges.hpp"
#include "mesh/mesh_faces.hpp"

namespace tetmesh::adapt {
namespace {

using adapt_test::area_by_tag;
using adapt_test::expect_maps_near;
using adapt_test::tagged_box;
using adapt_test::volume_by_region;

// Splits (a, b) at its midpoint; false if the cavity could not be gathered or is invalid.
bool split_at_midpoint(TetMesh& m, const MeshEdge& e, EdgeCavity& cavity) {
  std::vector<uint8_t> mark(m.tet_slot_count(), 0);
  std::vector<int32_t> marked;
  if (!gather_edge_cavity(m, e.tet, e.a, e.b, cavity, mark, marked)) return false;
  double mid[3];
  edge_midpoint(m, e.a, e.b, mid);
  if (!split_keeps_validity(m, cavity, mid)) return false;
  SplitScratch scratch;
  split_edge(m, cavity, m.add_nodes(mid, 1), scratch);
  return true;
}

TEST(UniqueEdges, GridEdgesAreCountedOnce) {
  // A 1x1x1 cube in 6 tets: 12 cube edges, 6 face diagonals, 1 main diagonal.
  const TetMesh m = tagged_box(1, 0.0);
  const std::vector<MeshEdge> edges = unique_edges(m);
  EXPECT_EQ(edges.size(), 19u);
  for (const MeshEdge& e : edges) {
    EXPECT_LT(e.a, e.b);
    EXPECT_GE(local_index(m.tet(e.tet), e.a), 0);
    EXPECT_GE(local_index(m.tet(e.tet), e.b), 0);
  }
}

TEST(EdgeSplit, InteriorEdgeSplitsEveryTetOfItsRing) {
  TetMesh m = tagged_box(2, 0.1);
  const double volume = m.total_volume();
  std::vector<int32_t> tris_before, tags_before;
  m.boundary_faces(tris_before, tags_before);
  const int32_t tets_before = m.live_tet_count();
  // A 2^3 grid has one interior node; its edges to boundary nodes are not protected.
  int32_t centre = -1;
  for (int32_t v = 0; v < m.node_count(); ++v)
    if (!m.node_on_boundary(v)) centre = v;
  ASSERT_GE(centre, 0);
  MeshEdge chosen;
  for (const MeshEdge& e : unique_edges(m))
    if (e.a == centre || e.b == centre) chosen = e;
  EdgeCavity cavity;
  ASSERT_TRUE(split_at_midpoint(m, chosen, cavity));
  EXPECT_FALSE(cavity.tagged);
  EXPECT_EQ(m.live_tet_count(), tets_before + static_cast<int32_t>(cavity.tets.size()));
  const MeshCheck c = m.check();
  ASSERT_TRUE(c.ok) << c.message;
  EXPECT_NEAR(m.total_volume(), volume, 1e-12 * volume);
  std::vector<int32_t> tris, tags;
  m.boundary_faces(tris, tags);
  EXPECT_EQ(tris, tris_before);
  EXPECT_EQ(tags, tags_before);
  EXPECT_FALSE(m.node_on_boundary(m.node_count() - 1));
}

TEST(EdgeSplit, BoundaryEdgeSplitKeepsTagsAndTheSurface) {
  TetMesh m = tagged_box(2, 0.0);
  const auto area = area_by_tag(m);
  const double volume = m.total_volume();
  // Every edge in turn, boundary ones included: the sides stay planar and keep their tags.
  int boundary_splits = 0;
  for (int round = 0; round < 40; ++round) {
    const std::vector<MeshEdge> edges = unique_edges(m);
    const MeshEdge& e = edges[(round * 7919) % edges.size()];
    EdgeCavity cavity;
    if (!split_at_midpoint(m, e, cavity)) continue;
    boundary_splits += cavity.tagged;
    const MeshCheck c = m.check();
    ASSERT_TRUE(c.ok) << "round " << round << ": " << c.message;
  }
  EXPECT_GT(boundary_splits, 5);
  EXPECT_NEAR(m.total_volume(), volume, 1e-12 * volume);
  expect_maps_near(area, area_by_tag(m), 1e-12);
  // Each boundary face lies on the side its tag names.
  std::vector<int32_t> tris, tags;
  m.boundary_faces(tris, tags);
  for (size_t i = 0; i < tags.size(); ++i) {
    const int k = (tags[i] - 1) / 2;
    const double side = tags[i] % 2 ? 0.0 : 2.0;
    for (int j = 0; j < 3; ++j) EXPECT_EQ(m.node(tris[3 * i + j])[k], side) << "face " << i;
    for (int j = 0; j < 3; ++j) EXPECT_TRUE(m.node_on_boundary(tris[3 * i + j]));
  }
}

TEST(EdgeSplit, RegionInterfaceEdgeSplitKeepsRegionsAndInterfaceTag) {
  TetMesh m = tagged_box(2, 0.0, true);
  const auto volumes = volume_by_region(m);
  const auto area = area_by_tag(m);
  int interface_splits = 0;
  for (const MeshEdge& e : unique_edges(m)) {
    if (m.node(e.a)[0] != 1.0 || m.node(e.b)[0] != 1.0) continue;  // on the plane x = 1
    EdgeCavity cavity;
    std::vector<uint8_t> mark(m.tet_slot_count(), 0);
    std::vector<int32_t> marked;
    ASSERT_TRUE(gather_edge_cavity(m, e.tet, e.a, e.b, cavity, mark, marked));
    double mid[3];
    edge_midpoint(m, e.a, e.b, mid);
    ASSERT_TRUE(split_keeps_validity(m, cavity, mid));
    SplitScratch scratch;
    split_edge(m, cavity, m.add_nodes(mid, 1), scratch);
    ++interface_splits;
    break;
  }
  ASSERT_EQ(interface_splits, 1);
  const MeshCheck c = m.check();
  ASSERT_TRUE(c.ok) << c.message;
  expect_maps_near(volumes, volume_by_region(m), 1e-12);
  expect_maps_near(area, area_by_tag(m), 1e-12);
}

TEST(EdgeSplit, GatherStopsAtAPlannedCavity) {
  TetMesh m = tagged_box(2, 0.0);
  const std::vector<MeshEdge> edges = unique_edges(m);
  std::vector<uint8_t> mark(m.tet_slot_count(), 0);
  std::vector<int32_t> marked;
  EdgeCavity first, second;
  ASSERT_TRUE(gather_edge_cavity(m, edges[0].tet, edges[0].a, edges[0].b, first, mark, marked));
  const size_t marked_after_first = marked.size();
  // Any edge of a tet in the first cavity conflicts, and leaves the marks as they were.
  const int32_t* n = m.tet(first.tets[0]);
  int32_t a = n[2], b = n[3];
  if (a > b) std::swap(a, b);
  EXPECT_FALSE(gather_edge_cavity(m, first.tets[0], a, b, second, mark, marked));
  EXPECT_EQ(marked.size(), marked_after_first);
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) {
    const bool in_first = std::find(first.tets.begin(), first.tets.end(), t) != first.tets.end();
    EXPECT_EQ(mark[t] != 0, in_first);
  }
}

}  // namespace
}  // namespace tetmesh::adapt
