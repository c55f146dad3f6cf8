#include "generation/steiner_suppression.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "generation/boundary_recovery.hpp"
#include "geometry/predicates.hpp"
#include "insertion/bounding_box.hpp"
#include "insertion/insertion.hpp"
#include "quality/quality.hpp"

namespace tetmesh::generation {
namespace {

// A tet surface (nodes 8..11 after the box corners) in a Delaunay box: its four triangles
// are faces of the mesh.
struct TetSurface {
  TetMesh mesh;
  std::vector<int32_t> tris;
};

TetSurface tet_surface() {
  const std::vector<double> pts = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  TetSurface s{bounding_box_mesh(pts, 0.3), {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2}};
  PointInserter inserter(s.mesh);
  for (int32_t v = kBoxCornerCount; v < s.mesh.node_count(); ++v)
    EXPECT_EQ(inserter.insert_bowyer_watson(v).status, InsertStatus::kInserted);
  for (int32_t& v : s.tris) v += kBoxCornerCount;
  return s;
}

// Splits the mesh at point p (on the surface) and returns the new node.
int32_t split_at(TetMesh& mesh, const double p[3]) {
  const int32_t node = mesh.add_nodes(p, 1);
  PointInserter inserter(mesh);
  EXPECT_EQ(inserter.insert_split(node).status, InsertStatus::kInserted);
  return node;
}

void expect_surface_back(TetSurface& s, const SuppressionResult& r, double volume, size_t merged) {
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.merged.size(), merged);
  for (size_t i = 0; i < s.tris.size() / 3; ++i)
    EXPECT_TRUE(mesh_has_face(s.mesh, s.tris[3 * i], s.tris[3 * i + 1], s.tris[3 * i + 2]))
        << "triangle " << i;
  const MeshCheck check = s.mesh.check();
  EXPECT_TRUE(check.ok) << check.message;
  EXPECT_NEAR(s.mesh.total_volume(), volume, 1e-12 * volume);
  // No moved point is left on the plane of a surface triangle it was on.
  for (int32_t v : r.moved_nodes)
    for (size_t i = 0; i < s.tris.size() / 3; ++i)
      EXPECT_NE(geometry::orient3d(s.mesh.node(s.tris[3 * i]), s.mesh.node(s.tris[3 * i + 1]),
                                   s.mesh.node(s.tris[3 * i + 2]), s.mesh.node(v)),
                0);
}

TEST(SteinerSuppression, EdgeMidpointLeavesTheSurfaceAndBothTrianglesComeBack) {
  TetSurface s = tet_surface();
  const double volume = s.mesh.total_volume();
  const int32_t a = s.tris[0], b = s.tris[2];  // edge (0, 1) of triangles 0 and 1
  const double mid[3] = {0.5, 0, 0};
  const int32_t m = split_at(s.mesh, mid);
  // The pieces of triangles 0 (0, 2, 1) and 1 (0, 1, 3), in their orientation.
  const int32_t n2 = s.tris[1], n3 = s.tris[5];
  const std::vector<SurfacePiece> around = {
      {{a, n2, m}, 0}, {{m, n2, b}, 0}, {{a, m, n3}, 1}, {{m, b, n3}, 1}};
  for (const SurfacePiece& piece : around)
    ASSERT_TRUE(mesh_has_face(s.mesh, piece.nodes[0], piece.nodes[1], piece.nodes[2]));
  const int32_t nodes_before = s.mesh.node_count();
  const SuppressionResult r = suppress_surface_steiner(s.mesh, m, around);
  expect_surface_back(s, r, volume, 2);
  EXPECT_EQ(r.moved_nodes.size(), 2u);  // inside and outside the tet surface
  EXPECT_EQ(s.mesh.node_count(), nodes_before + 1);
}

TEST(SteinerSuppression, FacePointLeavesTheSurface) {
  TetSurface s = tet_surface();
  const double volume = s.mesh.total_volume();
  const int32_t a = s.tris[6], b = s.tris[7], c = s.tris[8];  // triangle 2 (1, 2, 3)
  const double centroid[3] = {0.25, 0.25, 0.5};               // exactly on the plane x + y + z = 1
  const int32_t m = split_at(s.mesh, centroid);
  const std::vector<SurfacePiece> around = {{{a, b, m}, 2}, {{b, c, m}, 2}, {{c, a, m}, 2}};
  for (const SurfacePiece& piece : around)
    ASSERT_TRUE(mesh_has_face(s.mesh, piece.nodes[0], piece.nodes[1], piece.nodes[2]));
  const SuppressionResult r = suppress_surface_steiner(s.mesh, m, around);
  expect_surface_back(s, r, volume, 1);
}

TEST(SteinerSuppression, IncompleteFanIsRefusedAndTheMeshUnchanged) {
  TetSurface s = tet_surface();
  const int32_t a = s.tris[6], b = s.tris[7], c = s.tris[8];
  const double centroid[3] = {0.25, 0.25, 0.5};  // exactly on the plane x + y + z = 1
  const int32_t m = split_at(s.mesh, centroid);
  const int64_t tets = s.mesh.live_tet_count();
  // Two of the three pieces: the star is not cut into sectors.
  const SuppressionResult r = suppress_surface_steiner(s.mesh, m, {{{a, b, m}, 2}, {{b, c, m}, 2}});
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(s.mesh.live_tet_count(), tets);
  EXPECT_TRUE(mesh_has_face(s.mesh, c, a, m));
  EXPECT_TRUE(s.mesh.check().ok);
}

// An interior Steiner point 1e-7 above a face (S00's came from recovery, 7e-8 to 2e-7 off its
// faces): spreading moves it into the volume, and the mesh and its boundary stay as they are.
TEST(SpreadSteinerPoints, PointAHairAboveAFaceMovesIntoTheVolume_S00FlatTets) {
  const std::vector<double> xyz = {0, 0, 0, 4, 0, 0, 0, 4, 0, 0, 0, 4, 1, 1, 1e-7};
  TetMesh m = TetMesh::from_arrays(xyz, {4, 1, 2, 3, 0, 4, 2, 3, 0, 1, 4, 3, 0, 1, 2, 4}, {});
  m.set_boundary_triangles({0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2}, {1, 2, 3, 4});
  auto worst = [&] {
    double w = 0;
    for (int32_t t = 0; t < m.tet_slot_count(); ++t) {
      const int32_t* n = m.tet(t);
      w = std::max(w, quality::wcn(m.node(n[0]), m.node(n[1]), m.node(n[2]), m.node(n[3])));
    }
    return w;
  };
  ASSERT_GT(worst(), 1e6);
  const std::vector<int32_t> tets = m.live_tet_nodes();
  EXPECT_GT(spread_steiner_points(m, {4}), 0);
  EXPECT_LT(worst(), 5.0);
  EXPECT_GT(m.node(4)[2], 0.5);
  EXPECT_EQ(m.live_tet_nodes(), tets);  // moves only
  const MeshCheck c = m.check();
  EXPECT_TRUE(c.ok) << c.message;
  EXPECT_NEAR(m.total_volume(), 32.0 / 3.0, 1e-12);
  for (int32_t v = 0; v < 4; ++v) EXPECT_TRUE(m.node_on_boundary(v));
  // Boundary nodes never move.
  const std::vector<double> before = m.coordinates();
  EXPECT_EQ(spread_steiner_points(m, {0, 1, 2, 3}), 0);
  EXPECT_EQ(m.coordinates(), before);
}

}  // namespace
}  // namespace tetmesh::generation
