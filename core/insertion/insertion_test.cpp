#include "insertion/insertion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/geometry.hpp"
#include "insertion/bounding_box.hpp"
#include "insertion/insertion_test_util.hpp"
#include "mesh/mesh_builders.hpp"
#include "mesh/mesh_faces.hpp"
#include "quality/quality.hpp"
#include "quality/statistics.hpp"

namespace tetmesh {
namespace {

using insertion_test::first_non_delaunay_face;
using insertion_test::random_points;

double area(const TetMesh& m, const int32_t* tri) {
  const double *a = m.node(tri[0]), *b = m.node(tri[1]), *c = m.node(tri[2]);
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                       u[0] * v[1] - u[1] * v[0]};
  return 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

// Total area of the boundary faces with this tag.
double tagged_area(const TetMesh& m, int32_t tag) {
  std::vector<int32_t> tris, tags;
  m.boundary_faces(tris, tags);
  double sum = 0;
  for (size_t i = 0; i < tags.size(); ++i)
    if (tags[i] == tag) sum += area(m, &tris[3 * i]);
  return sum;
}

// Inserts every node after the box corners by the method, checking the mesh every `every`.
void insert_checked(TetMesh& m, InsertMethod method, int every,
                    const OptimizeOptions& lsoi = lsoi_default_options()) {
  const double volume = m.total_volume();
  PointInserter inserter(m);
  std::vector<int32_t> nodes;
  for (int32_t v = kBoxCornerCount; v < m.node_count(); ++v) nodes.push_back(v);
  int count = 0;
  for (int32_t v : brio_order(m, nodes)) {
    const InsertResult r = inserter.insert(v, method, lsoi);
    ASSERT_EQ(r.status, InsertStatus::kInserted) << "node " << v;
    ASSERT_GE(m.node_tet(v), 0);
    if (++count % every == 0) {
      const MeshCheck c = m.check();
      ASSERT_TRUE(c.ok) << "after " << count << ": " << c.message;
      ASSERT_NEAR(m.total_volume(), volume, 1e-12 * volume);
    }
  }
  const MeshCheck c = m.check();
  ASSERT_TRUE(c.ok) << c.message;
  EXPECT_NEAR(m.total_volume(), volume, 1e-12 * volume);
}

TEST(BowyerWatson, RandomPointsGiveAValidDelaunayMesh) {
  TetMesh m = bounding_box_mesh(random_points(1500, 11));
  insert_checked(m, InsertMethod::kBowyerWatson, 10);
  EXPECT_EQ(first_non_delaunay_face(m), "");
  for (int32_t v = 0; v < m.node_count(); ++v) EXPECT_GE(m.node_tet(v), 0);
}

// insert_nodes reserves its tet slots up front; one PointInserter on an unreserved mesh, fed
// the same BRIO order, must build the very same slots (the reservation changes no result).
TEST(BowyerWatson, ReservedSlotsGiveTheSameMeshAsGrowingOnDemand) {
  const std::vector<double> pts = random_points(3000, 21);
  TetMesh reserved = bounding_box_mesh(pts);
  TetMesh grown = bounding_box_mesh(pts);
  std::vector<int32_t> nodes;
  for (int32_t v = kBoxCornerCount; v < reserved.node_count(); ++v) nodes.push_back(v);
  const InsertReport r = insert_nodes(reserved, nodes, InsertMethod::kBowyerWatson);
  EXPECT_EQ(r.inserted, 3000);
  PointInserter inserter(grown);
  for (int32_t v : brio_order(grown, nodes))
    ASSERT_EQ(inserter.insert_bowyer_watson(v).status, InsertStatus::kInserted);
  ASSERT_EQ(reserved.tet_slot_count(), grown.tet_slot_count());
  for (int32_t t = 0; t < grown.tet_slot_count(); ++t)
    for (int f = 0; f < 4; ++f) {
      ASSERT_EQ(reserved.tet(t)[f], grown.tet(t)[f]) << "slot " << t;
      ASSERT_EQ(reserved.neighbor(t, f), grown.neighbor(t, f)) << "slot " << t;
    }
}

// A point at the centre of cospherical points has every tet in its cavity: one huge
// replace_tets (a face table far above the scratch kept between calls), then small ones.
TEST(BowyerWatson, WholeMeshCavityThenSmallCavitiesStayValidAndDelaunay) {
  std::vector<double> pts;
  const double golden = 3.883222077450933;  // pi (3 - sqrt 5): a Fibonacci sphere
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2 * i + 1.0) / n, r = std::sqrt(1 - z * z);
    pts.insert(pts.end(), {r * std::cos(golden * i), r * std::sin(golden * i), z});
  }
  TetMesh m = bounding_box_mesh(pts, 0.5);
  std::vector<int32_t> nodes;
  for (int32_t v = kBoxCornerCount; v < m.node_count(); ++v) nodes.push_back(v);
  ASSERT_EQ(insert_nodes(m, nodes, InsertMethod::kBowyerWatson).inserted, n);
  const std::vector<double> centre = {1e-3, -2e-3, 3e-3};
  const int32_t c = m.add_nodes(centre.data(), 1);
  PointInserter inserter(m);
  const InsertResult big = inserter.insert_bowyer_watson(c);
  ASSERT_EQ(big.status, InsertStatus::kInserted);
  EXPECT_GT(big.cavity_tets, n);  // the tets inside the sphere
  const std::vector<double> more = random_points(200, 5, -0.5, 0.5);
  const int32_t first = m.add_nodes(more.data(), 200);
  for (int32_t v = first; v < first + 200; ++v)
    ASSERT_EQ(inserter.insert_bowyer_watson(v).status, InsertStatus::kInserted);
  const MeshCheck check = m.check();
  ASSERT_TRUE(check.ok) << check.message;
  EXPECT_EQ(first_non_delaunay_face(m), "");
}

TEST(BowyerWatson, CubicLatticeIsDelaunayThanksToThePerturbation) {
  std::vector<double> pts;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k) pts.insert(pts.end(), {double(i), double(j), double(k)});
  TetMesh m = bounding_box_mesh(pts, 0.2);
  insert_checked(m, InsertMethod::kBowyerWatson, 1);
  EXPECT_EQ(first_non_delaunay_face(m), "");
  EXPECT_EQ(m.node_count(), kBoxCornerCount + 216);
}

TEST(BowyerWatson, LatticeInTheSeedsFiveTetBoxStaysValid) {
  // The 5-tet box is not Delaunay, so some cavities need shrinking: the mesh stays valid.
  std::vector<double> pts;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k) pts.insert(pts.end(), {double(i), double(j), double(k)});
  TetMesh m = bounding_box_mesh(pts, 0.1, BoxSplit::kFiveTets);
  insert_checked(m, InsertMethod::kBowyerWatson, 1);
}

TEST(BowyerWatson, DuplicateAndOutsidePointsAreRefused) {
  TetMesh m = bounding_box_mesh({0.2, 0.3, 0.4, 0.2, 0.3, 0.4, 0.9, 0.9, 0.9}, 0.1);
  m.node(10)[0] = 1e6;  // an isolated node may sit anywhere: this one is outside the box
  PointInserter ins(m);
  EXPECT_EQ(ins.insert_bowyer_watson(8).status, InsertStatus::kInserted);
  const InsertResult dup = ins.insert_bowyer_watson(9);
  EXPECT_EQ(dup.status, InsertStatus::kDuplicate);
  EXPECT_EQ(dup.duplicate_of, 8);
  EXPECT_EQ(m.node_tet(9), -1);
  EXPECT_EQ(ins.insert_bowyer_watson(10).status, InsertStatus::kOutside);
  EXPECT_EQ(ins.insert_bowyer_watson(8).status, InsertStatus::kNotIsolated);
  EXPECT_TRUE(m.check().ok);
}

// A point a hair inside a tet, off a protected oblique face (a, b, c): exactly on the tet's
// side, but the tet it makes with that face is not positive in floating point, the zero-volume
// tets S12's tiling points made after recovery. With require_float_positive the point is
// refused (kFlat) and the mesh is unchanged; without it, that tet is made.
TEST(BowyerWatson, RequireFloatPositiveRefusesARoundedFlatTet_S12ZeroVolumeTilingTets) {
  const double a[3] = {0.031351, 0.017951, -0.000063}, b[3] = {0.031498, 0.017951, 0.000406},
               c[3] = {0.031341, 0.018284, -0.000059};
  double n[3] = {(b[1] - a[1]) * (c[2] - a[2]) - (b[2] - a[2]) * (c[1] - a[1]),
                 (b[2] - a[2]) * (c[0] - a[0]) - (b[0] - a[0]) * (c[2] - a[2]),
                 (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])};
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  std::vector<double> pts(a, a + 3);
  pts.insert(pts.end(), b, b + 3);
  pts.insert(pts.end(), c, c + 3);
  for (int side : {1, -1})
    for (int k = 0; k < 3; ++k) pts.push_back((a[k] + b[k] + c[k]) / 3 + side * 2e-3 * n[k] / len);
  // A point of the triangle, rounded, that is exactly on the first apex's side of the plane
  // and not on it in floating point.
  const double* d = &pts[9];
  const int apex_side = geometry::orient3d(a, b, c, d);
  double p[3];
  bool found = false;
  for (int i = 1; i < 40 && !found; ++i)
    for (int j = 1; i + j < 40 && !found; ++j) {
      for (int k = 0; k < 3; ++k)
        p[k] = a[k] + (i / 40.0) * (b[k] - a[k]) + (j / 40.0) * (c[k] - a[k]);
      found = geometry::orient3d(a, b, c, p) == apex_side && orientation(a, b, c, p) != apex_side;
    }
  ASSERT_TRUE(found);
  pts.insert(pts.end(), p, p + 3);
  for (bool require : {true, false}) {
    TetMesh m = bounding_box_mesh(pts, 0.1);
    PointInserter ins(m);
    for (int32_t v = kBoxCornerCount; v < kBoxCornerCount + 5; ++v)
      ASSERT_EQ(ins.insert_bowyer_watson(v).status, InsertStatus::kInserted);
    const int32_t tri[3] = {kBoxCornerCount, kBoxCornerCount + 1, kBoxCornerCount + 2};
    bool has_face = false;
    std::vector<int32_t> star;
    m.tets_around_node(tri[0], star);
    for (int32_t t : star)
      has_face =
          has_face || (local_index(m.tet(t), tri[1]) >= 0 && local_index(m.tet(t), tri[2]) >= 0);
    ASSERT_TRUE(has_face);
    m.set_boundary_triangles(std::vector<int32_t>(tri, tri + 3), {5});
    const int64_t tets_before = m.live_tet_count();
    ins.require_float_positive = require;
    const InsertStatus status = ins.insert_bowyer_watson(kBoxCornerCount + 5).status;
    int flat = 0;
    for (int32_t t = 0; t < m.tet_slot_count(); ++t) {
      if (!m.tet_alive(t)) continue;
      const int32_t* q = m.tet(t);
      flat += orientation(m.node(q[0]), m.node(q[1]), m.node(q[2]), m.node(q[3])) <= 0;
    }
    if (require) {
      EXPECT_EQ(status, InsertStatus::kFlat);
      EXPECT_EQ(flat, 0);
      EXPECT_EQ(m.live_tet_count(), tets_before);
      EXPECT_EQ(m.node_tet(kBoxCornerCount + 5), -1);
      EXPECT_TRUE(m.check().ok) << m.check().message;
    } else {
      EXPECT_EQ(status, InsertStatus::kInserted);
      EXPECT_GT(flat, 0);  // what the option guards against
    }
  }
}

TEST(BowyerWatson, CavityStopsAtProtectedFaces) {
  // A 4x4x4 grid with the plane x = 2 declared as a constraint (tag 5): random points on
  // both sides must leave the plane covered by tag-5 faces, all still on x = 2.
  MeshArrays a = structured_box_mesh(4, 4, 4);
  TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, {});
  std::vector<int32_t> tris;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t)
    for (int f = 0; f < 4; ++f) {
      const int32_t* n = m.tet(t);
      bool on_plane = m.neighbor(t, f) > (4 * t + f);
      for (int i = 0; i < 3 && on_plane; ++i) on_plane = m.node(n[kLocalFaceNodes[f][i]])[0] == 2;
      if (on_plane)
        for (int i = 0; i < 3; ++i) tris.push_back(n[kLocalFaceNodes[f][i]]);
    }
  ASSERT_EQ(tris.size(), 3u * 32);
  m.set_boundary_triangles(tris, std::vector<int32_t>(32, 5));
  const int32_t first = m.node_count();
  const InsertReport r = insert_points(m, random_points(400, 5, 0.05, 3.95));
  EXPECT_EQ(r.inserted, 400);
  ASSERT_TRUE(m.check().ok) << m.check().message;
  EXPECT_NEAR(tagged_area(m, 5), 16.0, 1e-12);
  std::vector<int32_t> btris, btags;
  m.boundary_faces(btris, btags);
  for (size_t i = 0; i < btags.size(); ++i)
    if (btags[i] == 5) {
      for (int k = 0; k < 3; ++k) EXPECT_EQ(m.node(btris[3 * i + k])[0], 2.0);
    }
  EXPECT_NEAR(m.total_volume(), 64.0, 1e-12);
  EXPECT_GE(m.node_tet(first + 399), 0);
}

TEST(BowyerWatson, NonDelaunayMeshStaysValidByShrinkingTheCavity) {
  // A jittered grid is far from Delaunay: circumsphere cavities are not star-shaped there,
  // and the tets that hide a cavity face from the point must be dropped.
  MeshArrays a = structured_box_mesh(5, 5, 5, 0.24, 3);
  TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, {});
  const double volume = m.total_volume();
  const int32_t first = append_nodes(m, random_points(300, 8, 0.01, 4.99));
  PointInserter ins(m);
  int dropped = 0;
  for (int32_t v = first; v < m.node_count(); ++v) {
    const InsertResult r = ins.insert_bowyer_watson(v);
    ASSERT_EQ(r.status, InsertStatus::kInserted);
    dropped += r.dropped_tets;
    const MeshCheck c = m.check();
    ASSERT_TRUE(c.ok) << "node " << v << ": " << c.message;
  }
  EXPECT_GT(dropped, 0);
  EXPECT_NEAR(m.total_volume(), volume, 1e-12 * volume);
}

TEST(LawsonSplit, TetFaceAndEdgeSplitCounts) {
  // Two tets sharing face (1, 2, 3).
  TetMesh m = TetMesh::from_arrays(
      {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1, 0.2, 0.2, 0.2, 0.25, 0.5, 0.25, 0.5, 0.5, 0},
      {0, 1, 2, 3, 1, 2, 3, 4}, {});
  PointInserter ins(m);
  InsertResult r = ins.insert_split(5);  // inside tet 0: 1-4
  EXPECT_EQ(r.where, Location::kInside);
  EXPECT_EQ(r.cavity_tets, 1);
  EXPECT_EQ(r.new_tets, 4);
  ASSERT_TRUE(m.check().ok) << m.check().message;
  r = ins.insert_split(6);  // on the shared face: 2-6
  EXPECT_EQ(r.where, Location::kOnFace);
  EXPECT_EQ(r.cavity_tets, 2);
  EXPECT_EQ(r.new_tets, 6);
  EXPECT_FALSE(r.protected_split);
  ASSERT_TRUE(m.check().ok) << m.check().message;
  r = ins.insert_split(7);  // on hull edge (1, 2): tets around it are split in two
  EXPECT_EQ(r.where, Location::kOnEdge);
  EXPECT_EQ(r.new_tets, 2 * r.cavity_tets);
  EXPECT_TRUE(r.protected_split);  // the hull faces through the edge are split
  ASSERT_TRUE(m.check().ok) << m.check().message;
  EXPECT_NEAR(m.total_volume(), 1.0 / 6 + 1.0 / 3, 1e-15);
  EXPECT_TRUE(m.node_on_boundary(7));
  EXPECT_FALSE(m.node_on_boundary(6));
}

TEST(LawsonSplit, ProtectedFaceAndEdgeKeepTheirTags) {
  MeshArrays a = structured_box_mesh(2, 1, 1);
  TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, {});
  std::vector<int32_t> tris;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t)
    for (int f = 0; f < 4; ++f) {
      const int32_t* n = m.tet(t);
      bool on_plane = m.neighbor(t, f) > (4 * t + f);
      for (int i = 0; i < 3 && on_plane; ++i) on_plane = m.node(n[kLocalFaceNodes[f][i]])[0] == 1;
      if (on_plane)
        for (int i = 0; i < 3; ++i) tris.push_back(n[kLocalFaceNodes[f][i]]);
    }
  ASSERT_EQ(tris.size(), 6u);
  m.set_boundary_triangles(tris, {9, 9});
  // On the protected plane x = 1: strictly inside a triangle, then on its diagonal edge,
  // then on a hull face (x = 0) and a hull edge.
  const int32_t first = append_nodes(m, {1, 0.8, 0.1, 1, 0.5, 0.5, 0, 0.7, 0.2, 2, 1, 0.5});
  for (InsertMethod method : {InsertMethod::kBowyerWatson, InsertMethod::kSplit}) {
    TetMesh copy = m;
    PointInserter ins(copy);
    for (int32_t v = first; v < first + 4; ++v) {
      const InsertResult r = ins.insert(v, method);
      ASSERT_EQ(r.status, InsertStatus::kInserted);
      EXPECT_TRUE(r.protected_split) << "node " << v;
      ASSERT_TRUE(copy.check().ok) << copy.check().message;
      EXPECT_TRUE(copy.node_on_boundary(v));
    }
    EXPECT_NEAR(tagged_area(copy, 9), 1.0, 1e-15);
    EXPECT_NEAR(tagged_area(copy, kDefaultBoundaryTag), 10.0, 1e-14);
    std::vector<int32_t> btris, btags;
    copy.boundary_faces(btris, btags);
    EXPECT_EQ(std::count(btags.begin(), btags.end(), 9), 2 + 2 + 2);  // 1-3 then edge 2-4
    EXPECT_NEAR(copy.total_volume(), 2.0, 1e-15);
  }
}

TEST(Lsoi, RandomPointsStayValidAndBoundaryIsKept) {
  TetMesh m = bounding_box_mesh(random_points(150, 21), 0.1);
  std::vector<int32_t> tris0, tags0;
  m.boundary_faces(tris0, tags0);
  insert_checked(m, InsertMethod::kLsoi, 10);
  std::vector<int32_t> tris1, tags1;
  m.boundary_faces(tris1, tags1);
  EXPECT_EQ(tris1, tris0);
  const quality::MeshQuality q = quality::mesh_quality(
      m.coordinates().data(), m.node_count(), m.live_tet_nodes().data(), m.live_tet_count());
  EXPECT_EQ(q.inverted, 0);
}

TEST(InsertPoints, AppendsAndInsertsInOneCall) {
  TetMesh m = bounding_box_mesh({0, 0, 0, 1, 1, 1});
  int32_t first = -1;
  const InsertReport r =
      insert_points(m, random_points(300, 2), InsertMethod::kBowyerWatson, &first);
  EXPECT_EQ(first, kBoxCornerCount + 2);
  EXPECT_EQ(r.inserted, 300);
  EXPECT_EQ(r.duplicates, 0);
  ASSERT_TRUE(m.check().ok);
  EXPECT_EQ(first_non_delaunay_face(m), "");
  // The two isolated box-sizing points were not asked for.
  EXPECT_EQ(m.node_tet(kBoxCornerCount), -1);
}

}  // namespace
}  // namespace tetmesh
