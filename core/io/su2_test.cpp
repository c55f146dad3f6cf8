// SU2 .su2: a committed hand-written file, round trips, the shared V05 twin of a .mesh,
// and bad input.
#include <string>
#include <vector>

#include "io/io_test_util.hpp"

namespace tetmesh::io::test {
namespace {

using Su2 = IoTest;

TEST_F(Su2, ReadsMarkersAsNamedTags) {
  const MeshData m = read_mesh(repo_data("formats/cube5.su2"));
  EXPECT_EQ(m.xyz.size(), 8u * 3);
  EXPECT_EQ(m.tets.size(), 5u * 4);
  EXPECT_EQ(m.tet_refs, std::vector<int32_t>(5, 0));
  ASSERT_EQ(m.tris.size(), 12u * 3);
  EXPECT_EQ(std::count(m.tri_tags.begin(), m.tri_tags.end(), 1), 2);
  EXPECT_EQ(std::count(m.tri_tags.begin(), m.tri_tags.end(), 2), 10);
  EXPECT_EQ(m.tag_names, (std::map<int32_t, std::string>{{1, "bottom"}, {2, "sides_and_top"}}));
  expect_valid_mesh(m);
}

TEST_F(Su2, RoundTrip) {
  MeshData m = sample_mesh();
  m.fixed_nodes.clear();
  m.tet_refs = {0, 0};  // SU2 has no regions
  m.tri_tags = {1, 2};  // markers are numbered 1.. in order
  m.tag_names = {{1, "wall"}, {2, "far field"}};
  write_mesh(path("rt.su2"), m);
  const MeshData back = read_mesh(path("rt.su2"));
  expect_same_mesh(m, back);
  // Marker names are single tokens.
  EXPECT_EQ(back.tag_names, (std::map<int32_t, std::string>{{1, "wall"}, {2, "far_field"}}));
  // Tags that are not 1..n are renumbered in increasing order, their names kept.
  m.tri_tags = {30, 7};
  m.tag_names = {{30, "outlet"}};
  write_su2(path("rt2.su2"), m);
  const MeshData back2 = read_su2(path("rt2.su2"));
  // Triangles are written marker by marker.
  EXPECT_EQ(back2.tris, (std::vector<int32_t>{1, 2, 4, 0, 1, 2}));
  EXPECT_EQ(back2.tri_tags, (std::vector<int32_t>{1, 2}));
  EXPECT_EQ(back2.tag_names, (std::map<int32_t, std::string>{{1, "tag_7"}, {2, "outlet"}}));
}

TEST_F(Su2, SharedV05MatchesItsMeditTwin) {
  const std::string su2 = shared_data("volumes/V05_su2_brick_tets/mesh_brick_tets_ffd.su2");
  const std::string mesh = shared_data("volumes/V05_su2_brick_tets/mesh_brick_tets_ffd.mesh");
  if (!file_present(su2) || !file_present(mesh)) {
    GTEST_SKIP() << "shared input missing: " << su2 << " (or its .mesh twin)";
  }
  const MeshData a = read_mesh(su2), b = read_mesh(mesh);
  ASSERT_EQ(a.xyz.size(), b.xyz.size());
  for (size_t i = 0; i < a.xyz.size(); ++i) ASSERT_NEAR(a.xyz[i], b.xyz[i], 1e-15) << i;
  EXPECT_EQ(a.tets, b.tets);
  EXPECT_EQ(a.tris, b.tris);
  EXPECT_EQ(a.tri_tags, b.tri_tags);
  EXPECT_EQ(a.tag_names.size(), 6u);
  EXPECT_EQ(a.tag_names.at(1), "x_m");
  EXPECT_EQ(a.tag_names.at(6), "z_p");
  expect_valid_mesh(a);
}

TEST_F(Su2, BadInputNamesFileAndLine) {
  std::string p = write("a.su2", "NDIME= 2\n");
  EXPECT_CONTAINS(error_of([&] { read_su2(p); }), p + ":1: NDIME= 2 not supported");
  p = write("b.su2", "NDIME= 3\nNELEM= 1\n12 0 1 2 3 4 5 6 7\n");
  EXPECT_CONTAINS(error_of([&] { read_su2(p); }), p + ":3: element 0: VTK type 12 is not a tet");
  p = write("c.su2", "NDIME= 3\nNELEM= 2000000000\n10 0 1 2 3\n");
  EXPECT_CONTAINS(error_of([&] { read_su2(p); }), p + ":2: NELEM: count 2000000000 needs");
  p = write("d.su2", "NDIME= 3\nNELEM= 1\n10 0 1 2 9\nNPOIN= 4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n");
  EXPECT_CONTAINS(error_of([&] { read_su2(p); }), p + ":2: NELEM: element 0: node index 9");
  p = write("e.su2", "NDIME= 3\nNPOIN= 4\n0 0 0\n1 0 0\n0 1 0\n");
  EXPECT_CONTAINS(error_of([&] { read_su2(p); }), p + ":2: NPOIN: count 4 needs");
  p = write("e2.su2", "NDIME= 3\nNPOIN= 2\n0 0 0\n1 0\n\n\n\n\n\n\n");
  EXPECT_CONTAINS(error_of([&] { read_su2(p); }), p + ":4: NPOIN: coordinate: missing value");
  p = write("f.su2", "NDIME= 3\nNPOIN= 1\n0 0 0\nNMARK= 1\nMARKER_ELEMS= 1\n");
  EXPECT_CONTAINS(error_of([&] { read_su2(p); }), p + ":5: marker 1: expected MARKER_TAG=");
  p = write("g.su2", "garbage\n");
  EXPECT_CONTAINS(error_of([&] { read_su2(p); }), p + ":1: expected a KEY= header");
}

}  // namespace
}  // namespace tetmesh::io::test
