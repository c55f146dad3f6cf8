#include "generation/apex_insertion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <tuple>
#include <vector>

#include "common/geometry.hpp"
#include "common/status.hpp"
#include "mesh/mesh_faces.hpp"
#include "quality/quality.hpp"

namespace tetmesh::generation {
namespace {

// The boundary triangles of a box with corners c = i + 2j + 4k at (length i, j, k).
const std::vector<int32_t> kBoxTriangles = {0, 1, 3, 0, 3, 2, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                                            2, 3, 7, 2, 7, 6, 0, 2, 6, 0, 6, 4, 1, 3, 7, 1, 7, 5};

std::vector<double> box_corners(double length) {
  std::vector<double> xyz;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) xyz.insert(xyz.end(), {length * i, 1.0 * j, 1.0 * k});
  return xyz;
}

TetMesh tagged(std::vector<double> xyz, std::vector<int32_t> tets) {
  TetMesh m = TetMesh::from_arrays(std::move(xyz), std::move(tets), {});
  m.set_boundary_triangles(kBoxTriangles, std::vector<int32_t>(12, 3));
  return m;
}

// A box of 6 tets around its long diagonal (corners only).
TetMesh long_box(double length = 3.0) {
  return tagged(box_corners(length),
                {0, 1, 3, 7, 0, 3, 2, 7, 0, 2, 6, 7, 0, 6, 4, 7, 0, 4, 5, 7, 0, 5, 1, 7});
}

// The unit cube coned from one interior node a hair above its bottom face: the two bottom
// tets are flat, and each bottom face's best apex is a point of the cube's interior.
TetMesh cube_with_a_low_apex() {
  std::vector<double> xyz = box_corners(1.0);
  xyz.insert(xyz.end(), {0.5, 0.5, 0.05});
  std::vector<int32_t> tets;
  for (size_t f = 0; f < 12; ++f) {
    int32_t n[4] = {kBoxTriangles[3 * f], kBoxTriangles[3 * f + 1], kBoxTriangles[3 * f + 2], 8};
    if (tet_volume(&xyz[3 * n[0]], &xyz[3 * n[1]], &xyz[3 * n[2]], &xyz[3 * n[3]]) < 0)
      std::swap(n[1], n[2]);
    tets.insert(tets.end(), n, n + 4);
  }
  return tagged(std::move(xyz), std::move(tets));
}

using Tri = std::tuple<int32_t, int32_t, int32_t, int32_t>;

std::set<Tri> boundary_of(const TetMesh& m) {
  std::vector<int32_t> tris, tags;
  m.boundary_faces(tris, tags);
  std::set<Tri> out;
  for (size_t i = 0; i < tags.size(); ++i) {
    int32_t n[3] = {tris[3 * i], tris[3 * i + 1], tris[3 * i + 2]};
    std::sort(n, n + 3);
    out.insert({n[0], n[1], n[2], tags[i]});
  }
  return out;
}

TEST(ApexInsertion, PointAtTheBestApexOfAFlatBoundaryTetIsKeptAndTheBoundaryStays) {
  TetMesh m = cube_with_a_low_apex();
  const std::vector<double> surface_xyz = m.coordinates();
  const std::set<Tri> boundary = boundary_of(m);
  const double volume = m.total_volume();
  const double before = quality::max_tet_wcn(m);
  const ApexInsertionReport r = insert_boundary_apexes(m);
  EXPECT_EQ(r.candidates, 2);  // the two flat bottom tets
  EXPECT_GE(r.tried, 1);
  EXPECT_GE(r.kept, 1);
  EXPECT_EQ(r.above_before, 2);
  EXPECT_EQ(r.above_after, 0);
  EXPECT_LT(r.max_wcn_after, 2.0);
  EXPECT_NEAR(r.max_wcn_before, before, 1e-9 * before);
  EXPECT_NEAR(r.max_wcn_after, quality::max_tet_wcn(m), 1e-9 * before);
  const MeshCheck check = m.check();
  EXPECT_TRUE(check.ok) << check.message;
  EXPECT_EQ(m.node_count(), 9 + r.kept);
  EXPECT_TRUE(std::equal(surface_xyz.begin(), surface_xyz.begin() + 24, m.coordinates().begin()))
      << "the cube's corners moved";
  for (int32_t t = 0; t < m.tet_slot_count(); ++t)
    if (m.tet_alive(t)) {
      ASSERT_GT(m.tet_volume(t), 0) << "tet " << t;
    }
  EXPECT_EQ(boundary_of(m), boundary);
  EXPECT_NEAR(m.total_volume(), volume, 1e-12 * volume);
}

TEST(ApexInsertion, NothingAboveTheTargetLeavesTheMeshAsItWas) {
  TetMesh m = long_box();
  const std::vector<double> xyz = m.coordinates();
  const std::vector<int32_t> tets = m.live_tet_nodes();
  ApexInsertionOptions o;
  o.target_wcn = 1e6;
  const ApexInsertionReport r = insert_boundary_apexes(m, o);
  EXPECT_EQ(r.candidates, 0);
  EXPECT_EQ(r.kept, 0);
  EXPECT_EQ(m.coordinates(), xyz);
  EXPECT_EQ(m.live_tet_nodes(), tets);
}

// The unit cube's 6 corner tets (WCN 1.29): a point at any face's best apex only makes
// worse tets, so every try is undone and the mesh is the one given, bit for bit.
TEST(ApexInsertion, TriesThatDoNotHelpAreUndoneExactly) {
  TetMesh m = long_box(1.0);
  const std::vector<double> xyz = m.coordinates();
  const std::vector<int32_t> tets = m.live_tet_nodes();
  ApexInsertionOptions o;
  o.target_wcn = 1.2;
  const ApexInsertionReport r = insert_boundary_apexes(m, o);
  EXPECT_EQ(r.candidates, 6);
  EXPECT_EQ(r.tried, 6);
  EXPECT_EQ(r.kept, 0);
  EXPECT_EQ(r.above_after, r.above_before);
  EXPECT_EQ(m.coordinates(), xyz);
  EXPECT_EQ(m.live_tet_nodes(), tets);
  EXPECT_TRUE(m.check().ok);
}

TEST(ApexInsertion, BadOptionsAreRefusedNamingThem) {
  TetMesh m = long_box();
  ApexInsertionOptions o;
  o.target_wcn = 0.5;
  try {
    insert_boundary_apexes(m, o);
    FAIL() << "target_wcn 0.5 accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("target_wcn"), std::string::npos);
  }
}

}  // namespace
}  // namespace tetmesh::generation
