#include "adapt/local_cycle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "adapt/adapt_test_util.hpp"
#include "adapt/refine.hpp"
#include "quality/quality.hpp"

namespace tetmesh::adapt {
namespace {

using adapt_test::expect_maps_near;
using adapt_test::tagged_box;
using adapt_test::volume_by_region;

TetCosts costs_of(const TetMesh& m) {
  TetCosts c;
  c.cost_fn = quality::cost;
  c.refresh_all(m);
  return c;
}

// One refinement pass without a cycle; returns its midpoints.
std::vector<int32_t> split_once(TetMesh& m, double h) {
  RefineOptions options;
  options.lsoi_cycle = false;
  const RefinePass pass = refine_pass(m, sizing::UniformSizing(h), options);
  std::vector<int32_t> nodes(static_cast<size_t>(pass.splits));
  std::iota(nodes.begin(), nodes.end(), pass.first_node);
  return nodes;
}

struct Before {
  std::vector<int32_t> tris, tags;
  std::map<int32_t, double> volumes;
  double max_cost = 0;
  int32_t nodes = 0;
  int64_t tets = 0;
};

Before before_of(const TetMesh& m) {
  Before b;
  m.boundary_faces(b.tris, b.tags);
  b.volumes = volume_by_region(m);
  b.max_cost = costs_of(m).max_cost(m);
  b.nodes = m.node_count();
  b.tets = m.live_tet_count();
  return b;
}

// same_surface: the surface triangulation too (no boundary flips), not only its geometry.
void expect_kept(const TetMesh& m, const TetCosts& costs, const Before& b,
                 bool same_surface = true) {
  const MeshCheck c = m.check();  // positive volumes included
  ASSERT_TRUE(c.ok) << c.message;
  std::vector<int32_t> tris, tags;
  m.boundary_faces(tris, tags);
  if (same_surface) {
    EXPECT_EQ(tris, b.tris);
    EXPECT_EQ(tags, b.tags);
  } else {
    EXPECT_EQ(tris.size(), b.tris.size());
  }
  expect_maps_near(b.volumes, volume_by_region(m), 1e-11);
  EXPECT_EQ(m.node_count(), b.nodes);
  const TetCosts fresh = costs_of(m);
  EXPECT_LE(fresh.max_cost(m), b.max_cost);
  // The caller's cost table is still current.
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) {
    if (m.tet_alive(t)) {
      ASSERT_DOUBLE_EQ(costs.cost[t], fresh.cost[t]) << "tet " << t;
    }
  }
}

TEST(LocalCycle, AfterSplitsKeepsInvariantsAndDoesNotRaiseTheMax) {
  TetMesh m = tagged_box(4, 0.25, true);
  const std::vector<int32_t> seeds = split_once(m, 0.5);
  ASSERT_FALSE(seeds.empty());
  const Before b = before_of(m);
  TetCosts costs = costs_of(m);
  const LocalCycleReport r = local_cycle(m, costs, seeds);
  expect_kept(m, costs, b);
  EXPECT_GT(r.region_tets, 0);
  EXPECT_GT(r.flips + r.node_moves, 0);
  EXPECT_LE(r.final_max_cost, r.initial_max_cost);
}

TEST(LocalCycle, LeavesTheMeshFarFromTheSeedsAlone) {
  TetMesh m = tagged_box(10, 0.25);
  // The free node nearest the corner (1, 1, 1) is the only seed.
  int32_t seed = -1;
  double best = 1e30;
  for (int32_t v = 0; v < m.node_count(); ++v) {
    const double* p = m.node(v);
    const double d = std::hypot(p[0] - 1, p[1] - 1, p[2] - 1);
    if (m.node_movable(v) && d < best) {
      best = d;
      seed = v;
    }
  }
  ASSERT_GE(seed, 0);
  const Before b = before_of(m);
  const std::vector<double> xyz = m.coordinates();
  TetCosts costs = costs_of(m);
  LocalCycleOptions options;
  options.threshold = 0.0;  // every region tet is a candidate
  local_cycle(m, costs, {seed}, options);
  expect_kept(m, costs, b);
  // Nodes more than a few cells away did not move.
  int far = 0;
  for (int32_t v = 0; v < m.node_count(); ++v) {
    const double* p = &xyz[3 * static_cast<size_t>(v)];
    if (std::hypot(p[0] - 1, p[1] - 1, p[2] - 1) < 8.0) continue;
    ++far;
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(m.node(v)[k], p[k]) << "node " << v;
    }
  }
  EXPECT_GT(far, 0);
}

// changed_nodes (from the smoother's accepted moves and the flips) holds every node that
// moved, with the distribution stage on, so a caller re-measuring edges there misses none.
TEST(LocalCycle, ChangedNodesHoldEveryMovedNode) {
  TetMesh m = tagged_box(4, 0.25, true);
  const std::vector<int32_t> seeds = split_once(m, 0.5);
  const std::vector<double> xyz = m.coordinates();
  TetCosts costs = costs_of(m);
  LocalCycleOptions options;
  options.distribution_rounds = 2;
  std::vector<int32_t> changed;
  const LocalCycleReport r = local_cycle(m, costs, seeds, options, &changed);
  ASSERT_GT(r.node_moves, 0);
  ASSERT_GT(r.distribution_moves, 0);
  std::vector<uint8_t> listed(static_cast<size_t>(m.node_count()), 0);
  for (int32_t v : changed) {
    ASSERT_GE(v, 0);
    ASSERT_LT(v, m.node_count());
    listed[v] = 1;
  }
  int moved = 0;
  for (int32_t v = 0; v < m.node_count(); ++v) {
    const double* p = &xyz[3 * static_cast<size_t>(v)];
    if (m.node(v)[0] == p[0] && m.node(v)[1] == p[1] && m.node(v)[2] == p[2]) continue;
    ++moved;
    EXPECT_TRUE(listed[v]) << "node " << v << " moved but is not listed";
  }
  EXPECT_GT(moved, 0);
}

// Seeds on every node: the region gathers its tets by a scan of the slots (adapt's final
// distribution rounds, refinement passes that cover the mesh), not by star walks.
TEST(LocalCycle, ARegionOfTheWholeMeshHoldsEveryTetAndKeepsInvariants) {
  TetMesh m = tagged_box(4, 0.25, true);
  split_once(m, 0.5);
  const Before b = before_of(m);
  TetCosts costs = costs_of(m);
  std::vector<int32_t> all(static_cast<size_t>(m.node_count()));
  std::iota(all.begin(), all.end(), 0);
  LocalCycleOptions options;
  options.rings = 0;
  options.boundary_flips = true;
  options.distribution_rounds = 2;
  const LocalCycleReport r = local_cycle(m, costs, all, options);
  EXPECT_EQ(r.region_tets, b.tets);
  expect_kept(m, costs, b, /*same_surface=*/false);
  EXPECT_GT(r.distribution_moves, 0);
  EXPECT_LE(r.final_max_cost, r.initial_max_cost);
}

// Generation and adapt run their whole-mesh distribution rounds on the caller's threads: the
// mesh must not depend on the count, with the rounds' flips and without them.
TEST(LocalCycle, WholeMeshDistributionIsTheSameForAnyThreadCount) {
  for (const bool flips : {false, true}) {
    std::vector<double> xyz_one;
    std::vector<int32_t> tets_one;
    for (const int threads : {1, 3}) {
      // 17^3 nodes: above the region size from which the cycle uses threads.
      TetMesh m = tagged_box(16, 0.2, true);
      const Before b = before_of(m);
      TetCosts costs;
      costs.cost_fn = quality::cost;
      LocalCycleOptions options;
      options.distribution_flips = flips;
      options.threads = threads;
      const LocalCycleReport r = whole_mesh_distribution(m, costs, 2, options);
      expect_kept(m, costs, b);
      EXPECT_GT(r.distribution_moves, 0);
      if (threads == 1) {
        xyz_one = m.coordinates();
        tets_one = m.live_tet_nodes();
        continue;
      }
      EXPECT_EQ(m.coordinates(), xyz_one) << threads << " threads, flips " << flips;
      EXPECT_EQ(m.live_tet_nodes(), tets_one) << threads << " threads, flips " << flips;
    }
  }
}

// Apex insertion keeps one workspace for all its tries' cycles: it must give
// the mesh that new passes give, on calls over different regions, after the mesh grew (new
// nodes and slots), after it was put back to an earlier copy (a rejected apex try), on a
// region large enough for threads and then on small ones again, with and without the
// distribution stage and boundary flips.
TEST(LocalCycle, AWorkspaceKeptAcrossCallsGivesTheMeshOfNewPasses) {
  TetMesh fresh_mesh = tagged_box(16, 0.2, true);  // 4,913 nodes: above the threaded size
  TetMesh kept_mesh = fresh_mesh;
  TetCosts fresh_costs = costs_of(fresh_mesh), kept_costs = costs_of(kept_mesh);
  LocalCycleWorkspace workspace;
  int step = 0;
  // The same cycle on both meshes, with the invariants on each; then the meshes, the
  // reports and the changed nodes must be the same.
  auto cycle_both = [&](const std::vector<int32_t>& seeds, const LocalCycleOptions& options) {
    ++step;
    LocalCycleReport reports[2];
    std::vector<int32_t> changed[2];
    for (int k = 0; k < 2; ++k) {
      TetMesh& m = k == 0 ? fresh_mesh : kept_mesh;
      TetCosts& costs = k == 0 ? fresh_costs : kept_costs;
      const Before b = before_of(m);
      reports[k] =
          local_cycle(m, costs, seeds, options, &changed[k], k == 0 ? nullptr : &workspace);
      expect_kept(m, costs, b, /*same_surface=*/!options.boundary_flips);
    }
    EXPECT_GT(reports[0].flips + reports[0].node_moves, 0) << "step " << step;
    EXPECT_EQ(reports[1].region_tets, reports[0].region_tets) << "step " << step;
    EXPECT_EQ(reports[1].flips, reports[0].flips) << "step " << step;
    EXPECT_EQ(reports[1].node_moves, reports[0].node_moves) << "step " << step;
    EXPECT_EQ(reports[1].distribution_moves, reports[0].distribution_moves) << "step " << step;
    EXPECT_EQ(changed[1], changed[0]) << "step " << step;
    ASSERT_EQ(kept_mesh.coordinates(), fresh_mesh.coordinates()) << "step " << step;
    ASSERT_EQ(kept_mesh.live_tet_nodes(), fresh_mesh.live_tet_nodes()) << "step " << step;
  };
  auto split_both = [&](double h) {
    const std::vector<int32_t> seeds = split_once(fresh_mesh, h);
    EXPECT_EQ(split_once(kept_mesh, h), seeds);
    fresh_costs = costs_of(fresh_mesh);
    kept_costs = costs_of(kept_mesh);
    return seeds;
  };
  auto nodes_near = [&](double x, double y, double z, double radius) {
    std::vector<int32_t> seeds;
    for (int32_t v = 0; v < fresh_mesh.node_count(); ++v) {
      const double* p = fresh_mesh.node(v);
      if (std::hypot(p[0] - x, p[1] - y, p[2] - z) < radius) seeds.push_back(v);
    }
    return seeds;
  };

  LocalCycleOptions plain;
  cycle_both(split_both(1.2), plain);  // the mesh grew
  LocalCycleOptions distribution;
  distribution.threshold = 0;
  distribution.distribution_rounds = 2;
  cycle_both(nodes_near(3, 3, 3, 2.5), distribution);  // another region
  cycle_both(nodes_near(3, 3, 3, 2.5), plain);         // the same region again
  // Every node (threaded, a slot scan for the region's tets), then a small region again.
  std::vector<int32_t> all(static_cast<size_t>(fresh_mesh.node_count()));
  std::iota(all.begin(), all.end(), 0);
  LocalCycleOptions whole = distribution;
  whole.rings = 0;
  whole.threads = 2;
  whole.boundary_flips = true;
  cycle_both(all, whole);
  cycle_both(nodes_near(12, 4, 8, 2.5), distribution);
  // A cycle whose mesh is then put back, as apex insertion does with a rejected try: the
  // workspace's arrays hold what the undone cycle left.
  {
    TetMesh saved = kept_mesh;
    TetCosts saved_costs = kept_costs;
    // Without the distribution stage, whose objective switch clears the smoother's settled
    // flags: they are left for the next call, and are wrong for the put-back mesh.
    local_cycle(kept_mesh, kept_costs, nodes_near(8, 8, 8, 3.5), plain, nullptr, &workspace);
    std::swap(kept_mesh, saved);
    std::swap(kept_costs, saved_costs);
  }
  cycle_both(nodes_near(8, 8, 8, 3.5), plain);
  cycle_both(split_both(0.9), distribution);  // grew again, more than the arrays hold
}

TEST(LocalCycle, NoSeedsOrIsolatedSeedsChangeNothing) {
  TetMesh m = tagged_box(3, 0.2);
  const std::vector<double> xyz = m.coordinates();
  const double lone[3] = {0.5, 0.5, 0.5};
  const int32_t isolated = m.add_nodes(lone, 1);
  TetCosts costs = costs_of(m);
  const LocalCycleReport r = local_cycle(m, costs, {isolated, -3});
  EXPECT_EQ(r.region_tets, 0);
  EXPECT_EQ(r.flips + r.node_moves, 0);
  EXPECT_EQ(std::vector<double>(m.coordinates().begin(), m.coordinates().begin() + xyz.size()),
            xyz);
}

TEST(RefineToSize, LocalAndWholeMeshCyclesBothConvergeValid) {
  for (const bool local : {true, false}) {
    TetMesh m = tagged_box(4, 0.2, true);
    std::vector<int32_t> tris, tags;
    m.boundary_faces(tris, tags);
    const std::map<int32_t, double> volumes = volume_by_region(m);
    RefineOptions options;
    options.local_cycle = local;
    const RefineReport r = refine_to_size(m, sizing::UniformSizing(1.0), options);
    EXPECT_EQ(r.stop, RefineStop::kConverged) << "local " << local;
    EXPECT_GT(r.splits, 0);
    const MeshCheck c = m.check();
    ASSERT_TRUE(c.ok) << c.message;
    std::vector<int32_t> tris_after, tags_after;
    m.boundary_faces(tris_after, tags_after);
    EXPECT_EQ(tris_after, tris);
    EXPECT_EQ(tags_after, tags);
    expect_maps_near(volumes, volume_by_region(m), 1e-11);
    EXPECT_LE(r.max_interior_ratio_after, options.max_ratio);
  }
}

}  // namespace
}  // namespace tetmesh::adapt
