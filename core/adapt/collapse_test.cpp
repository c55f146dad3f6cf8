#include "adapt/collapse.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "adapt/adapt_test_util.hpp"
#include "adapt/conformity.hpp"
#include "adapt/refine.hpp"
#include "common/status.hpp"
#include "quality/quality.hpp"

namespace tetmesh::adapt {
namespace {

using adapt_test::area_by_tag;
using adapt_test::expect_maps_near;
using adapt_test::LinearSizing;
using adapt_test::tagged_box;
using adapt_test::volume_by_region;

// A grid refined to h = 0.4, the raw material of the coarsening tests.
TetMesh fine_box(int n, bool two_regions = false) {
  TetMesh m = tagged_box(n, 0.0, two_regions);
  RefineOptions refine;
  refine.split_boundary = true;
  refine_to_size(m, sizing::UniformSizing(0.4), refine);
  return m;
}

double wcn_of(const TetMesh& m, int32_t t) {
  const int32_t* n = m.tet(t);
  return quality::wcn(m.node(n[0]), m.node(n[1]), m.node(n[2]), m.node(n[3]));
}

int64_t live_nodes(const TetMesh& m) {
  int64_t count = 0;
  for (int32_t v = 0; v < m.node_count(); ++v) count += m.node_tet(v) >= 0;
  return count;
}

// Nodes on two or more sides of the box (its edges and corners).
std::vector<int32_t> box_feature_nodes(const TetMesh& m, double n) {
  std::vector<int32_t> out;
  for (int32_t v = 0; v < m.node_count(); ++v) {
    if (m.node_tet(v) < 0) continue;
    int sides = 0;
    for (int k = 0; k < 3; ++k) sides += m.node(v)[k] == 0.0 || m.node(v)[k] == n;
    if (sides >= 2) out.push_back(v);
  }
  return out;
}

TEST(CollapsePass, CoarseningKeepsTheMeshValidAndTheSurfaceExact) {
  TetMesh m = fine_box(3);
  const auto volumes = volume_by_region(m);
  const auto areas = area_by_tag(m);
  const std::vector<int32_t> features = box_feature_nodes(m, 3.0);
  const int64_t nodes_before = live_nodes(m);
  CollapseOptions options;
  options.hausd = 1e-9;
  const sizing::UniformSizing coarse(1.2);
  int64_t collapses = 0, boundary = 0;
  for (int pass = 0; pass < 6; ++pass) {
    const CollapseReport r = collapse_pass(m, coarse, options);
    collapses += r.collapses;
    boundary += r.boundary_collapses;
    const MeshCheck c = m.check();
    ASSERT_TRUE(c.ok) << "pass " << pass << ": " << c.message;
    int64_t inverted = -1;
    max_wcn(m, &inverted);
    ASSERT_EQ(inverted, 0);
  }
  EXPECT_GT(collapses, 0);
  EXPECT_GT(boundary, 0);
  EXPECT_LT(live_nodes(m), nodes_before);
  expect_maps_near(volumes, volume_by_region(m), 1e-11);
  expect_maps_near(areas, area_by_tag(m), 1e-11);
  // Corners and box edges (ridges) stay: every feature node that is gone was on a ridge,
  // and the corners are all there.
  int corners = 0;
  for (int32_t v : features) {
    int sides = 0;
    for (int k = 0; k < 3; ++k) sides += m.node(v)[k] == 0.0 || m.node(v)[k] == 3.0;
    if (sides == 3) {
      EXPECT_GE(m.node_tet(v), 0) << "corner " << v << " was removed";
      ++corners;
    }
  }
  EXPECT_EQ(corners, 8);
  // Every boundary face is still on the side its tag names.
  std::vector<int32_t> tris, tags;
  m.boundary_faces(tris, tags);
  for (size_t i = 0; i < tags.size(); ++i) {
    const int k = (tags[i] - 1) / 2;
    const double side = tags[i] % 2 ? 0.0 : 3.0;
    for (int j = 0; j < 3; ++j) ASSERT_EQ(m.node(tris[3 * i + j])[k], side);
  }
}

TEST(CollapsePass, NoNewEdgeIsLongerThanMaxRatio) {
  TetMesh m = fine_box(2);
  const sizing::UniformSizing h(0.9);
  CollapseOptions options;
  options.hausd = 1e-9;
  const double before_max = size_conformity(m, h).max;
  collapse_pass(m, h, options);
  ASSERT_TRUE(m.check().ok);
  EXPECT_LE(size_conformity(m, h).max, std::max(before_max, options.max_ratio) + 1e-12);
}

TEST(CollapsePass, FixedNodesAndTheirTetsStay) {
  TetMesh m = fine_box(2);
  std::vector<int32_t> fixed;
  for (int32_t v = 0; v < m.node_count(); ++v)
    if (!m.node_on_boundary(v) && v % 2 == 0) fixed.push_back(v);
  m.set_fixed_nodes(fixed);
  std::vector<double> xyz;
  for (int32_t v : fixed) xyz.insert(xyz.end(), m.node(v), m.node(v) + 3);
  CollapseOptions options;
  options.hausd = 1e-9;
  for (int pass = 0; pass < 4; ++pass) collapse_pass(m, sizing::UniformSizing(1.5), options);
  ASSERT_TRUE(m.check().ok);
  std::vector<double> after;
  for (int32_t v : fixed) {
    EXPECT_GE(m.node_tet(v), 0) << "fixed node " << v << " was removed";
    after.insert(after.end(), m.node(v), m.node(v) + 3);
  }
  EXPECT_EQ(after, xyz);
}

TEST(CollapsePass, ZeroHausdorffKeepsACurvedSurfaceNode) {
  // A box whose top side has a bump: the node on it cannot collapse within hausd = 0.
  TetMesh m = fine_box(2);
  int32_t top = -1;
  for (int32_t v = 0; v < m.node_count(); ++v) {
    const double* p = m.node(v);
    if (p[2] == 2.0 && p[0] > 0.5 && p[0] < 1.5 && p[1] > 0.5 && p[1] < 1.5) top = v;
  }
  ASSERT_GE(top, 0);
  m.node(top)[2] = 2.05;  // still valid: the tets below grow
  ASSERT_TRUE(m.check().ok);
  CollapseOptions options;
  options.hausd = 0.0;
  options.ridge_angle_deg = 60.0;
  for (int pass = 0; pass < 4; ++pass) collapse_pass(m, sizing::UniformSizing(2.0), options);
  ASSERT_TRUE(m.check().ok);
  EXPECT_GE(m.node_tet(top), 0);
  EXPECT_EQ(m.node(top)[2], 2.05);
}

TEST(CollapsePass, RegionInterfaceKeepsRegionVolumes) {
  TetMesh m = fine_box(2, true);
  const auto volumes = volume_by_region(m);
  const auto areas = area_by_tag(m);
  CollapseOptions options;
  options.hausd = 1e-9;
  int64_t collapses = 0;
  for (int pass = 0; pass < 4; ++pass)
    collapses += collapse_pass(m, LinearSizing(0.8, 0.3, 1, 2.0), options).collapses;
  EXPECT_GT(collapses, 0);
  const MeshCheck c = m.check();
  ASSERT_TRUE(c.ok) << c.message;
  expect_maps_near(volumes, volume_by_region(m), 1e-11);
  expect_maps_near(areas, area_by_tag(m), 1e-11);
}

TEST(CollapsePass, RelocationMovesOnlyFreeInteriorNodesAndKeepsTheBound) {
  // A jittered grid, so that the midpoint is often the better place for the survivor.
  TetMesh m = tagged_box(3, 0.25, true);
  RefineOptions refine;
  refine.split_boundary = true;
  refine_to_size(m, sizing::UniformSizing(0.5), refine);
  std::vector<int32_t> fixed;
  for (int32_t v = 0; v < m.node_count(); ++v)
    if (!m.node_on_boundary(v) && v % 5 == 0) fixed.push_back(v);
  m.set_fixed_nodes(fixed);
  std::vector<double> before = m.coordinates();
  const auto volumes = volume_by_region(m);
  const auto areas = area_by_tag(m);
  const double wcn_before = max_wcn(m);
  CollapseOptions options;
  options.hausd = 1e-9;
  ASSERT_TRUE(options.relocate);
  int64_t relocated = 0;
  for (int pass = 0; pass < 4; ++pass) {
    const CollapseReport r = collapse_pass(m, sizing::UniformSizing(1.1), options);
    relocated += r.relocated;
    EXPECT_LE(r.relocated, r.collapses);
    const MeshCheck c = m.check();
    ASSERT_TRUE(c.ok) << "pass " << pass << ": " << c.message;
    int64_t inverted = -1;
    EXPECT_LE(max_wcn(m, &inverted), std::max(options.max_wcn, wcn_before) + 1e-12);
    ASSERT_EQ(inverted, 0);
  }
  EXPECT_GT(relocated, 0);
  // Surface, interface and fixed nodes are where they were, bit for bit.
  for (int32_t v = 0; v < m.node_count(); ++v) {
    if (m.node_tet(v) < 0 || !(m.node_on_boundary(v) || m.node_fixed(v))) continue;
    for (int k = 0; k < 3; ++k) ASSERT_EQ(m.node(v)[k], before[3 * v + k]) << "node " << v;
  }
  for (int32_t v : fixed) EXPECT_GE(m.node_tet(v), 0);
  expect_maps_near(volumes, volume_by_region(m), 1e-11);
  expect_maps_near(areas, area_by_tag(m), 1e-11);
}

TEST(CollapsePass, WithoutRelocationNoSurvivorMoves) {
  TetMesh m = fine_box(2);
  const std::vector<double> before = m.coordinates();
  CollapseOptions options;
  options.hausd = 1e-9;
  options.relocate = false;
  int64_t collapses = 0;
  for (int pass = 0; pass < 3; ++pass) {
    const CollapseReport r = collapse_pass(m, sizing::UniformSizing(1.1), options);
    EXPECT_EQ(r.relocated, 0);
    collapses += r.collapses;
  }
  EXPECT_GT(collapses, 0);
  ASSERT_TRUE(m.check().ok);
  for (int32_t v = 0; v < m.node_count(); ++v) {
    if (m.node_tet(v) < 0) continue;
    for (int k = 0; k < 3; ++k) ASSERT_EQ(m.node(v)[k], before[3 * v + k]);
  }
}

// Rounds that skip the rejections no collapse has touched since (left_settled) end with the
// same mesh and the same counts as rounds that check every left edge again.
TEST(CollapseCandidates, SettledRejectionsGiveTheSameRoundsAsFullChecks) {
  const sizing::UniformSizing h(1.2);
  CollapseOptions options;
  options.hausd = 1e-9;
  TetMesh full = fine_box(2), carried = fine_box(2);
  CollapseReport a = collapse_pass(full, h, options), b = collapse_pass(carried, h, options);
  ASSERT_EQ(b.left_settled.size(), b.left.size());
  int64_t settled = 0;
  for (int round = 0; round < 5 && !a.left.empty(); ++round) {
    for (int8_t why : b.left_settled) settled += why >= 0;
    a = collapse_candidates(full, h, options, a.left);
    b = collapse_candidates(carried, h, options, b.left, &b.left_settled);
    ASSERT_EQ(b.left_settled.size(), b.left.size());
    EXPECT_EQ(a.collapses, b.collapses);
    EXPECT_EQ(a.conflicts, b.conflicts);
    EXPECT_EQ(a.rejected, b.rejected);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(a.rejected_by[k], b.rejected_by[k]);
    ASSERT_EQ(a.left.size(), b.left.size());
    const MeshCheck c = carried.check();
    ASSERT_TRUE(c.ok) << c.message;
  }
  EXPECT_GT(settled, 0);  // the case exercises the skip
  ASSERT_EQ(full.tet_slot_count(), carried.tet_slot_count());
  for (int32_t t = 0; t < full.tet_slot_count(); ++t) {
    ASSERT_EQ(full.tet_alive(t), carried.tet_alive(t));
    if (!full.tet_alive(t)) continue;
    for (int k = 0; k < 4; ++k) ASSERT_EQ(full.tet(t)[k], carried.tet(t)[k]);
  }
  for (int32_t v = 0; v < full.node_count(); ++v)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(full.node(v)[k], carried.node(v)[k]);
  // One entry per candidate, or the call refuses.
  const std::vector<int8_t> wrong(b.left.size() + 1, -1);
  EXPECT_THROW(collapse_candidates(carried, h, options, b.left, &wrong), Error);
}

TEST(CollapseCandidates, RetryingTheLeftEdgesCollapsesMoreAndStaysValid) {
  TetMesh m = fine_box(2);
  const auto volumes = volume_by_region(m);
  CollapseOptions options;
  options.hausd = 1e-9;
  const sizing::UniformSizing h(1.2);
  CollapseReport r = collapse_pass(m, h, options);
  ASSERT_GT(r.collapses, 0);
  ASSERT_FALSE(r.left.empty());
  // The edges left were short and not collapsed (a later collapse may remove a node).
  EXPECT_LE(static_cast<int64_t>(r.left.size()), r.short_edges - r.collapses);
  int64_t more = 0;
  for (int round = 0; round < 4 && !r.left.empty(); ++round) {
    r = collapse_candidates(m, h, options, r.left);
    more += r.collapses;
    const MeshCheck c = m.check();
    ASSERT_TRUE(c.ok) << c.message;
  }
  EXPECT_GT(more, 0);
  expect_maps_near(volumes, volume_by_region(m), 1e-11);
  // No candidates: nothing happens.
  const int32_t tets = m.live_tet_count();
  EXPECT_EQ(collapse_candidates(m, h, options, {}).collapses, 0);
  EXPECT_EQ(m.live_tet_count(), tets);
}

TEST(CollapsePass, ReportsOneLiveOrLaterRemovedSurvivorPerCollapse) {
  TetMesh m = fine_box(2);
  CollapseOptions options;
  options.hausd = 1e-9;
  const CollapseReport r = collapse_pass(m, sizing::UniformSizing(1.2), options);
  ASSERT_GT(r.collapses, 0);
  ASSERT_EQ(static_cast<int64_t>(r.survivors.size()), r.collapses);
  // One pass is an independent set: no survivor is removed by a later collapse of the pass.
  for (int32_t v : r.survivors) EXPECT_GE(m.node_tet(v), 0) << "survivor " << v;
}

// The quality collapses remove a sliver made by pulling an interior node almost onto a
// neighbor, whatever the edge's length, and never make a tet worse than the one removed.
TEST(CollapseForQuality, RemovesASliverAndLowersTheMaxWcn) {
  TetMesh m = fine_box(2);
  const auto volumes = volume_by_region(m);
  const auto areas = area_by_tag(m);
  // An interior free node and a neighbor; move the node 90% of the way there while valid.
  std::vector<int32_t> star;
  bool moved = false;
  for (int32_t v = 0; v < m.node_count() && !moved; ++v) {
    if (m.node_tet(v) < 0 || m.node_on_boundary(v)) continue;
    m.tets_around_node(v, star);
    const int32_t* n = m.tet(star[0]);
    const int32_t w = n[0] == v ? n[1] : n[0];
    const std::vector<double> keep(m.node(v), m.node(v) + 3);
    for (int k = 0; k < 3; ++k) m.node(v)[k] += 0.9 * (m.node(w)[k] - m.node(v)[k]);
    int64_t inverted = 0;
    max_wcn(m, &inverted);
    moved = inverted == 0;
    if (!moved) std::copy(keep.begin(), keep.end(), m.node(v));
  }
  ASSERT_TRUE(moved);
  const double before = max_wcn(m);
  ASSERT_GT(before, 2.0);
  std::vector<int32_t> bad;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t)
    if (m.tet_alive(t) && wcn_of(m, t) > 2.0) bad.push_back(t);
  CollapseOptions options;
  options.hausd = 1e-9;
  // The edges are far from short for this size: a length collapse would take none of them.
  const sizing::UniformSizing h(0.4);
  const CollapseReport r = collapse_for_quality(m, h, options, bad);
  ASSERT_GT(r.collapses, 0);
  ASSERT_EQ(static_cast<int64_t>(r.survivors.size()), r.collapses);
  const MeshCheck c = m.check();
  ASSERT_TRUE(c.ok) << c.message;
  int64_t inverted = -1;
  EXPECT_LT(max_wcn(m, &inverted), before);
  EXPECT_EQ(inverted, 0);
  expect_maps_near(volumes, volume_by_region(m), 1e-11);
  expect_maps_near(areas, area_by_tag(m), 1e-11);
  // No tets: nothing happens.
  const int32_t tets = m.live_tet_count();
  EXPECT_EQ(collapse_for_quality(m, h, options, {}).collapses, 0);
  EXPECT_EQ(m.live_tet_count(), tets);
}

}  // namespace
}  // namespace tetmesh::adapt
