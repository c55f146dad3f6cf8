#include "adapt/refine.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "adapt/adapt_test_util.hpp"
#include "adapt/edge_split.hpp"
#include "adapt/mesh_edges.hpp"
#include "common/status.hpp"
#include "mesh/mesh_test_util.hpp"
#include "quality/quality.hpp"

namespace tetmesh::adapt {
namespace {

using adapt_test::area_by_tag;
using adapt_test::expect_maps_near;
using adapt_test::LinearSizing;
using adapt_test::tagged_box;
using adapt_test::volume_by_region;

// Max L over the edges that no tagged face holds (or over all edges).
double max_ratio(const TetMesh& m, const sizing::SizingField& h, bool unprotected_only) {
  const std::vector<MeshEdge> edges = unique_edges(m);
  const std::vector<double> ratios = edge_ratios(m, edges, h);
  std::vector<uint8_t> mark(m.tet_slot_count(), 0);
  std::vector<int32_t> marked;
  double worst = 0;
  EdgeCavity cavity;
  for (size_t i = 0; i < edges.size(); ++i) {
    gather_edge_cavity(m, edges[i].tet, edges[i].a, edges[i].b, cavity, mark, marked);
    for (int32_t t : marked) mark[t] = 0;
    marked.clear();
    if (unprotected_only && cavity.tagged) continue;
    worst = std::max(worst, ratios[i]);
  }
  return worst;
}

// Node ids with their exact coordinates.
std::vector<double> coordinates_of(const TetMesh& m, const std::vector<int32_t>& nodes) {
  std::vector<double> xyz;
  for (int32_t v : nodes) xyz.insert(xyz.end(), m.node(v), m.node(v) + 3);
  return xyz;
}

struct Snapshot {
  std::vector<int32_t> tris, tags;
  std::map<int32_t, double> volumes, areas;
  std::vector<double> fixed_xyz;
};

Snapshot snapshot(const TetMesh& m, const std::vector<int32_t>& fixed) {
  Snapshot s;
  m.boundary_faces(s.tris, s.tags);
  s.volumes = volume_by_region(m);
  s.areas = area_by_tag(m);
  s.fixed_xyz = coordinates_of(m, fixed);
  return s;
}

// Interior nodes of the grid, every third one, fixed.
std::vector<int32_t> fix_some_interior_nodes(TetMesh& m) {
  std::vector<int32_t> fixed;
  int count = 0;
  for (int32_t v = 0; v < m.node_count(); ++v)
    if (!m.node_on_boundary(v) && count++ % 3 == 0) fixed.push_back(v);
  m.set_fixed_nodes(fixed);
  return fixed;
}

void expect_invariants(const TetMesh& m, const Snapshot& before, const std::vector<int32_t>& fixed,
                       bool boundary_unchanged) {
  const MeshCheck c = m.check();
  ASSERT_TRUE(c.ok) << c.message;
  expect_maps_near(before.volumes, volume_by_region(m), 1e-11);
  expect_maps_near(before.areas, area_by_tag(m), 1e-11);
  EXPECT_EQ(coordinates_of(m, fixed), before.fixed_xyz);  // bit for bit
  for (int32_t v : fixed) EXPECT_TRUE(m.node_fixed(v));
  if (boundary_unchanged) {
    std::vector<int32_t> tris, tags;
    m.boundary_faces(tris, tags);
    EXPECT_EQ(tris, before.tris);
    EXPECT_EQ(tags, before.tags);
  }
}

TEST(RefineToSize, UniformSizeConvergesWithTheBoundaryProtected) {
  TetMesh m = tagged_box(4, 0.15);
  const std::vector<int32_t> fixed = fix_some_interior_nodes(m);
  const Snapshot before = snapshot(m, fixed);
  const sizing::UniformSizing h(1.0);
  const int32_t tets_before = m.live_tet_count();
  const RefineReport r = refine_to_size(m, h, RefineOptions{});
  expect_invariants(m, before, fixed, true);
  EXPECT_EQ(r.stop, RefineStop::kConverged) << refine_stop_name(r.stop);
  EXPECT_GT(r.splits, 0);
  EXPECT_EQ(r.boundary_splits, 0);
  EXPECT_GT(m.live_tet_count(), tets_before);
  EXPECT_LE(max_ratio(m, h, true), RefineOptions{}.max_ratio);
  EXPECT_LE(r.max_interior_ratio_after, RefineOptions{}.max_ratio);
  EXPECT_GT(r.max_ratio_before, RefineOptions{}.max_ratio);
}

TEST(RefineToSize, GradedSizeWithBoundarySplitsConvergesEverywhere) {
  TetMesh m = tagged_box(3, 0.1);
  const std::vector<int32_t> fixed = fix_some_interior_nodes(m);
  const Snapshot before = snapshot(m, fixed);
  const LinearSizing h(0.25, 0.25, 2, 3.0);  // 0.25 at z = 0 to 1.0 at z = 3
  RefineOptions options;
  options.split_boundary = true;
  const RefineReport r = refine_to_size(m, h, options);
  expect_invariants(m, before, fixed, false);
  EXPECT_EQ(r.stop, RefineStop::kConverged) << refine_stop_name(r.stop);
  EXPECT_GT(r.boundary_splits, 0);
  EXPECT_EQ(r.long_left, 0);
  EXPECT_LE(max_ratio(m, h, false), options.max_ratio);
  EXPECT_LE(r.passes, options.max_passes);
  // Every boundary node still lies on the side of each of its faces.
  std::vector<int32_t> tris, tags;
  m.boundary_faces(tris, tags);
  for (size_t i = 0; i < tags.size(); ++i) {
    const int k = (tags[i] - 1) / 2;
    const double side = tags[i] % 2 ? 0.0 : 3.0;
    for (int j = 0; j < 3; ++j) ASSERT_EQ(m.node(tris[3 * i + j])[k], side);
  }
}

TEST(RefineToSize, GradedSizeWithProtectedBoundaryRefinesTheInteriorOnly) {
  TetMesh m = tagged_box(4, 0.1);
  const std::vector<int32_t> fixed = fix_some_interior_nodes(m);
  const Snapshot before = snapshot(m, fixed);
  const LinearSizing h(1.0, 0.25, 0, 4.0);  // boundary edges (<= sqrt2) never too long
  const RefineReport r = refine_to_size(m, h, RefineOptions{});
  expect_invariants(m, before, fixed, true);
  EXPECT_EQ(r.stop, RefineStop::kConverged);
  EXPECT_LE(max_ratio(m, h, true), RefineOptions{}.max_ratio);
}

TEST(RefineToSize, TwoRegionsKeepTheirVolumesAndInterface) {
  TetMesh m = tagged_box(4, 0.0, true);
  const Snapshot before = snapshot(m, {});
  const sizing::UniformSizing h(0.6);
  RefineOptions options;
  options.split_boundary = true;
  const RefineReport r = refine_to_size(m, h, options);
  expect_invariants(m, before, {}, false);
  EXPECT_EQ(r.stop, RefineStop::kConverged);
  EXPECT_EQ(r.long_left, 0);
  EXPECT_EQ(before.volumes.size(), 2u);
}

TEST(RefineToSize, PassLimitIsReportedAndBounded) {
  TetMesh m = tagged_box(2, 0.0);
  const sizing::UniformSizing h(0.05);
  RefineOptions options;
  options.split_boundary = true;
  options.max_passes = 2;
  const RefineReport r = refine_to_size(m, h, options);
  EXPECT_EQ(r.stop, RefineStop::kPassLimit);
  EXPECT_EQ(r.passes, 2);
  EXPECT_GT(r.long_left, 0);
  EXPECT_TRUE(m.check().ok);
}

TEST(RefineToSize, AlreadyFineMeshIsUntouched) {
  TetMesh m = tagged_box(2, 0.1);
  const std::vector<int32_t> tets = m.live_tet_nodes();
  const std::vector<double> xyz = m.coordinates();
  const RefineReport r = refine_to_size(m, sizing::UniformSizing(10.0), RefineOptions{});
  EXPECT_EQ(r.stop, RefineStop::kConverged);
  EXPECT_EQ(r.splits, 0);
  EXPECT_EQ(r.passes, 0);
  EXPECT_EQ(m.live_tet_nodes(), tets);
  EXPECT_EQ(m.coordinates(), xyz);
}

// A tet (A, B, C, D) cut at P, an interior node 1e-7 above face ABC: the tet (A, B, C, P) is
// flat, like those under S00's top face that a Steiner point left.
TetMesh flat_tet_under_a_face() {
  const std::vector<double> xyz = {0, 0, 0, 4, 0, 0, 0, 4, 0, 0, 0, 4, 1, 1, 1e-7};
  const std::vector<int32_t> tets = {4, 1, 2, 3, 0, 4, 2, 3, 0, 1, 4, 3, 0, 1, 2, 4};
  TetMesh m = TetMesh::from_arrays(xyz, tets, {});
  m.set_boundary_triangles({0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2}, {1, 2, 3, 4});
  return m;
}

// Nodes off face z = 0 but within 1e-6 of it.
int nodes_a_hair_above_the_base(const TetMesh& m) {
  int count = 0;
  for (int32_t v = 0; v < m.node_count(); ++v) count += m.node(v)[2] > 0 && m.node(v)[2] < 1e-6;
  return count;
}

// S00 (netgen part1) had 171 tets with WCN above 1e6 (max 4.8e12) under its top face: a
// midpoint split of an edge from a node a hair under a face halves that node's height, and
// refinement kept splitting the flat pieces, 40 nodes down to 2e-13 under the face.
TEST(RefineToSize, SplitsNeverMakeAFlatTetFlatter_S00FlatTetsUnderTheTopFace) {
  RefineOptions options;
  options.lsoi_cycle = false;  // the splits alone
  {
    TetMesh m = flat_tet_under_a_face();
    const double before = quality::max_tet_wcn(m);
    ASSERT_GT(before, 1e6);
    const RefineReport r = refine_to_size(m, sizing::UniformSizing(1.0), options);
    const MeshCheck c = m.check();
    ASSERT_TRUE(c.ok) << c.message;
    EXPECT_GT(r.splits, 0);
    EXPECT_GT(r.flat_skipped, 0);
    EXPECT_LE(quality::max_tet_wcn(m), std::max(before, options.flat_limit));
    EXPECT_EQ(nodes_a_hair_above_the_base(m), 1);  // P only
    EXPECT_NEAR(m.total_volume(), 32.0 / 3.0, 1e-12);
  }
  {  // Without the guard, the old behaviour: ever flatter tets, new nodes under the face.
    TetMesh m = flat_tet_under_a_face();
    const double before = quality::max_tet_wcn(m);
    options.flat_limit = INFINITY;
    const RefineReport r = refine_to_size(m, sizing::UniformSizing(1.0), options);
    ASSERT_TRUE(m.check().ok);
    EXPECT_EQ(r.flat_skipped, 0);
    EXPECT_GT(quality::max_tet_wcn(m), 1.5 * before);
    EXPECT_GT(nodes_a_hair_above_the_base(m), 1);
  }
}

TEST(RefineToSize, BadOptionsAreRejected) {
  TetMesh m = tagged_box(1, 0.0);
  RefineOptions options;
  options.max_ratio = 1.0;
  EXPECT_EQ(status_of([&] { refine_to_size(m, sizing::UniformSizing(1.0), options); }),
            Status::kInvalidArgument);
  options.max_ratio = NAN;
  EXPECT_EQ(status_of([&] { refine_to_size(m, sizing::UniformSizing(1.0), options); }),
            Status::kInvalidArgument);
  options = RefineOptions{};
  options.flat_limit = NAN;
  EXPECT_NE(message_of([&] {
              refine_to_size(m, sizing::UniformSizing(1.0), options);
            }).find("flat_limit"),
            std::string::npos);
  options = RefineOptions{};
  options.max_passes = -1;
  EXPECT_NE(message_of([&] {
              refine_to_size(m, sizing::UniformSizing(1.0), options);
            }).find("max_passes"),
            std::string::npos);
}

// The no-progress stop, for S08, where the cycle's flips made as many long edges as the splits
// removed for all 20 passes. This graded box (the boundary protected) does the same: without
// the stop it runs to the pass limit with as many long edges left.
TEST(RefineToSize, NoProgressStopEndsASplitFlipPingPong_S08RefinementPingPong) {
  const LinearSizing h(0.4, 0.3, 0, 4);
  RefineOptions never;
  never.no_progress_passes = 0;
  never.stall_fraction = 0;
  TetMesh reference = tagged_box(4, 0.2, true);
  const RefineReport without_rule = refine_to_size(reference, h, never);
  ASSERT_EQ(without_rule.stop, RefineStop::kPassLimit);
  TetMesh m = tagged_box(4, 0.2, true);
  const Snapshot before = snapshot(m, {});
  RefineOptions no_progress_rule_only;
  no_progress_rule_only.stall_fraction = 0;
  const RefineReport r = refine_to_size(m, h, no_progress_rule_only);
  expect_invariants(m, before, {}, true);
  EXPECT_EQ(r.stop, RefineStop::kNoProgress) << refine_stop_name(r.stop);
  EXPECT_LT(r.passes, without_rule.passes);
  EXPECT_LT(r.splits, without_rule.splits);
  EXPECT_LE(r.long_left, without_rule.long_left);
}

// The stall stop ends the same ping-pong sooner, before a pass whose splits would again leave
// about as many long edges (S09: 4 passes instead of 15, the stage's CPU time 60 s -> 21 s).
TEST(RefineToSize, StallStopEndsThePingPongBeforeTheNoProgressRule_S09RefinementPasses) {
  const LinearSizing h(0.4, 0.3, 0, 4);
  RefineOptions no_progress_rule_only;
  no_progress_rule_only.stall_fraction = 0;
  TetMesh reference = tagged_box(4, 0.2, true);
  const RefineReport old_rule = refine_to_size(reference, h, no_progress_rule_only);
  TetMesh m = tagged_box(4, 0.2, true);
  const Snapshot before = snapshot(m, {});
  RefineOptions with_stall_stop;
  with_stall_stop.stall_fraction = 0.1;
  with_stall_stop.stall_max_split_share = HUGE_VAL;  // this box's passes are a big share
  const RefineReport r = refine_to_size(m, h, with_stall_stop);
  expect_invariants(m, before, {}, true);
  EXPECT_EQ(r.stop, RefineStop::kNoProgress) << refine_stop_name(r.stop);
  EXPECT_GE(r.passes, 2);
  EXPECT_LT(r.passes, old_rule.passes);
  EXPECT_LT(r.splits, old_rule.splits);
  // The passes it leaves out gained no more than a tenth of their splits each.
  EXPECT_LE(r.long_left, old_rule.long_left + (old_rule.splits - r.splits) / 10 + 1);
}

// By default (stall_fraction 0.1, stall_max_split_share 0.01) the stall stop leaves passes that
// split a large share of the mesh alone: this small box, as S01, refines exactly as with the
// no-progress rule only.
TEST(RefineToSize, StallStopLeavesSmallPassesAlone_S01MedianWithTheFullRefinement) {
  const LinearSizing h(0.4, 0.3, 0, 4);
  RefineOptions no_progress_rule_only;
  no_progress_rule_only.stall_fraction = 0;
  TetMesh reference = tagged_box(4, 0.2, true);
  const RefineReport old_rule = refine_to_size(reference, h, no_progress_rule_only);
  TetMesh m = tagged_box(4, 0.2, true);
  const Snapshot before = snapshot(m, {});
  const RefineOptions defaults;
  ASSERT_GT(defaults.stall_fraction, 0);
  const RefineReport r = refine_to_size(m, h, defaults);
  expect_invariants(m, before, {}, true);
  EXPECT_EQ(r.passes, old_rule.passes);
  EXPECT_EQ(r.splits, old_rule.splits);
  EXPECT_EQ(m.live_tet_nodes(), reference.live_tet_nodes());
}

// ... and it must not end a large refinement whose long-edge count grows for a while as the
// longest edges are halved.
TEST(RefineToSize, GrowingLongEdgeCountIsNotMistakenForNoProgress) {
  const sizing::UniformSizing h(0.3);
  RefineOptions never;
  never.split_boundary = true;
  never.no_progress_passes = 0;
  never.stall_fraction = 0;
  TetMesh reference = tagged_box(2, 0.0);
  const RefineReport without_rule = refine_to_size(reference, h, never);
  ASSERT_EQ(without_rule.stop, RefineStop::kConverged);
  RefineOptions options = never;
  options.no_progress_passes = RefineOptions{}.no_progress_passes;
  options.stall_fraction = 0.1;
  options.stall_max_split_share = HUGE_VAL;
  TetMesh m = tagged_box(2, 0.0);
  const Snapshot before = snapshot(m, {});
  const RefineReport r = refine_to_size(m, h, options);
  expect_invariants(m, before, {}, false);
  EXPECT_EQ(r.stop, RefineStop::kConverged) << refine_stop_name(r.stop);
  EXPECT_EQ(r.passes, without_rule.passes);
  EXPECT_EQ(m.live_tet_nodes(), reference.live_tet_nodes());
  EXPECT_EQ(r.long_left, 0);
}

// The final counts come from the long edges kept across passes when one of them is
// unprotected (no second measuring of the whole mesh): they must be those of a full recount
// of the refined mesh, for a run that stops with unprotected long edges left and for one
// that leaves only protected ones.
TEST(RefineToSize, FinalCountsFromTheKeptLongEdgesMatchAFullRecount) {
  const auto expect_recount = [](const TetMesh& m, const sizing::SizingField& h,
                                 const RefineOptions& options, const RefineReport& r) {
    const std::vector<MeshEdge> edges = unique_edges(m);
    const std::vector<double> ratios = edge_ratios(m, edges, h);
    std::vector<uint8_t> mark(m.tet_slot_count(), 0);
    std::vector<int32_t> marked;
    EdgeCavity cavity;
    int64_t long_left = 0, protected_left = 0;
    double max_all = 0, max_interior = 0;
    for (size_t i = 0; i < edges.size(); ++i) {
      gather_edge_cavity(m, edges[i].tet, edges[i].a, edges[i].b, cavity, mark, marked);
      for (int32_t t : marked) mark[t] = 0;
      marked.clear();
      const bool is_protected = (cavity.tagged && !options.split_boundary) || cavity.pinched;
      max_all = std::max(max_all, ratios[i]);
      if (!is_protected) max_interior = std::max(max_interior, ratios[i]);
      if (ratios[i] > options.max_ratio) {
        ++long_left;
        protected_left += is_protected;
      }
    }
    EXPECT_EQ(r.long_left, long_left);
    EXPECT_EQ(r.protected_left, protected_left);
    EXPECT_EQ(r.max_ratio_after, max_all);
    EXPECT_EQ(r.max_interior_ratio_after, max_interior);
  };
  const LinearSizing h(0.4, 0.3, 0, 4);
  RefineOptions two_passes;
  two_passes.max_passes = 2;
  TetMesh stopped = tagged_box(4, 0.2, true);
  const RefineReport r_stopped = refine_to_size(stopped, h, two_passes);
  ASSERT_GT(r_stopped.long_left, r_stopped.protected_left);  // unprotected long edges left
  expect_recount(stopped, h, two_passes, r_stopped);
  TetMesh full = tagged_box(4, 0.2, true);
  const RefineReport r_full = refine_to_size(full, h, RefineOptions{});
  expect_recount(full, h, RefineOptions{}, r_full);
  TetMesh uniform = tagged_box(2, 0.0);
  const sizing::UniformSizing fine(0.3);
  const RefineReport r_uniform = refine_to_size(uniform, fine, RefineOptions{});
  expect_recount(uniform, fine, RefineOptions{}, r_uniform);
}

}  // namespace
}  // namespace tetmesh::adapt
