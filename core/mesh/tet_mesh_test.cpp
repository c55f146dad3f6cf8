#include "mesh/tet_mesh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

#include "common/geometry.hpp"
#include "common/status.hpp"
#include "mesh/mesh_builders.hpp"
#include "mesh/mesh_test_util.hpp"

namespace tetmesh {
namespace {

TetMesh box(int n, double jitter = 0.0) {
  MeshArrays a = structured_box_mesh(n, n, n, jitter, 7);
  return TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
}

TEST(TetMesh, StructuredBoxIsValidWithSymmetricAdjacency) {
  TetMesh m = box(3, 0.2);
  MeshCheck c = m.check();
  EXPECT_TRUE(c.ok) << c.message;
  EXPECT_EQ(m.live_tet_count(), 6 * 27);
  EXPECT_NEAR(m.total_volume(), 27.0, 1e-12);
  std::vector<int32_t> tris, tags;
  m.boundary_faces(tris, tags);
  EXPECT_EQ(tris.size() / 3, 6u * 9u * 2u);
  int boundary_nodes = 0;
  for (int32_t v = 0; v < m.node_count(); ++v) boundary_nodes += m.node_on_boundary(v);
  EXPECT_EQ(boundary_nodes, 64 - 8);
}

TEST(TetMesh, EdgeRingOfInteriorEdgeIsClosedAndPositivelyOriented) {
  TetMesh m = box(2);
  // The center node (1,1,1) has id 13; edge to (1,1,2)? use its incident tets.
  std::vector<int32_t> star;
  m.tets_around_node(13, star);
  EXPECT_FALSE(star.empty());
  int closed = 0;
  for (int32_t t : star) {
    for (int i = 0; i < 4; ++i) {
      const int32_t b = m.tet(t)[i];
      if (b == 13) continue;
      EdgeRing r;
      m.edge_ring(t, 13, b, r);
      if (!r.closed) continue;
      ++closed;
      ASSERT_EQ(r.ring.size(), r.tets.size());
      for (size_t k = 0; k < r.ring.size(); ++k) {
        const double* pa = m.node(13);
        const double* pb = m.node(b);
        const double* pc = m.node(r.ring[k]);
        const double* pd = m.node(r.ring[(k + 1) % r.ring.size()]);
        const double u[3] = {pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
        const double v[3] = {pc[0] - pa[0], pc[1] - pa[1], pc[2] - pa[2]};
        const double w[3] = {pd[0] - pa[0], pd[1] - pa[1], pd[2] - pa[2]};
        const double det = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
                           u[2] * (v[0] * w[1] - v[1] * w[0]);
        EXPECT_GT(det, 0);
      }
    }
  }
  EXPECT_GT(closed, 0);  // the center node's edges are all interior
}

TEST(TetMesh, EdgeRingOfBoundaryEdgeIsOpenAndEndsOnBoundaryFaces) {
  TetMesh m = box(2);
  // Node 0 is the corner (0,0,0): its edges along the cube faces are on the boundary, the
  // cube diagonal to (1,1,1) is not.
  std::vector<int32_t> star;
  m.tets_around_node(0, star);
  int open = 0;
  for (int32_t t : star)
    for (int i = 0; i < 4; ++i) {
      const int32_t b = m.tet(t)[i];
      if (b == 0) continue;
      EdgeRing r;
      m.edge_ring(t, 0, b, r);
      const double* p = m.node(b);
      EXPECT_EQ(r.closed, p[0] == 1 && p[1] == 1 && p[2] == 1);
      if (r.closed) continue;
      ++open;
      EXPECT_EQ(r.ring.size(), r.tets.size() + 1);
      EXPECT_TRUE(m.face_is_boundary(r.first_face >> 2, r.first_face & 3));
      EXPECT_TRUE(m.face_is_boundary(r.last_face >> 2, r.last_face & 3));
    }
  EXPECT_GT(open, 0);
}

// edge_ring takes each next ring node as the node of the next tet opposite the crossed face
// (from the neighbour code) instead of searching the tet for it: the k-th tet of every ring
// must hold a, b and the ring nodes k and k + 1, closed or open, from any start tet.
TEST(TetMesh, EdgeRingTetsHoldTheEdgeAndTheirTwoRingNodes) {
  TetMesh m = box(3, 0.2);
  auto holds = [&m](int32_t t, int32_t v) {
    const int32_t* n = m.tet(t);
    return std::find(n, n + 4, v) != n + 4;
  };
  int closed = 0, open = 0;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const int32_t a = m.tet(t)[i], b = m.tet(t)[j];
        EdgeRing r;
        m.edge_ring(t, a, b, r);
        const size_t count = r.tets.size();
        ASSERT_EQ(r.ring.size(), r.closed ? count : count + 1);
        (r.closed ? closed : open) += 1;
        EXPECT_NE(std::find(r.tets.begin(), r.tets.end(), t), r.tets.end());
        for (size_t k = 0; k < count; ++k) {
          const int32_t u = r.tets[k];
          EXPECT_TRUE(holds(u, a) && holds(u, b));
          EXPECT_TRUE(holds(u, r.ring[k]));
          EXPECT_TRUE(holds(u, r.ring[(k + 1) % r.ring.size()]));
        }
        std::vector<int32_t> nodes = r.ring;
        std::sort(nodes.begin(), nodes.end());
        EXPECT_EQ(std::adjacent_find(nodes.begin(), nodes.end()), nodes.end());
      }
  EXPECT_GT(closed, 0);
  EXPECT_GT(open, 0);
}

TEST(TetMesh, ReplaceTetsDoesTwoThreeFlipAndReusesSlots) {
  // Two tets sharing face (0,1,2), apexes 3 (below) and 4 (above).
  std::vector<double> xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.3, 0.3, -1, 0.3, 0.3, 1};
  std::vector<int32_t> tets = {0, 2, 1, 3, 0, 1, 2, 4};
  TetMesh m = TetMesh::from_arrays(xyz, tets, {});
  ASSERT_TRUE(m.check().ok) << m.check().message;
  const int32_t old_tets[2] = {0, 1};
  // New tets around edge 3-4, one per edge of the shared face, positively oriented.
  const int32_t new_nodes[12] = {0, 1, 3, 4, 1, 2, 3, 4, 2, 0, 3, 4};
  std::vector<int32_t> slots;
  m.replace_tets(old_tets, 2, new_nodes, 3, 0, kInteriorFace, slots);
  MeshCheck c = m.check();
  EXPECT_TRUE(c.ok) << c.message;
  EXPECT_EQ(m.live_tet_count(), 3);
  EXPECT_EQ(m.tet_slot_count(), 3);  // two slots reused, one added
  m.compact();
  EXPECT_TRUE(m.check().ok);
}

TEST(TetMesh, CompactKeepsAdjacencyAndVolume) {
  TetMesh m = box(2, 0.1);
  const double v0 = m.total_volume();
  EdgeRing r;
  // Remove nothing but re-insert a tet through replace_tets to create a free slot pattern.
  const int32_t old_tet[1] = {5};
  std::vector<int32_t> nodes(m.tet(5), m.tet(5) + 4), slots;
  m.replace_tets(old_tet, 1, nodes.data(), 1, m.region(5), kInteriorFace, slots);
  m.compact();
  EXPECT_TRUE(m.check().ok) << m.check().message;
  EXPECT_NEAR(m.total_volume(), v0, 1e-12);
}

TEST(TetMesh, AddNodesAppendsIsolatedNodesAndKeepsTheMesh) {
  TetMesh m = box(2, 0.1);
  const int32_t n0 = m.node_count(), t0 = m.live_tet_count();
  const double p[6] = {0.25, 0.25, 0.25, 2.0, 2.0, 2.0};
  EXPECT_EQ(m.add_nodes(p, 2), n0);
  EXPECT_EQ(m.node_count(), n0 + 2);
  EXPECT_EQ(m.live_tet_count(), t0);
  for (int32_t v = n0; v < n0 + 2; ++v) {
    EXPECT_EQ(m.node_tet(v), -1);
    EXPECT_FALSE(m.node_fixed(v));
    EXPECT_FALSE(m.node_on_boundary(v));
  }
  EXPECT_EQ(m.node(n0 + 1)[2], 2.0);
  EXPECT_TRUE(m.check().ok) << m.check().message;
  const double bad[3] = {0.0, NAN, 0.0};
  EXPECT_THROW(m.add_nodes(bad, 1), Error);
  EXPECT_EQ(m.node_count(), n0 + 2);  // unchanged by the failed call
}

TEST(TetMesh, RenumberNodesAndBackIsIdentityAndSpatialOrdersKeepValidity) {
  TetMesh m = box(4, 0.2);
  m.set_fixed_nodes({30, 31});
  const std::vector<double> xyz = m.coordinates();
  const std::vector<int32_t> tets = m.live_tet_nodes();
  const std::vector<int32_t> order = m.spatial_node_order();
  std::vector<int32_t> seen(order.size(), 0);
  for (int32_t w : order) ++seen[w];
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1),
            static_cast<long>(order.size()));  // a permutation
  m.renumber_nodes(order);
  m.compact_spatially();
  EXPECT_TRUE(m.check().ok) << m.check().message;
  EXPECT_TRUE(m.node_fixed(order[30]));
  std::vector<int32_t> back(order.size());
  for (size_t v = 0; v < order.size(); ++v) back[order[v]] = static_cast<int32_t>(v);
  m.renumber_nodes(back);
  m.compact();
  EXPECT_TRUE(m.check().ok) << m.check().message;
  EXPECT_EQ(m.coordinates(), xyz);
  EXPECT_TRUE(m.node_fixed(30) && m.node_fixed(31) && !m.node_fixed(32));
  // Same tets, possibly in another slot order.
  std::vector<std::array<int32_t, 4>> a, b;
  for (size_t i = 0; i < tets.size(); i += 4)
    a.push_back({tets[i], tets[i + 1], tets[i + 2], tets[i + 3]});
  const std::vector<int32_t> after = m.live_tet_nodes();
  for (size_t i = 0; i < after.size(); i += 4)
    b.push_back({after[i], after[i + 1], after[i + 2], after[i + 3]});
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a, b);
}

// Found by fuzz_ugrid_b8: a tet with subnormal coordinates (extent 3.6e-304) made the Morton
// key's 2^21 / extent overflow to inf, and 0 * inf = NaN reached an integer cast (UB; UBSan
// aborts). The spatial order must be scale-free: the same at every power-of-two scale.
TEST(TetMesh, SpatialNodeOrderIsTheSameForSubnormalAndHugeCoordinates) {
  const MeshArrays a = structured_box_mesh(4, 4, 4, 0.0, 7);  // dyadic coordinates: exact
  const std::vector<int32_t> reference =
      TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs).spatial_node_order();
  std::vector<int32_t> identity(reference.size());
  for (size_t v = 0; v < identity.size(); ++v) identity[v] = static_cast<int32_t>(v);
  ASSERT_NE(reference, identity);  // else the comparison below would prove nothing
  for (const int exponent : {-1060, -1000, 1000}) {
    std::vector<double> xyz = a.xyz;
    for (double& x : xyz) x = std::ldexp(x, exponent);
    TetMesh m = TetMesh::from_arrays(xyz, a.tets, a.tet_refs);
    EXPECT_EQ(m.spatial_node_order(), reference) << "scale 2^" << exponent;
    m.compact_spatially();
    EXPECT_TRUE(m.check().ok) << "scale 2^" << exponent << ": " << m.check().message;
  }
}

TEST(TetMesh, FlagsNodesWhereTwoPartsTouch) {
  // Two tets sharing only the edge (0, 1): both ends are non-manifold, the others are not.
  std::vector<double> xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1};
  std::vector<int32_t> tets = {0, 1, 2, 3, 0, 1, 4, 5};
  TetMesh m = TetMesh::from_arrays(xyz, tets, {});
  ASSERT_TRUE(m.check().ok) << m.check().message;
  EXPECT_TRUE(m.node_nonmanifold(0));
  EXPECT_TRUE(m.node_nonmanifold(1));
  EXPECT_FALSE(m.node_nonmanifold(2));
  EXPECT_TRUE(m.node_on_boundary(0));
  TetMesh box_mesh = box(2);
  for (int32_t v = 0; v < box_mesh.node_count(); ++v) EXPECT_FALSE(box_mesh.node_nonmanifold(v));
}

TEST(TetMesh, RejectsBadInputNamingTheElement) {
  MeshArrays a = structured_box_mesh(1, 1, 1);
  {
    MeshArrays b = a;
    std::swap(b.tets[4 + 2], b.tets[4 + 3]);  // invert tet 1
    EXPECT_EQ(status_of([&] { TetMesh::from_arrays(b.xyz, b.tets, b.tet_refs); }),
              Status::kInvalidMesh);
    EXPECT_NE(message_of([&] { TetMesh::from_arrays(b.xyz, b.tets, b.tet_refs); }).find("tet 1"),
              std::string::npos);
  }
  {
    MeshArrays b = a;
    b.tets[9] = 99;
    EXPECT_NE(message_of([&] {
                TetMesh::from_arrays(b.xyz, b.tets, b.tet_refs);
              }).find("tet 2 node 1 = 99"),
              std::string::npos);
  }
  {
    MeshArrays b = a;
    b.tets[1] = b.tets[0];
    EXPECT_NE(
        message_of([&] { TetMesh::from_arrays(b.xyz, b.tets, b.tet_refs); }).find("repeats node"),
        std::string::npos);
  }
  {
    MeshArrays b = a;
    b.xyz[7] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_NE(message_of([&] { TetMesh::from_arrays(b.xyz, b.tets, b.tet_refs); }).find("node 2"),
              std::string::npos);
  }
  EXPECT_EQ(status_of([&] { TetMesh::from_arrays({}, {}, {}); }), Status::kInvalidMesh);
  {
    // Three tets on the face (0,1,2).
    std::vector<double> xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.2, 0.2, 1, 0.2, 0.2, -1, 0.3, 0.3, 2};
    std::vector<int32_t> tets = {0, 1, 2, 3, 0, 2, 1, 4, 0, 1, 2, 5};
    EXPECT_NE(
        message_of([&] { TetMesh::from_arrays(xyz, tets, {}); }).find("shared by more than two"),
        std::string::npos);
  }
  {
    MeshArrays b = a;
    b.tet_refs.pop_back();
    EXPECT_EQ(status_of([&] { TetMesh::from_arrays(b.xyz, b.tets, b.tet_refs); }),
              Status::kInvalidArgument);
  }
}

TEST(TetMesh, SetBoundaryAndFixedNodesHaveStrongGuarantee) {
  TetMesh m = box(2);
  std::vector<int32_t> tris_before, tags_before;
  m.boundary_faces(tris_before, tags_before);
  // A declared face that does not exist: the mesh must stay as it was.
  std::vector<int32_t> bad = {tris_before[0], tris_before[1], tris_before[2], 0, 13, 26};
  EXPECT_EQ(status_of([&] { m.set_boundary_triangles(bad, {5, 6}); }), Status::kInvalidArgument);
  std::vector<int32_t> tris_after, tags_after;
  m.boundary_faces(tris_after, tags_after);
  EXPECT_EQ(tris_after, tris_before);
  EXPECT_EQ(tags_after, tags_before);
  // A valid interior triangle becomes a constrained face, its nodes boundary nodes.
  std::vector<int32_t> star;
  m.tets_around_node(13, star);
  const int32_t t = star[0];
  const int f = m.tet(t)[0] == 13 ? 1 : 0;
  std::vector<int32_t> tri = {m.tet(t)[kLocalFaceNodes[f][0]], m.tet(t)[kLocalFaceNodes[f][1]],
                              m.tet(t)[kLocalFaceNodes[f][2]]};
  m.set_boundary_triangles(tri, {42});
  EXPECT_EQ(m.face_tag(t, f), 42);
  EXPECT_TRUE(m.node_on_boundary(13));
  EXPECT_TRUE(m.check().ok) << m.check().message;
  EXPECT_EQ(status_of([&] { m.set_fixed_nodes({1, 2, 27}); }), Status::kInvalidArgument);
  EXPECT_FALSE(m.node_fixed(1));
  m.set_fixed_nodes({1, 2});
  EXPECT_TRUE(m.node_fixed(1));
  EXPECT_FALSE(m.node_movable(13));
}

TEST(TetMesh, RegionInterfacesAreBoundary) {
  MeshArrays a = structured_box_mesh(2, 1, 1);
  for (size_t t = 0; t < a.tet_refs.size(); ++t) a.tet_refs[t] = t < 6 ? 1 : 2;
  TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
  std::vector<int32_t> tris, tags;
  m.boundary_faces(tris, tags);
  EXPECT_EQ(tris.size() / 3, 2u * (2 + 2 + 1) * 2 - 0u + 2u);  // hull 20 + interface 2
  EXPECT_TRUE(m.check().ok);
}

// One node (0, at a corner of the unit cube) in 6 k^2 tets: the fan over the three far faces,
// each split into k x k squares of two triangles. Its hull has 6 k triangles through node 0.
MeshArrays corner_fan(int k, std::vector<int32_t>& hull) {
  MeshArrays a;
  a.xyz = {0, 0, 0};
  auto add = [&](double x, double y, double z) {
    a.xyz.insert(a.xyz.end(), {x, y, z});
    return static_cast<int32_t>(a.xyz.size() / 3 - 1);
  };
  // Node ids per far face on its own (k + 1)^2 grid; shared cube edges get duplicate
  // positions otherwise, so look nodes up by position.
  std::map<std::array<int, 3>, int32_t> ids;
  auto node = [&](int i, int j, int l) {
    const std::array<int, 3> key = {i, j, l};
    auto it = ids.find(key);
    if (it != ids.end()) return it->second;
    const int32_t id = add(i / double(k), j / double(k), l / double(k));
    ids.emplace(key, id);
    return id;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int u = 0; u < k; ++u)
      for (int w = 0; w < k; ++w) {
        auto p = [&](int du, int dw) {
          std::array<int, 3> c;
          c[axis] = k;
          c[(axis + 1) % 3] = u + du;
          c[(axis + 2) % 3] = w + dw;
          return node(c[0], c[1], c[2]);
        };
        const int32_t q[4] = {p(0, 0), p(1, 0), p(1, 1), p(0, 1)};
        for (const auto& tri :
             {std::array<int32_t, 3>{q[0], q[1], q[2]}, std::array<int32_t, 3>{q[0], q[2], q[3]}}) {
          std::array<int32_t, 4> t = {0, tri[0], tri[1], tri[2]};
          if (orient3d(&a.xyz[3 * t[0]], &a.xyz[3 * t[1]], &a.xyz[3 * t[2]], &a.xyz[3 * t[3]]) < 0)
            std::swap(t[2], t[3]);
          a.tets.insert(a.tets.end(), t.begin(), t.end());
          hull.insert(hull.end(), tri.begin(), tri.end());
        }
      }
  // Hull triangles through node 0: the segments of the far faces' edges in the planes
  // x = 0, y = 0 and z = 0.
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 1; side <= 2; ++side)
      for (int u = 0; u < k; ++u) {
        std::array<int, 3> c0{}, c1{};
        c0[axis] = c1[axis] = k;
        c0[(axis + side) % 3] = u;
        c1[(axis + side) % 3] = u + 1;
        hull.insert(hull.end(), {0, node(c0[0], c0[1], c0[2]), node(c1[0], c1[1], c1[2])});
      }
  a.tet_refs.assign(a.tets.size() / 4, 0);
  return a;
}

TEST(TetMeshValence, NodeInTwoThousandTetsBuildsWithItsHull) {
  // Regression: reading was cubic in one node's valence (1,900 tets: 10 s). Nothing here is
  // timed; the mesh must build with the right adjacency and find every hull triangle.
  std::vector<int32_t> hull;
  const int k = 18;
  MeshArrays a = corner_fan(k, hull);
  ASSERT_EQ(a.tets.size() / 4, 6u * k * k);  // 1944 tets, all around node 0
  TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
  std::vector<int32_t> tags(hull.size() / 3);
  for (size_t i = 0; i < tags.size(); ++i) tags[i] = static_cast<int32_t>(i % 7);
  m.set_boundary_triangles(hull, tags);
  EXPECT_TRUE(m.check().ok) << m.check().message;
  std::vector<int32_t> star;
  m.tets_around_node(0, star);
  EXPECT_EQ(star.size(), 6u * k * k);
  std::vector<int32_t> tris, got_tags;
  m.boundary_faces(tris, got_tags);
  EXPECT_EQ(tris.size() / 3, 6u * k * k + 6u * k);  // exactly the hull, all found
  EXPECT_NEAR(m.total_volume(), 1.0, 1e-12);
}

// S07's cube corners saw thousands of sphere nodes during recovery; recovery walks such
// stars with caller scratch. Both walks (the plain linear search and the scratch one) must
// give the same set on a large star, with no repeats, and the scratch left clear.
TEST(TetMeshValence, LargeStarWithoutScratchMatchesTheScratchWalk_S07CubeCornerStars) {
  std::vector<int32_t> hull;
  const int k = 12;
  MeshArrays a = corner_fan(k, hull);
  const TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
  std::vector<uint8_t> visited(m.tet_slot_count(), 0);
  for (int round = 0; round < 2; ++round)
    for (int32_t v : {0, 1, m.node_count() - 1}) {
      std::vector<int32_t> star, expected;
      m.tets_around_node(v, star);
      m.tets_around_node(v, expected, visited);
      std::sort(star.begin(), star.end());
      std::sort(expected.begin(), expected.end());
      EXPECT_EQ(star, expected) << "node " << v;
      EXPECT_TRUE(std::adjacent_find(star.begin(), star.end()) == star.end());
    }
  std::vector<int32_t> star;
  m.tets_around_node(0, star);
  EXPECT_EQ(star.size(), 6u * k * k);
}

TEST(TetMeshBoundary, TrianglesBehindAPinchedNodeAreFound) {
  // Two tets touching only at node 0: a star walk from node 0 sees one of them. Every hull
  // triangle of both must be found (what the writer writes, the reader reads back).
  const std::vector<double> xyz = {0, 0,  0, 1, 0, 0,  0, 1, 0, 0, 0,
                                   1, -1, 0, 0, 0, -1, 0, 0, 0, -1};
  std::vector<int32_t> tets = {0, 1, 2, 3, 0, 4, 6, 5};
  if (orient3d(&xyz[0], &xyz[12], &xyz[18], &xyz[15]) < 0) std::swap(tets[6], tets[7]);
  TetMesh m = TetMesh::from_arrays(xyz, tets, {});
  ASSERT_TRUE(m.node_nonmanifold(0));
  std::vector<int32_t> tris, tags;
  m.boundary_faces(tris, tags);
  ASSERT_EQ(tris.size(), 8u * 3);
  for (size_t i = 0; i < tags.size(); ++i) tags[i] = static_cast<int32_t>(10 + i);
  m.set_boundary_triangles(tris, tags);
  std::vector<int32_t> tris2, tags2;
  m.boundary_faces(tris2, tags2);
  EXPECT_EQ(tris2, tris);
  EXPECT_EQ(tags2, tags);
}

// compact_by_origin's order: kept tets by origin (ties by slot), then the new tets (origin -1)
// in slot order. Origins set through a snapshot: distinct ones (the linear-time table) and
// repeated ones (the sort).
void expect_compact_by_origin_order(const std::vector<int32_t>& origins) {
  TetMesh m = box(2, 0.1);
  const TetMesh original = m;
  TetMeshSnapshot s = m.snapshot();
  s.tet_origin = origins;
  m.restore(std::move(s));
  std::vector<int32_t> expected;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t)
    if (origins[t] >= 0) expected.push_back(t);
  std::stable_sort(expected.begin(), expected.end(),
                   [&](int32_t a, int32_t b) { return origins[a] < origins[b]; });
  for (int32_t t = 0; t < m.tet_slot_count(); ++t)
    if (origins[t] < 0) expected.push_back(t);
  m.compact_by_origin();
  ASSERT_EQ(m.tet_slot_count(), static_cast<int32_t>(expected.size()));
  for (size_t i = 0; i < expected.size(); ++i) {
    const int32_t u = static_cast<int32_t>(i);
    EXPECT_EQ(m.tet_origin(u), origins[expected[i]]);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(m.tet(u)[k], original.tet(expected[i])[k]);
  }
  const MeshCheck c = m.check();
  EXPECT_TRUE(c.ok) << c.message;
}

TEST(TetMeshReorder, CompactByOriginSortsDistinctOriginsAndPutsNewTetsLast) {
  const int32_t n = box(2).tet_slot_count();
  std::vector<int32_t> origins(n);
  for (int32_t t = 0; t < n; ++t) origins[t] = t % 5 == 0 ? -1 : 3 * (n - t);
  expect_compact_by_origin_order(origins);
}

TEST(TetMeshReorder, CompactByOriginKeepsSlotOrderAmongRepeatedOrigins) {
  const int32_t n = box(2).tet_slot_count();
  std::vector<int32_t> origins(n);
  for (int32_t t = 0; t < n; ++t) origins[t] = t % 7 == 0 ? -1 : (n - t) / 3;
  expect_compact_by_origin_order(origins);
}

}  // namespace
}  // namespace tetmesh
