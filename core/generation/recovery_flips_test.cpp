#include "generation/recovery_flips.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/geometry.hpp"
#include "geometry/predicates.hpp"
#include "insertion/bounding_box.hpp"
#include "insertion/insertion.hpp"
#include "io/mesh_io.hpp"
#include "mesh/mesh_faces.hpp"

namespace tetmesh::generation::recovery {
namespace {

TetMesh tetrahedron_in_a_box() {
  const std::vector<double> pts = {0.1, 0.2, 0.05, 1.3, 0.1, 0.2, 0.2, 1.1, 0.3, 0.3, 0.4, 1.2};
  TetMesh mesh = bounding_box_mesh(pts, 0.3);
  PointInserter inserter(mesh);
  for (int32_t v = kBoxCornerCount; v < mesh.node_count(); ++v)
    EXPECT_EQ(inserter.insert_bowyer_watson(v).status, InsertStatus::kInserted);
  return mesh;
}

// A point strictly inside tet t in exact arithmetic whose sub-tet on some face is not
// positive in floating point: found by walking from points of the face towards the
// opposite node one rounding step at a time. False if none was found.
bool exact_only_inside_point(const TetMesh& mesh, int32_t t, double q[3]) {
  const int32_t* n = mesh.tet(t);
  for (int f = 0; f < 4; ++f)
    for (int i = 1; i < 20; ++i)
      for (int j = 1; i + j < 20; ++j) {
        const Vec3 x = load(mesh.node(n[kLocalFaceNodes[f][0]]));
        const Vec3 y = load(mesh.node(n[kLocalFaceNodes[f][1]]));
        const Vec3 z = load(mesh.node(n[kLocalFaceNodes[f][2]]));
        const Vec3 o = load(mesh.node(n[f]));
        const Vec3 on_face = x + (i / 20.0) * (y - x) + (j / 20.0) * (z - x);
        for (int step = 1; step < 64; ++step) {
          const Vec3 p = on_face + (step * 0x1p-53) * (o - on_face);
          q[0] = p.x;
          q[1] = p.y;
          q[2] = p.z;
          bool inside = true, float_flat = false;
          for (int k = 0; k < 4; ++k) {
            const double* c[4];
            for (int m = 0; m < 4; ++m) c[m] = m == k ? q : mesh.node(n[m]);
            inside = inside && geometry::orient3d(c[0], c[1], c[2], c[3]) > 0;
            float_flat = float_flat || orientation(c[0], c[1], c[2], c[3]) <= 0;
          }
          if (inside && float_flat) return true;
          if (inside) break;  // further steps only move away from the face
        }
      }
  return false;
}

// Boundary recovery's Steiner points went in by splits checked in exact arithmetic only; a
// point a rounding step off a face then made a tet whose floating-point volume is negative,
// which TetMesh::check rejects (S12 and S01 ended recovery with such tets). The split
// recovery uses now refuses that point and leaves the mesh as it was.
TEST(RecoverySplits, APointInsideOnlyInExactArithmeticIsRefused_S12NegativeVolumes) {
  TetMesh mesh = tetrahedron_in_a_box();
  ASSERT_TRUE(mesh.check().ok);
  int32_t t = -1;
  double q[3];
  for (int32_t s = 0; s < mesh.tet_slot_count() && t < 0; ++s)
    if (mesh.tet(s)[0] >= 0 && exact_only_inside_point(mesh, s, q)) t = s;
  ASSERT_GE(t, 0) << "no point found that only exact arithmetic puts inside a tet";
  const int64_t tets = mesh.live_tet_count();
  const double volume = mesh.total_volume();

  RecoveryOptions options;
  Recoverer rec(mesh, options);
  const int32_t node = rec.new_node(q);
  EXPECT_FALSE(rec.insert_checked(node, t));
  EXPECT_EQ(mesh.node_tet(node), -1);
  EXPECT_EQ(mesh.live_tet_count(), tets);
  const MeshCheck refused = mesh.check();
  EXPECT_TRUE(refused.ok) << refused.message;

  // The refused node is reused for the next point; a point well inside goes in (1-4).
  rec.unplaced.push_back(node);
  const int32_t* n = mesh.tet(t);
  double centroid[3] = {0, 0, 0};
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) centroid[k] += 0.25 * mesh.node(n[i])[k];
  EXPECT_EQ(rec.new_node(centroid), node);
  EXPECT_TRUE(rec.insert_checked(node, t));
  EXPECT_GE(mesh.node_tet(node), 0);
  EXPECT_EQ(mesh.live_tet_count(), tets + 3);
  const MeshCheck inserted = mesh.check();
  EXPECT_TRUE(inserted.ok) << inserted.message;
  EXPECT_NEAR(mesh.total_volume(), volume, 1e-12 * volume);
}

// A surface's nodes inserted by Bowyer-Watson into a box around it, and its triangles in the
// mesh's node ids: the input of a recovery.
struct RecoveryInput {
  TetMesh mesh;
  std::vector<int32_t> tris;
  double volume = 0;
};

RecoveryInput boxed_surface_nodes(const std::string& path) {
  const io::SurfaceData surface = io::read_surface(path);
  RecoveryInput in{bounding_box_mesh(surface.xyz, 0.1), surface.tris, 0};
  std::vector<int32_t> nodes;
  for (int32_t v = kBoxCornerCount; v < in.mesh.node_count(); ++v) nodes.push_back(v);
  PointInserter inserter(in.mesh);
  for (int32_t v : brio_order(in.mesh, nodes, 1))
    EXPECT_EQ(inserter.insert_bowyer_watson(v).status, InsertStatus::kInserted);
  for (int32_t& v : in.tris) v += kBoxCornerCount;
  in.volume = in.mesh.total_volume();
  return in;
}

// Two recoveries of the same input that must agree bit for bit: the same statistics, nodes,
// tets slot by slot and face tags; the second also valid, positive and volume-keeping.
void expect_same_recovery(const RecoveryStats& a, const TetMesh& without, const RecoveryStats& b,
                          const TetMesh& with, double volume) {
  EXPECT_EQ(b.unrecovered, 0);
  EXPECT_EQ(a.unrecovered, b.unrecovered);
  EXPECT_EQ(a.steiner_points, b.steiner_points);
  EXPECT_EQ(a.surface_steiner_points, b.surface_steiner_points);
  EXPECT_EQ(a.flips_2_3, b.flips_2_3);
  EXPECT_EQ(a.edge_removals, b.edge_removals);
  EXPECT_EQ(a.steiner_moves, b.steiner_moves);
  EXPECT_TRUE(without.coordinates() == with.coordinates());  // bit-identical nodes
  ASSERT_EQ(without.tet_slot_count(), with.tet_slot_count());
  for (int32_t t = 0; t < with.tet_slot_count(); ++t) {
    ASSERT_EQ(without.tet_alive(t), with.tet_alive(t)) << "slot " << t;
    if (!with.tet_alive(t)) continue;
    EXPECT_TRUE(std::equal(with.tet(t), with.tet(t) + 4, without.tet(t))) << "slot " << t;
    EXPECT_GT(with.tet_volume(t), 0) << "slot " << t;
    for (int f = 0; f < 4; ++f) EXPECT_EQ(with.face_tag(t, f), without.face_tag(t, f));
  }
  const MeshCheck check = with.check();
  EXPECT_TRUE(check.ok) << check.message;
  EXPECT_NEAR(with.total_volume(), volume, 1e-12 * volume);
}

// netgen's part1 (CAD: many exactly coplanar nodes, so many orientations the filter cannot
// decide) in a Delaunay box: recovery with the orientation memo must give the very mesh it
// gives without it, through flips, interior points, surface splits and their suppression
// (which moves nodes, and the memo is by node ids).
TEST(RecoveryOrientationMemo, CoplanarCadSurfaceGivesTheSameMeshWithAndWithoutTheMemo) {
  const RecoveryInput in =
      boxed_surface_nodes(TETMESH_TEST_DATA_DIR "/surfaces/S00_netgen_part1/netgen_part1.off");
  RecoveryOptions plain;
  plain.memoize_orientations = false;
  TetMesh without = in.mesh, with = in.mesh;
  const RecoveryStats a = recover_boundary(without, in.tris, plain);
  const RecoveryStats b = recover_boundary(with, in.tris);
  EXPECT_EQ(a.memoized_orientations, 0);
  EXPECT_GT(b.memoized_orientations, 1000);
  EXPECT_GT(b.surface_steiner_points, 0);  // the suppression path ran
  expect_same_recovery(a, without, b, with, in.volume);
}

// The crossing search tests each face once and caches the target's tests by edge and node;
// the search's choices follow the order of the crossings and hit tets it lists, so recovery
// with the caches must give the very mesh of evaluating every face and edge of every tet
// (netgen's hinge: coplanar nodes, so many zero orientations and coplanar edge crossings;
// part1 was too small to tell a face test lost from one side, the hinge tells it).
TEST(RecoveryCrossingCache, CoplanarCadSurfaceGivesTheSameMeshWithAndWithoutTheCache) {
  const RecoveryInput in =
      boxed_surface_nodes(TETMESH_TEST_DATA_DIR "/surfaces/S01_netgen_hinge/netgen_hinge.off");
  RecoveryOptions plain;
  plain.cache_crossing_tests = false;
  TetMesh without = in.mesh, with = in.mesh;
  const RecoveryStats a = recover_boundary(without, in.tris, plain);
  const RecoveryStats b = recover_boundary(with, in.tris);
  EXPECT_GT(b.flips_2_3 + b.edge_removals, 50);  // the flip search ran
  expect_same_recovery(a, without, b, with, in.volume);
}

}  // namespace
}  // namespace tetmesh::generation::recovery
