// Mesh validity, at build (TetMesh::from_arrays) and in TetMesh::check: the embedding
// (identical tets, folded pairs), one orientation (all negative: reoriented; mixed: refused),
// conformity, counted messages with ids in the caller's base, and any finite scale.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "common/status.hpp"
#include "mesh/mesh_builders.hpp"
#include "mesh/mesh_test_util.hpp"
#include "mesh/tet_mesh.hpp"

namespace tetmesh {
namespace {

// The unit tet (0, 1, 2, 3), node 4 below its face (0, 1, 2) and node 5 above it.
const std::vector<double> kTwoTetXyz = {0, 0, 0, 1,   0,   0,  0,   1,   0,
                                        0, 0, 1, 0.2, 0.2, -1, 0.3, 0.3, 0.5};

TEST(TetMeshEmbedding, IdenticalTetsAreRefused) {
  // Before 0.2 this mesh was accepted and summed to twice the volume of the tet.
  std::vector<int32_t> tets = {0, 1, 2, 3, 0, 1, 2, 3};
  const std::string m = message_of([&] { TetMesh::from_arrays(kTwoTetXyz, tets, {}); });
  EXPECT_NE(m.find("1 pair of tets has the same four nodes: tets 0 and 1"), std::string::npos) << m;
  // Same nodes, other order: still the same tet.
  tets = {0, 1, 2, 3, 1, 0, 3, 2};
  EXPECT_EQ(status_of([&] { TetMesh::from_arrays(kTwoTetXyz, tets, {}); }), Status::kInvalidMesh);
}

TEST(TetMeshEmbedding, FoldedPairIsRefused) {
  // Both apexes 3 and 5 above the shared face (0, 1, 2): the tets overlap.
  const std::vector<int32_t> folded = {0, 1, 2, 3, 0, 1, 2, 5};
  const std::string m = message_of([&] { TetMesh::from_arrays(kTwoTetXyz, folded, {}); });
  EXPECT_NE(m.find("1 pair of tets lies on the same side of its shared face (folded): tets 0 and 1 "
                   "on face (0, 1, 2)"),
            std::string::npos)
      << m;
  // In base 1 the ids in the message are 1-based.
  std::vector<int32_t> folded1 = folded;
  for (int32_t& v : folded1) ++v;
  const std::string m1 = message_of([&] { TetMesh::from_arrays(kTwoTetXyz, folded1, {}, 1); });
  EXPECT_NE(m1.find("tets 1 and 2 on face (1, 2, 3)"), std::string::npos) << m1;
  // Apex 4 below the face: a valid pair.
  TetMesh ok = TetMesh::from_arrays(kTwoTetXyz, {0, 1, 2, 3, 0, 2, 1, 4}, {});
  EXPECT_TRUE(ok.check().ok) << ok.check().message;
}

TEST(TetMeshEmbedding, CheckCountsEveryFailingTet) {
  // A mesh made invalid after building (the optimizer's case): every inverted tet is counted.
  MeshArrays a = structured_box_mesh(2, 2, 2);
  TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
  // Push the center node (13) through the x = 2 face: the tets around it invert.
  m.node(13)[0] = 5;
  const MeshCheck c = m.check(true, 1);
  ASSERT_FALSE(c.ok);
  EXPECT_GT(c.count, 1);
  EXPECT_NE(c.message.find(std::to_string(c.count) + " problems: tet "), std::string::npos)
      << c.message;
  EXPECT_NE(c.message.find("non-positive volume -"), std::string::npos) << c.message;
  EXPECT_EQ(c.message.find("0.000000"), std::string::npos) << c.message;  // %g, not %f
}

TEST(TetMeshCheck, TwoThreadsGiveTheOneThreadResult) {
  // 16^3 cells of 6 tets: above the size where the second half of the slots is checked on a
  // second thread.
  MeshArrays a = structured_box_mesh(16, 16, 16);
  TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
  ASSERT_GE(m.tet_slot_count(), 20000);
  auto expect_same = [&m](const char* what) {
    const MeshCheck one = m.check(true, 1, 1), two = m.check(true, 1, 2);
    EXPECT_EQ(two.ok, one.ok) << what;
    EXPECT_EQ(two.tet, one.tet) << what;
    EXPECT_EQ(two.count, one.count) << what;
    EXPECT_EQ(two.message, one.message) << what;
    return one;
  };
  EXPECT_TRUE(expect_same("valid").ok);
  // An inner node pushed far out inverts tets around it; the last such node's tets lie in
  // the second half of the slots, the first one's in the first half.
  const int32_t last_inner = m.tet(m.tet_slot_count() - 1)[0];
  const double kept = m.node(last_inner)[0];
  m.node(last_inner)[0] = 100;
  const MeshCheck second_half = expect_same("second half");
  EXPECT_FALSE(second_half.ok);
  EXPECT_GE(second_half.tet, m.tet_slot_count() / 2);
  m.node(last_inner)[0] = kept;
  const int32_t first_inner = m.tet(0)[3];
  m.node(first_inner)[0] = 100;
  m.node(last_inner)[0] = 100;
  const MeshCheck both = expect_same("both halves");
  EXPECT_GT(both.count, second_half.count);
  EXPECT_LT(both.tet, m.tet_slot_count() / 2);
}

TEST(TetMeshOrientation, AllNegativeMeshIsReoriented) {
  MeshArrays a = structured_box_mesh(2, 2, 2, 0.1);
  const TetMesh positive = TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
  EXPECT_FALSE(positive.reoriented());
  for (size_t t = 0; t < a.tets.size() / 4; ++t) std::swap(a.tets[4 * t], a.tets[4 * t + 1]);
  const TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
  EXPECT_TRUE(m.reoriented());
  EXPECT_TRUE(m.check().ok) << m.check().message;
  EXPECT_NEAR(m.total_volume(), positive.total_volume(), 1e-12);
  std::vector<int32_t> tris, tags, tris0, tags0;
  m.boundary_faces(tris, tags);
  positive.boundary_faces(tris0, tags0);
  EXPECT_EQ(tris, tris0);  // the same outward hull
}

TEST(TetMeshOrientation, MixedOrientationNamesCountAndFirstTets) {
  MeshArrays a = structured_box_mesh(2, 2, 2);
  for (int t : {5, 9, 30}) std::swap(a.tets[4 * t + 2], a.tets[4 * t + 3]);
  const std::string m = message_of([&] { TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs); });
  EXPECT_NE(m.find("3 of 48 tets have negative volume, the others positive (mixed orientation): "
                   "tet 5 (nodes "),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("; tet 9 "), std::string::npos) << m;
  EXPECT_NE(m.find("; tet 30 "), std::string::npos) << m;
  EXPECT_NE(m.find("volume -0.166667"), std::string::npos) << m;  // %g
}

TEST(TetMeshConformity, FaceInThreeTetsIsCountedAndNamed) {
  std::vector<double> xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.2, 0.2, 1, 0.2, 0.2, -1, 0.3, 0.3, 2};
  std::vector<int32_t> tets = {1, 2, 3, 4, 1, 3, 2, 5, 1, 2, 3, 6};  // base 1
  const std::string m = message_of([&] { TetMesh::from_arrays(xyz, tets, {}, 1); });
  EXPECT_NE(m.find("1 face is shared by more than two tets (non-conforming mesh): face (1, 2, 3) "
                   "is in tets 1, 2, 3"),
            std::string::npos)
      << m;
}

TetMesh scaled_box(int exponent) {
  MeshArrays a = structured_box_mesh(3, 3, 3, 0.2, 11);
  for (double& x : a.xyz) x = std::ldexp(x, exponent);
  return TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
}

TEST(TetMeshScale, ValidAtHugeAndTinyCoordinates) {
  // 2^500 ~ 3.3e150 (the determinant overflowed: NaN), 2^-400 ~ 3.9e-121 (it underflowed:
  // "zero volume").
  for (int e : {500, -400, 1000, -1000}) {
    TetMesh m = scaled_box(e);
    const MeshCheck c = m.check();
    EXPECT_TRUE(c.ok) << "2^" << e << ": " << c.message;
  }
}

}  // namespace
}  // namespace tetmesh
