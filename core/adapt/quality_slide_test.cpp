#include "adapt/quality_slide.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "adapt/adapt.hpp"
#include "adapt/adapt_test_util.hpp"
#include "quality/quality.hpp"
#include "sizing/sizing_field.hpp"

namespace tetmesh::adapt {
namespace {

using adapt_test::area_by_tag;
using adapt_test::expect_maps_near;
using adapt_test::expect_valid;
using adapt_test::tagged_box;
using adapt_test::tets_above;
using adapt_test::volume_by_region;

int32_t node_at(const TetMesh& m, double x, double y, double z) {
  for (int32_t v = 0; v < m.node_count(); ++v) {
    const double* p = m.node(v);
    if (m.node_tet(v) >= 0 && p[0] == x && p[1] == y && p[2] == z) return v;
  }
  return -1;
}

// The 3^3 grid of unit cubes (sides tagged 1..6) with the node (3, 1, 1) of the side x = 3 put
// 0.1 from the brick's edge x = 3, y = 0: its triangles to that edge have angles near 160
// degrees and the tets across the edge are flat (the cap V05 left at max WCN 2.053).
TetMesh near_ridge_box(int32_t& moved) {
  TetMesh m = tagged_box(3, 0.0);
  moved = node_at(m, 3, 1, 1);
  m.node(moved)[1] = 0.1;
  return m;
}

TEST(QualitySlide, NodeNearARidgeSlidesInItsFacetKeepingTheSurface) {
  int32_t v = -1;
  TetMesh m = near_ridge_box(v);
  ASSERT_GE(v, 0);
  const int32_t fixed = node_at(m, 3, 2, 2);
  m.set_fixed_nodes({fixed});
  expect_valid(m);
  const double before = quality::max_tet_wcn(m);
  ASSERT_GT(before, 2.0);
  const auto volumes = volume_by_region(m);
  const auto areas = area_by_tag(m);
  const std::vector<int32_t> surface_nodes = m.live_tet_nodes();

  const QualitySlideReport r = slide_for_quality(m, tets_above(m, 2.0));
  EXPECT_GE(r.boundary_moves, 1);
  expect_valid(m);
  EXPECT_LE(quality::max_tet_wcn(m), 2.0);
  // It stayed in its plane, bit for bit; the fixed node and the corners did not move.
  EXPECT_EQ(m.node(v)[0], 3.0);
  EXPECT_GT(m.node(v)[1], 0.1);
  EXPECT_EQ(node_at(m, 3, 2, 2), fixed);
  EXPECT_GE(node_at(m, 3, 0, 0), 0);
  EXPECT_GE(node_at(m, 3, 0, 3), 0);
  // Same connectivity, the same tags with the same areas, the same volume.
  EXPECT_EQ(m.live_tet_nodes(), surface_nodes);
  expect_maps_near(areas, area_by_tag(m), 1e-13);
  expect_maps_near(volumes, volume_by_region(m), 1e-13);
}

TEST(QualitySlide, RidgeNodeSlidesAlongItsRidgeOnly) {
  TetMesh m = tagged_box(3, 0.0);
  const int32_t v = node_at(m, 3, 0, 1);
  ASSERT_GE(v, 0);
  m.node(v)[2] = 0.1;  // 0.1 from the corner (3, 0, 0), on the ridge x = 3, y = 0
  expect_valid(m);
  const double before = quality::max_tet_wcn(m);
  ASSERT_GT(before, 2.0);
  const auto volumes = volume_by_region(m);
  const auto areas = area_by_tag(m);

  const QualitySlideReport r = slide_for_quality(m, tets_above(m, 2.0));
  EXPECT_GE(r.boundary_moves, 1);
  expect_valid(m);
  EXPECT_LT(quality::max_tet_wcn(m), before);
  EXPECT_EQ(m.node(v)[0], 3.0);
  EXPECT_EQ(m.node(v)[1], 0.0);
  EXPECT_GT(m.node(v)[2], 0.1);
  EXPECT_GE(node_at(m, 3, 0, 0), 0);  // the corner stays
  expect_maps_near(areas, area_by_tag(m), 1e-13);
  expect_maps_near(volumes, volume_by_region(m), 1e-13);
}

TEST(QualitySlide, FixedNodesAndCornersNeverMove) {
  int32_t v = -1;
  TetMesh m = near_ridge_box(v);
  m.set_fixed_nodes({v});
  // Only the tets at the corner (3, 0, 0): its nodes there are the corner, ridge nodes and v.
  const std::vector<double> xyz = m.coordinates();
  const QualitySlideReport r = slide_for_quality(m, tets_above(m, 2.0));
  expect_valid(m);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(m.node(v)[k], xyz[3 * v + k]);
  const int32_t corner = node_at(m, 3, 0, 0);
  EXPECT_GE(corner, 0);
  for (int32_t u : r.moved) EXPECT_NE(u, v);
}

// The adaptation's quality stage alone (no pass): the old stage (quality collapses and
// splits, the local cycle, the final optimizer; none moves a boundary node) left the obtuse
// boundary triangles of the node near the ridge above WCN 2.
TEST(QualitySlide, AdaptQualityStageClearsAnObtuseBoundaryTriangleNearARidge) {
  for (int rounds : {0, 4}) {
    int32_t v = -1;
    TetMesh m = near_ridge_box(v);
    m.set_fixed_nodes({node_at(m, 3, 2, 2)});
    const auto volumes = volume_by_region(m);
    const auto areas = area_by_tag(m);
    AdaptOptions options;
    options.max_passes = 0;
    options.quality_rounds = rounds;
    const sizing::UniformSizing size(1.0);
    const AdaptReport r = adapt_to_size(m, size, options);
    expect_valid(m);
    EXPECT_EQ(r.inverted_after, 0);
    if (rounds == 0) {
      EXPECT_GT(r.max_wcn_after, 2.0);
      continue;
    }
    EXPECT_LE(r.max_wcn_after, 2.0);
    EXPECT_LE(quality::max_tet_wcn(m), 2.0);
    EXPECT_GE(node_at(m, 3, 2, 2), 0);  // the fixed node, bit for bit
    for (double x : {0.0, 3.0})
      for (double y : {0.0, 3.0})
        for (double z : {0.0, 3.0}) EXPECT_GE(node_at(m, x, y, z), 0);
    expect_maps_near(areas, area_by_tag(m), 1e-12);
    expect_maps_near(volumes, volume_by_region(m), 1e-12);
  }
}

}  // namespace
}  // namespace tetmesh::adapt
