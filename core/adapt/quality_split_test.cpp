#include "adapt/quality_split.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "adapt/adapt_test_util.hpp"
#include "geometry/predicates.hpp"
#include "quality/quality.hpp"

namespace tetmesh::adapt {
namespace {

using adapt_test::area_by_tag;
using adapt_test::expect_maps_near;
using adapt_test::expect_valid;
using adapt_test::tets_above;
using adapt_test::volume_by_region;

double max_wcn_of(const TetMesh& m) {
  double worst = 0;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t)
    if (m.tet_alive(t)) worst = std::max(worst, quality::tet_wcn(m, t));
  return worst;
}

// The tet (p, q, r, s) cut into four around an inner node c: its faces are the surface, each
// with its own tag, so the edge (p, q) is a ridge between the planes z = 0 and y = 0. The
// triangle (p, q, r) on z = 0 has an angle of 153 degrees at r: no position of c, and no flip,
// gives the tet on it a WCN near 2 (the flat-cap tets V04 left at 2.056).
TetMesh ridge_cap_mesh() {
  const std::vector<double> xyz = {0,   0,    0,     // p
                                   1,   0,    0,     // q
                                   0.5, 0.12, 0,     // r
                                   0.5, 0,    -0.5,  // s
                                   0.5, 0.03, -0.12};
  const int32_t faces[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  std::vector<int32_t> tets, tris, tags;
  for (int f = 0; f < 4; ++f) {
    int32_t t[4] = {faces[f][0], faces[f][1], faces[f][2], 4};
    if (geometry::orient3d(&xyz[3 * t[0]], &xyz[3 * t[1]], &xyz[3 * t[2]], &xyz[3 * t[3]]) < 0)
      std::swap(t[0], t[1]);
    tets.insert(tets.end(), t, t + 4);
    tris.insert(tris.end(), faces[f], faces[f] + 3);
    tags.push_back(f + 1);
  }
  TetMesh m = TetMesh::from_arrays(xyz, tets, std::vector<int32_t>(4, 3));
  m.set_boundary_triangles(tris, tags);
  return m;
}

TEST(QualitySplit, ObtuseRidgeTriangleIsCutOnItsLongEdgeKeepingTheSurface) {
  TetMesh m = ridge_cap_mesh();
  m.set_fixed_nodes({0, 1});  // the long edge's ends: a cut must not move them
  ASSERT_TRUE(m.check().ok) << m.check().message;
  const double before = max_wcn_of(m);
  ASSERT_GT(before, 2.0);
  const auto volumes = volume_by_region(m);
  const auto areas = area_by_tag(m);
  const std::vector<double> fixed_before(m.coordinates().begin(), m.coordinates().begin() + 6);

  const QualitySplitReport r = split_for_quality(m, tets_above(m, 2.0));
  EXPECT_EQ(r.splits, 1);
  ASSERT_EQ(r.new_nodes.size(), 1u);
  expect_valid(m);
  EXPECT_LT(max_wcn_of(m), before - 1e-3);
  // The cut point is on the ridge (p, q) itself (so within any hausd of the old surface), on
  // the surface, and the fixed nodes did not move by a bit.
  const double* x = m.node(r.new_nodes[0]);
  EXPECT_EQ(x[1], 0.0);
  EXPECT_EQ(x[2], 0.0);
  EXPECT_GT(x[0], 0.0);
  EXPECT_LT(x[0], 1.0);
  EXPECT_TRUE(m.node_on_boundary(r.new_nodes[0]));
  EXPECT_TRUE(std::equal(fixed_before.begin(), fixed_before.end(), m.coordinates().begin()));
  EXPECT_TRUE(m.node_fixed(0) && m.node_fixed(1));
  // Same tags with the same areas, same region volume.
  expect_maps_near(areas, area_by_tag(m), 1e-14);
  expect_maps_near(volumes, volume_by_region(m), 1e-14);
  EXPECT_EQ(m.live_tet_count(), 6);
}

TEST(QualitySplit, LeavesTetsWithoutAnObtuseBoundaryTriangle) {
  TetMesh m = ridge_cap_mesh();
  // Every tet but the one on (p, q, r): their boundary triangles have no angle above 100.
  std::vector<int32_t> others;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) {
    const int32_t* n = m.tet(t);
    if (!(std::count(n, n + 4, 0) && std::count(n, n + 4, 1) && std::count(n, n + 4, 2)))
      others.push_back(t);
  }
  ASSERT_EQ(others.size(), 3u);
  const std::vector<int32_t> nodes = m.live_tet_nodes();
  const QualitySplitReport r = split_for_quality(m, others);
  EXPECT_EQ(r.splits, 0);
  EXPECT_EQ(m.live_tet_nodes(), nodes);
}

}  // namespace
}  // namespace tetmesh::adapt
