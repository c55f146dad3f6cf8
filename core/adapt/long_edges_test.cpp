#include "adapt/long_edges.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "adapt/adapt_test_util.hpp"
#include "adapt/local_cycle.hpp"
#include "adapt/mesh_edges.hpp"
#include "adapt/refine.hpp"
#include "quality/quality.hpp"

namespace tetmesh::adapt {
namespace {

using adapt_test::LinearSizing;
using adapt_test::tagged_box;

void expect_same_edges(const std::vector<LongEdge>& got, const std::vector<LongEdge>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].a, want[i].a) << i;
    EXPECT_EQ(got[i].b, want[i].b) << i;
    EXPECT_EQ(got[i].tet, want[i].tet) << i;
    EXPECT_EQ(got[i].ratio, want[i].ratio) << i;  // bit for bit
  }
}

TEST(LongEdgeSet, RebuildKeepsTheLongEdgesLongestFirstWithTheirSmallestTet) {
  const TetMesh m = tagged_box(3, 0.2);
  const LinearSizing h(0.5, 0.3, 0, 3);
  LongEdgeSet set(1.4142135623730951);
  const double max = set.rebuild(m, h);
  const std::vector<MeshEdge> all = unique_edges(m);
  const std::vector<double> ratios = edge_ratios(m, all, h);
  size_t long_count = 0;
  double want_max = 0;
  for (size_t i = 0; i < all.size(); ++i) {
    want_max = std::max(want_max, ratios[i]);
    long_count += ratios[i] > 1.4142135623730951;
  }
  EXPECT_EQ(max, want_max);
  ASSERT_EQ(set.edges().size(), long_count);
  ASSERT_GT(long_count, 0u);
  for (size_t i = 1; i < set.edges().size(); ++i)
    EXPECT_GE(set.edges()[i - 1].ratio, set.edges()[i].ratio);
  for (const LongEdge& e : set.edges()) {
    const int32_t* n = m.tet(e.tet);
    EXPECT_TRUE(std::count(n, n + 4, e.a) == 1 && std::count(n, n + 4, e.b) == 1);
  }
}

// The incremental plan: after each pass of splits and the local cycle, an update at the nodes
// they touched gives the full scan's long edges, in its order, with its tets.
TEST(LongEdgeSet, UpdateAtTouchedNodesMatchesAFullScanAfterSplitsAndCycles) {
  TetMesh m = tagged_box(4, 0.2);
  const LinearSizing h(0.35, 0.25, 0, 4);
  RefineOptions split_only;
  split_only.lsoi_cycle = false;
  split_only.split_boundary = true;
  LongEdgeSet incremental(split_only.max_ratio, /*rebuild_fraction=*/2.0);  // never by size
  incremental.rebuild(m, h);
  TetCosts costs;
  costs.cost_fn = quality::cost;
  costs.refresh_all(m);
  LocalCycleOptions cycle;
  cycle.boundary_flips = true;
  cycle.distribution_rounds = 2;
  std::vector<int32_t> seeds, touched, star;
  int passes_with_splits = 0;
  for (int pass = 0; pass < 6; ++pass) {
    const RefinePass split = refine_pass(m, h, split_only);
    if (split.splits == 0) break;
    ++passes_with_splits;
    seeds.resize(static_cast<size_t>(split.splits));
    std::iota(seeds.begin(), seeds.end(), split.first_node);
    touched.clear();
    for (int32_t v : seeds) {
      // A midpoint's star holds every node of the cavity it cut.
      m.tets_around_node(v, star);
      for (int32_t t : star) {
        costs.refresh(m, t);
        touched.insert(touched.end(), m.tet(t), m.tet(t) + 4);
      }
    }
    const LocalCycleReport r = local_cycle(m, costs, seeds, cycle, &touched);
    EXPECT_GT(r.flips + r.node_moves, 0);
    incremental.update(m, h, touched);
    LongEdgeSet full(split_only.max_ratio);
    full.rebuild(m, h);
    expect_same_edges(incremental.edges(), full.edges());
  }
  EXPECT_GE(passes_with_splits, 2);
  EXPECT_EQ(incremental.rebuilds(), 1);  // the box has no non-manifold node
  ASSERT_TRUE(m.check().ok);
}

TEST(LongEdgeSet, AMovedNodeIsMeasuredAgainAndOthersKept) {
  TetMesh m = tagged_box(3, 0.0);
  const sizing::UniformSizing h(0.9);
  LongEdgeSet set(1.4142135623730951);
  set.rebuild(m, h);
  // An interior node moved along a diagonal: its edges change length, no other does.
  int32_t v = -1;
  for (int32_t u = 0; u < m.node_count() && v < 0; ++u)
    if (m.node_movable(u)) v = u;
  ASSERT_GE(v, 0);
  for (int k = 0; k < 3; ++k) m.node(v)[k] += 0.1;
  ASSERT_TRUE(m.check().ok);
  set.update(m, h, {v, v, -5, m.node_count() + 3});  // repeats and bad ids are ignored
  LongEdgeSet full(1.4142135623730951);
  full.rebuild(m, h);
  expect_same_edges(set.edges(), full.edges());
}

TEST(LongEdgeSet, TouchingMostNodesRebuilds) {
  const TetMesh m = tagged_box(3, 0.2);
  const sizing::UniformSizing h(0.9);
  LongEdgeSet set(1.4142135623730951, 0.25);
  set.rebuild(m, h);
  std::vector<int32_t> half(static_cast<size_t>(m.node_count() / 2));
  std::iota(half.begin(), half.end(), 0);
  set.update(m, h, {0, 1});
  EXPECT_EQ(set.rebuilds(), 1);
  set.update(m, h, half);
  EXPECT_EQ(set.rebuilds(), 2);
  LongEdgeSet full(1.4142135623730951);
  full.rebuild(m, h);
  expect_same_edges(set.edges(), full.edges());
}

// refine_to_size plans from the incremental set; the old loop planned every pass from a full
// scan (refine_pass). Both make the same mesh, node for node and tet for tet.
TEST(RefineToSize, IncrementalPlanMakesTheFullScanLoopsMesh) {
  const LinearSizing h(0.4, 0.3, 0, 4);
  RefineOptions options;
  options.split_boundary = false;
  options.no_progress_passes = 0;  // the old loop had no such stop
  options.stall_fraction = 0;
  TetMesh incremental = tagged_box(4, 0.2, true);
  TetMesh full = incremental;
  const RefineReport report = refine_to_size(incremental, h, options);
  EXPECT_GT(report.passes, 1);

  TetCosts costs;
  costs.cost_fn = quality::cost;
  costs.refresh_all(full);
  std::vector<int32_t> seeds, star;
  for (int pass = 0; pass < options.max_passes; ++pass) {
    const RefinePass split = refine_pass(full, h, options);
    if (split.splits == 0) break;
    seeds.resize(static_cast<size_t>(split.splits));
    std::iota(seeds.begin(), seeds.end(), split.first_node);
    for (int32_t v : seeds) {
      full.tets_around_node(v, star);
      for (int32_t t : star) costs.refresh(full, t);
    }
    local_cycle(full, costs, seeds, options.cycle);
  }
  EXPECT_EQ(incremental.coordinates(), full.coordinates());
  EXPECT_EQ(incremental.live_tet_nodes(), full.live_tet_nodes());
  ASSERT_TRUE(incremental.check().ok);
}

}  // namespace
}  // namespace tetmesh::adapt
