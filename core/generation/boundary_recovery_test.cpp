#include "generation/boundary_recovery.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "geometry/predicates.hpp"
#include "insertion/bounding_box.hpp"
#include "insertion/insertion.hpp"
#include "io/mesh_io.hpp"

namespace tetmesh::generation {
namespace {

// Points in a Delaunay box; the triangles refer to the points (0-based), shifted here to
// mesh ids.
struct Case {
  TetMesh mesh;
  std::vector<int32_t> tris;
};

Case delaunay_case(const std::vector<double>& points, const std::vector<int32_t>& tris) {
  Case c{bounding_box_mesh(points, 0.3), tris};
  std::vector<int32_t> nodes;
  for (int32_t v = kBoxCornerCount; v < c.mesh.node_count(); ++v) nodes.push_back(v);
  PointInserter inserter(c.mesh);
  for (int32_t v : brio_order(c.mesh, nodes, 7))
    EXPECT_EQ(inserter.insert_bowyer_watson(v).status, InsertStatus::kInserted);
  for (int32_t& v : c.tris) v += kBoxCornerCount;
  return c;
}

void expect_recovered(Case& c, const RecoveryStats& stats, double volume) {
  EXPECT_EQ(stats.unrecovered, 0);
  EXPECT_TRUE(stats.unrecovered_triangles.empty());
  for (size_t i = 0; i < c.tris.size() / 3; ++i)
    EXPECT_TRUE(mesh_has_face(c.mesh, c.tris[3 * i], c.tris[3 * i + 1], c.tris[3 * i + 2]))
        << "triangle " << i;
  const MeshCheck check = c.mesh.check();
  EXPECT_TRUE(check.ok) << check.message;
  EXPECT_NEAR(c.mesh.total_volume(), volume, 1e-12 * volume);
}

TEST(BoundaryRecovery, EdgeThroughAColumnOfTetsComesBackByFlips) {
  // a = node 0, b = node 1 on the z axis; rings of points around the axis at radius 0.6 make
  // the Delaunay mesh connect ring points across the axis instead of a to b (five points a
  // ring, so no ring edge meets the axis).
  std::vector<double> pts = {0, 0, 0, 0, 0, 4, 5, 0, 2};
  for (int level = 1; level <= 3; ++level)
    for (int k = 0; k < 5; ++k) {
      const double angle = M_PI / 5 + k * 2 * M_PI / 5 + level * 0.2;
      pts.insert(pts.end(), {0.6 * std::cos(angle), 0.6 * std::sin(angle), double(level)});
    }
  Case c = delaunay_case(pts, {0, 2, 1});
  ASSERT_FALSE(mesh_has_edge(c.mesh, c.tris[0], c.tris[2]) &&
               mesh_has_edge(c.mesh, c.tris[2], c.tris[1]) &&
               mesh_has_edge(c.mesh, c.tris[0], c.tris[1]) &&
               mesh_has_face(c.mesh, c.tris[0], c.tris[1], c.tris[2]));
  const double volume = c.mesh.total_volume();
  const RecoveryStats stats = recover_boundary(c.mesh, c.tris);
  EXPECT_EQ(stats.missing_after_insertion, 1);
  EXPECT_EQ(stats.recovered_by_flips + stats.recovered_with_steiner, 1);
  EXPECT_GT(stats.flips_2_3 + stats.edge_removals, 0);
  expect_recovered(c, stats, volume);
}

// Schönhardt's twisted prism: its interior has no tetrahedralization without a Steiner
// point, so recovering all 8 triangles needs one.
TEST(BoundaryRecovery, SchoenhardtPrismIsRecovered) {
  std::vector<double> pts;
  const double twist = M_PI / 6;
  for (int level = 0; level < 2; ++level)
    for (int k = 0; k < 3; ++k) {
      const double angle = 2 * M_PI * k / 3 + level * twist;
      pts.insert(pts.end(), {std::cos(angle), std::sin(angle), double(level)});
    }
  // Bottom 0 1 2, top 3 4 5; side quads (k, k+1, k+1+3, k+3) split by the diagonal that
  // makes the prism non-convex: (k, k+1+3) for a positive twist.
  std::vector<int32_t> tris = {0, 2, 1, 3, 4, 5};
  for (int k = 0; k < 3; ++k) {
    const int32_t b0 = k, b1 = (k + 1) % 3, t0 = 3 + k, t1 = 3 + (k + 1) % 3;
    tris.insert(tris.end(), {b0, b1, t1, b0, t1, t0});
  }
  // Not convex: the plane of some side triangle has prism vertices strictly on both sides.
  bool reflex = false;
  for (size_t i = 2; i < tris.size() / 3; ++i) {
    int above = 0, below = 0;
    for (int32_t v = 0; v < 6; ++v) {
      const int s = geometry::orient3d(&pts[3 * tris[3 * i]], &pts[3 * tris[3 * i + 1]],
                                       &pts[3 * tris[3 * i + 2]], &pts[3 * v]);
      above += s > 0;
      below += s < 0;
    }
    reflex = reflex || (above > 0 && below > 0);
  }
  ASSERT_TRUE(reflex);
  Case c = delaunay_case(pts, tris);
  const double volume = c.mesh.total_volume();
  const RecoveryStats stats = recover_boundary(c.mesh, c.tris);
  EXPECT_GT(stats.missing_after_insertion, 0);
  expect_recovered(c, stats, volume);
  EXPECT_GT(stats.steiner_points, 0);
}

// The boundary of a 3x3x3 block of unit cubes (every lattice point a node, the interior
// ones too): cospherical everywhere, so the perturbation picks the face diagonals, and the
// surface's alternating diagonals disagree with many of them.
TEST(BoundaryRecovery, CosphericalLatticeBoundaryIsRecovered) {
  std::vector<double> pts;
  auto id = [](int i, int j, int k) { return int32_t(16 * i + 4 * j + k); };
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) pts.insert(pts.end(), {double(i), double(j), double(k)});
  std::vector<int32_t> tris;
  // Each face of the block: 9 squares, each split by a diagonal alternating with parity.
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side)
      for (int u = 0; u < 3; ++u)
        for (int v = 0; v < 3; ++v) {
          int32_t q[4];
          for (int c = 0; c < 4; ++c) {
            int p[3];
            p[axis] = 3 * side;
            p[(axis + 1) % 3] = u + (c == 1 || c == 2);
            p[(axis + 2) % 3] = v + (c >= 2);
            q[c] = id(p[0], p[1], p[2]);
          }
          if ((u + v + axis + side) % 2 == 0)
            tris.insert(tris.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
          else
            tris.insert(tris.end(), {q[0], q[1], q[3], q[1], q[2], q[3]});
        }
  Case c = delaunay_case(pts, tris);
  const double volume = c.mesh.total_volume();
  const RecoveryStats stats = recover_boundary(c.mesh, c.tris);
  EXPECT_EQ(stats.triangles, 108);
  expect_recovered(c, stats, volume);
}

TEST(BoundaryRecovery, FacesAlreadyPresentNeedNothing) {
  const std::vector<double> pts = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  Case c = delaunay_case(pts, {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2});
  const double volume = c.mesh.total_volume();
  const RecoveryStats stats = recover_boundary(c.mesh, c.tris);
  EXPECT_EQ(stats.missing_after_insertion, 0);
  EXPECT_EQ(stats.flips_2_3 + stats.edge_removals + stats.steiner_points, 0);
  expect_recovered(c, stats, volume);
}

// netgen's part1: fans of long thin coplanar triangles from an apex that is cocircular with
// the fan's arc. Their spokes are crossed, in the fan's plane, by mesh edges whose rings
// hold 24 to 37 tets (too many to retriangulate), so flips and interior points left 9
// triangles. Splitting each such spoke where the crossing edge meets it, then suppressing
// those surface points, recovers all of them.
TEST(BoundaryRecovery, CadFansOfNetgenPart1AreRecoveredWithSuppressedSurfacePoints) {
  const io::SurfaceData surface =
      io::read_surface(TETMESH_TEST_DATA_DIR "/surfaces/S00_netgen_part1/netgen_part1.off");
  std::vector<int32_t> tris = surface.tris;
  Case c{bounding_box_mesh(surface.xyz, 0.1), {}};
  std::vector<int32_t> nodes;
  for (int32_t v = kBoxCornerCount; v < c.mesh.node_count(); ++v) nodes.push_back(v);
  PointInserter inserter(c.mesh);
  for (int32_t v : brio_order(c.mesh, nodes, 1))
    ASSERT_EQ(inserter.insert_bowyer_watson(v).status, InsertStatus::kInserted);
  for (int32_t& v : tris) v += kBoxCornerCount;
  c.tris = tris;
  const double volume = c.mesh.total_volume();
  const std::vector<double> surface_xyz(
      c.mesh.coordinates().begin(),
      c.mesh.coordinates().begin() + 3 * (kBoxCornerCount + surface.xyz.size() / 3));
  RecoveryOptions flips_and_interior_points;
  flips_and_interior_points.max_surface_splits = 0;
  {
    Case without = c;
    EXPECT_GT(recover_boundary(without.mesh, without.tris, flips_and_interior_points).unrecovered,
              0);
  }
  const RecoveryStats stats = recover_boundary(c.mesh, c.tris);
  EXPECT_EQ(stats.triangles, 380);
  expect_recovered(c, stats, volume);
  EXPECT_GT(stats.surface_steiner_points, 0);
  EXPECT_EQ(stats.suppressed_steiner_points, stats.surface_steiner_points);
  // The surface nodes did not move, and no node is left inside a surface triangle's plane
  // region: every boundary face is an input triangle (checked above), so the Steiner
  // points are all off the surface.
  EXPECT_TRUE(std::equal(surface_xyz.begin(), surface_xyz.end(), c.mesh.coordinates().begin()));
}

// Two pairs of S12 (Igea) triangles, coordinates as read: each pair is a parallelogram
// whose nodes are coplanar in decimal and bent by about 1e-17 after rounding. The mesh holds
// the other diagonal and the missing one passes beside it, so only faces are crossed; their
// 2-3 flip would make the flat tet of the four nodes, which is not positive in floating point.
// Removing the other diagonal (the wider neighbourhood of the crossed face) puts the edge in
// at once; that single move must be kept, not undone for want of a second one.
TEST(BoundaryRecovery, BentParallelogramsComeBackByRemovingTheOtherDiagonal_S12BentParallelograms) {
  const std::vector<double> pts = {0.031351,  0.017951, -0.000063, 0.031498,  0.017951, 0.000406,
                                   0.031488,  0.018284, 0.00041,   0.031341,  0.018284, -0.000059,
                                   -0.012811, 0.007329, -0.041189, -0.0128,   0.007662, -0.041177,
                                   -0.012455, 0.007666, -0.041544, -0.012466, 0.007333, -0.041556};
  const std::vector<int32_t> tris = {1, 0, 2, 2, 0, 3, 4, 5, 6, 6, 7, 4};
  for (int q = 0; q < 2; ++q) {
    const double* p = &pts[12 * q];
    ASSERT_NE(geometry::orient3d(p, p + 3, p + 6, p + 9), 0) << "quad " << q << " is bent";
  }
  Case c = delaunay_case(pts, tris);
  const double volume = c.mesh.total_volume();
  const RecoveryStats stats = recover_boundary(c.mesh, c.tris);
  EXPECT_EQ(stats.missing_after_insertion, 4);
  EXPECT_EQ(stats.recovered_by_flips, 4);
  EXPECT_EQ(stats.surface_steiner_points, 0);
  EXPECT_EQ(stats.steiner_points, 0);
  expect_recovered(c, stats, volume);
  for (int32_t t = 0; t < c.mesh.tet_slot_count(); ++t)
    if (c.mesh.tet_alive(t)) {
      EXPECT_GT(c.mesh.tet_volume(t), 0) << "tet " << t;
    }
}

// The Delaunay mesh of a surface's nodes in a box with the given margin (as generate makes
// it before recovery, without the tiling points).
Case surface_case(const char* path, double margin) {
  const io::SurfaceData surface = io::read_surface(path);
  Case c{bounding_box_mesh(surface.xyz, margin), surface.tris};
  std::vector<int32_t> nodes;
  for (int32_t v = kBoxCornerCount; v < c.mesh.node_count(); ++v) nodes.push_back(v);
  PointInserter inserter(c.mesh);
  for (int32_t v : brio_order(c.mesh, nodes, 1))
    EXPECT_EQ(inserter.insert_bowyer_watson(v).status, InsertStatus::kInserted);
  for (int32_t& v : c.tris) v += kBoxCornerCount;
  return c;
}

// The recovery of `c` by flips alone against flips and cavity cones (no Steiner point, no
// surface split in either); the second one is applied to c.
struct ConeGain {
  RecoveryStats flips, cones;
};

ConeGain recover_with_and_without_cones(Case& c) {
  RecoveryOptions options;
  options.max_cavity_tets = 0;
  options.max_surface_splits = 0;
  options.max_steiner_total = 0;
  ConeGain gain;
  {
    Case without = c;
    gain.flips = recover_boundary(without.mesh, without.tris, options);
  }
  options.max_cavity_tets = RecoveryOptions().max_cavity_tets;
  gain.cones = recover_boundary(c.mesh, c.tris, options);
  return gain;
}

void expect_valid(const Case& c, double volume) {
  const MeshCheck check = c.mesh.check();
  EXPECT_TRUE(check.ok) << check.message;
  EXPECT_NEAR(c.mesh.total_volume(), volume, 1e-12 * volume);
}

// S07's cavity: 8,990 nodes on one sphere, so the Delaunay mesh is made of slivers and 1,542
// surface edges are slightly reflex. A missing edge passes beside a fan of slivers that no
// single flip shortens, and surface splits did not help either (70 triangles were left in
// generate). Re-coning the crossed tets from a node of the missing edge recovers them with
// no Steiner point: in generate (tiling points inside the cavity) all of them; here, on the
// bare Delaunay mesh of the surface nodes, 799 left by flips become 114.
TEST(BoundaryRecovery, NearCosphericalSphereComesBackByCavityCones_S07SphereSlivers) {
  Case c = surface_case(
      TETMESH_TEST_DATA_DIR "/surfaces/S07_queso_cube_with_cavity/queso_cube_with_cavity.off", 1.0);
  const double volume = c.mesh.total_volume();
  const ConeGain gain = recover_with_and_without_cones(c);
  EXPECT_GT(gain.flips.unrecovered, 0);
  EXPECT_GT(gain.cones.cavity_retetrahedralizations, 0);
  EXPECT_LT(gain.cones.unrecovered, gain.flips.unrecovered / 5);
  EXPECT_EQ(gain.cones.steiner_points + gain.cones.surface_steiner_points, 0);
  for (size_t i = 0; i < c.tris.size() / 3; ++i) {
    const bool lost = std::binary_search(gain.cones.unrecovered_triangles.begin(),
                                         gain.cones.unrecovered_triangles.end(), int32_t(i));
    EXPECT_EQ(mesh_has_face(c.mesh, c.tris[3 * i], c.tris[3 * i + 1], c.tris[3 * i + 2]), !lost)
        << "triangle " << i;
  }
  expect_valid(c, volume);
}

// S01's cylinders (radius 5, strips 20 by 0.98, end circles cospherical): the same fans of
// slivers. Cavity cones recover most of what flips leave (187 become 34 here), and the mesh
// stays valid.
TEST(BoundaryRecovery, CosphericalCylinderStripsComeBackByCavityCones_S01HingeStrips) {
  Case c = surface_case(TETMESH_TEST_DATA_DIR "/surfaces/S01_netgen_hinge/hinge.stl", 0.1);
  const double volume = c.mesh.total_volume();
  const ConeGain gain = recover_with_and_without_cones(c);
  EXPECT_GT(gain.cones.cavity_retetrahedralizations, 0);
  EXPECT_LT(gain.cones.unrecovered, gain.flips.unrecovered / 2);
  EXPECT_EQ(gain.cones.steiner_points + gain.cones.surface_steiner_points, 0);
  expect_valid(c, volume);
}

// The rest of S01 (16 triangles of the strips and of the planar fans at z = 5, whose long
// edges neither flips nor cones from their nodes bring back): surface splits, whose pieces
// now also come back by cavity cones, then the suppression of every split point. All 1,212
// triangles are recovered and the surface nodes stay bit-identical.
TEST(BoundaryRecovery, HingeComesBackWithConedPiecesOfSurfaceSplits_S01HingeStrips) {
  Case c = surface_case(TETMESH_TEST_DATA_DIR "/surfaces/S01_netgen_hinge/hinge.stl", 0.1);
  const double volume = c.mesh.total_volume();
  const std::vector<double> surface_xyz(c.mesh.coordinates());
  const RecoveryStats stats = recover_boundary(c.mesh, c.tris);
  EXPECT_EQ(stats.triangles, 1212);
  EXPECT_GT(stats.cavity_retetrahedralizations, 0);
  EXPECT_EQ(stats.suppressed_steiner_points, stats.surface_steiner_points);
  expect_recovered(c, stats, volume);
  EXPECT_TRUE(std::equal(surface_xyz.begin(), surface_xyz.end(), c.mesh.coordinates().begin()));
}

// S01 from its .off: the flat top face z = 5 is made of long sliver triangles, and the tets
// crossing its missing edges are flat along it. Interior Steiner points pulled towards their
// centroids went nearer the plane each time (6e-4, 1e-4, 7e-6, 5e-7 under it), the surface
// split points suppressed among them could only move 2e-7 off it, and generate ended with
// tets of WCN 1.8e7. Now the nearest recovery point is 1.2e-5 off the plane, and the final
// spreading and the optimizer take them further.
TEST(BoundaryRecovery, SteinerPointsKeepOffAFlatFace_S01FlatTetsUnderThePlane) {
  Case c = surface_case(TETMESH_TEST_DATA_DIR "/surfaces/S01_netgen_hinge/netgen_hinge.off", 0.1);
  const double volume = c.mesh.total_volume();
  const int32_t first_steiner = c.mesh.node_count();
  const RecoveryStats stats = recover_boundary(c.mesh, c.tris);
  EXPECT_GT(stats.steiner_points, 0);
  EXPECT_GT(stats.surface_steiner_points, 0);
  expect_recovered(c, stats, volume);
  int near = 0;
  for (int32_t v = first_steiner; v < c.mesh.node_count(); ++v)
    if (c.mesh.node_tet(v) >= 0 && std::fabs(c.mesh.node(v)[2] - 5) < 1e-6) ++near;
  EXPECT_EQ(near, 0);
}

}  // namespace
}  // namespace tetmesh::generation
