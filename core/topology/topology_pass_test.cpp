#include "topology/topology_pass.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "common/geometry.hpp"
#include "geometry/predicates.hpp"
#include "mesh/mesh_builders.hpp"
#include "mesh/mesh_invariants.hpp"
#include "quality/costed_box_test_util.hpp"
#include "quality/quality.hpp"
#include "smoothing/worker_pool.hpp"

namespace tetmesh {
namespace {

struct PassResult {
  TopologyStats stats;
  double before = 0, after = 0;
  std::string invariants;
};

PassResult run_pass(TetMesh& m, TopologyOptions options = {}) {
  TetCosts costs;
  costs.cost_fn = quality::cost;
  costs.refresh_all(m);
  const MeshSnapshot before = snapshot(m, quality::cost);
  TopologyPass pass(m, costs, options);
  std::vector<int32_t> all, touched;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) all.push_back(t);
  pass.run(all, touched);
  PassResult r;
  r.stats = pass.stats();
  r.before = before.max_cost;
  r.after = costs.max_cost(m);
  r.invariants = compare_invariants(before, m, quality::cost);
  // The cached costs must match the geometry.
  for (int32_t t = 0; t < m.tet_slot_count(); ++t)
    if (m.tet_alive(t)) {
      EXPECT_EQ(costs.cost[t], costs.compute(m, t));
    }
  return r;
}

// Ring of n nodes at radius 1 in the z = 0 plane around the edge (0,0,-h)-(0,0,h): n tets.
TetMesh edge_with_ring(int n, double h) {
  std::vector<double> xyz = {0, 0, h, 0, 0, -h};
  for (int i = 0; i < n; ++i) {
    const double angle = -2 * M_PI * i / n;
    xyz.insert(xyz.end(), {std::cos(angle), std::sin(angle), 0.0});
  }
  std::vector<int32_t> tets;
  for (int i = 0; i < n; ++i) tets.insert(tets.end(), {0, 1, 2 + i, 2 + (i + 1) % n});
  return TetMesh::from_arrays(xyz, tets, {});
}

TEST(TopologyPass, ThreeTwoFlipRemovesLongEdge) {
  TetMesh m = edge_with_ring(3, 1.0);
  PassResult r = run_pass(m);
  EXPECT_EQ(r.invariants, "");
  EXPECT_EQ(r.stats.flips_3_2, 1);
  EXPECT_EQ(m.live_tet_count(), 2);
  EXPECT_LT(r.after, r.before);
}

// A pass object runs many times (once a cycle). Its batch ids restarted at 0 each run while
// the tets' "in this batch" marks were kept, so a tet of an earlier run's first batch looked
// pushed twice in the next run's first batch and was dropped unsearched.
TEST(TopologyPass, SecondRunSearchesATetOfTheFirstRunsFirstBatch) {
  TetMesh m = edge_with_ring(3, 0.3);  // short axis: the three tets beat the 3-2 flip's two
  TetCosts costs;
  costs.cost_fn = quality::cost;
  costs.refresh_all(m);
  TopologyOptions options;
  options.batch = 512;  // the optimizer's
  TopologyPass pass(m, costs, options);
  std::vector<int32_t> touched;
  pass.run({0}, touched);
  ASSERT_EQ(pass.stats().total(), 0);
  // A long axis now: the 3-2 flip improves tet 0.
  m.node(0)[2] = 1.0;
  m.node(1)[2] = -1.0;
  costs.refresh_all(m);
  const MeshSnapshot before = snapshot(m, quality::cost);
  pass.run({0}, touched);
  EXPECT_EQ(pass.stats().flips_3_2, 1);
  EXPECT_EQ(compare_invariants(before, m, quality::cost), "");
}

TEST(TopologyPass, TwoThreeFlipReplacesFlatPair) {
  // Two flat tets over an equilateral triangle: three tets around the short axis are better.
  std::vector<double> xyz = {1,   0, 0, -0.5, std::sqrt(3) / 2, 0, -0.5, -std::sqrt(3) / 2, 0, 0, 0,
                             0.4, 0, 0, -0.4};
  std::vector<int32_t> tets = {0, 1, 2, 3, 0, 2, 1, 4};
  TetMesh m = TetMesh::from_arrays(xyz, tets, {});
  PassResult r = run_pass(m);
  EXPECT_EQ(r.invariants, "");
  EXPECT_EQ(r.stats.flips_2_3, 1);
  EXPECT_EQ(m.live_tet_count(), 3);
  EXPECT_LT(r.after, r.before);
}

TEST(TopologyPass, FourFourAndRingRemovals) {
  // Scan the edge half-length: where removing the edge helps, the pass must remove it.
  for (int n = 4; n <= 8; ++n) {
    int removals = 0;
    for (double h = 0.1; h < 3.0; h += 0.1) {
      TetMesh m = edge_with_ring(n, h);
      PassResult r = run_pass(m);
      EXPECT_EQ(r.invariants, "") << "n=" << n << " h=" << h;
      EXPECT_LE(r.after, r.before);
      const int64_t edge_flips = n == 4 ? r.stats.flips_4_4 : r.stats.edge_removals;
      if (edge_flips == 0) continue;
      ++removals;
      EXPECT_LT(r.after, r.before);
    }
    // A flat regular ring of 7 or more nodes has no triangulation better than the fan
    // around the edge, whatever its length; rings of 4 to 6 do.
    if (n <= 6) {
      EXPECT_GT(removals, 0) << "n=" << n;
    }
  }
}

TEST(TopologyPass, MaxRingLimitsEdgeRemoval) {
  TetMesh m = edge_with_ring(7, 1.5);
  TopologyOptions options;
  options.max_ring = 6;
  PassResult r = run_pass(m, options);
  EXPECT_EQ(r.stats.total(), 0);
  EXPECT_EQ(r.invariants, "");
}

TEST(TopologyPass, JitteredBoxImprovesAndKeepsInvariants) {
  for (bool seed_mode : {false, true}) {
    MeshArrays a = structured_box_mesh(6, 6, 6, 0.3, 11);
    TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
    TopologyOptions options;
    options.seed_ring_triangulation = seed_mode;
    PassResult r = run_pass(m, options);
    EXPECT_EQ(r.invariants, "");
    EXPECT_GT(r.stats.total(), 0);
    EXPECT_LT(r.after, r.before);
  }
}

// A jittered structured box mesh with the cost of every tet.
// Moves every stride-th movable node from `first` on by 1e-5 along `axis` (never inverting:
// the step is tiny), refreshes the costs of their stars and returns those tets, for
// invalidate_moved.
std::vector<int32_t> nudge_nodes(TetMesh& m, TetCosts& costs, int32_t first, int32_t stride,
                                 int axis) {
  std::vector<int32_t> moved_tets, star;
  for (int32_t v = first; v < m.node_count(); v += stride) {
    if (!m.node_movable(v) || m.node_tet(v) < 0) continue;
    m.node(v)[axis] += 1e-5;
    m.tets_around_node(v, star);
    for (int32_t t : star) costs.refresh(m, t);
    moved_tets.insert(moved_tets.end(), star.begin(), star.end());
  }
  return moved_tets;
}

std::vector<int32_t> live_tets(const TetMesh& m) {
  std::vector<int32_t> tets;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t)
    if (m.tet_alive(t)) tets.push_back(t);
  return tets;
}

// The failed-search cache of the batched search on several threads
// (TopologyPass::run_batched): which thread searches which tet depends on timing, so neither
// the mesh nor the cache's decisions may. A batch's search only reads the edge-failure table
// and its failures are added after it in batch order: the same searches are skipped on any
// thread count (with a table per thread, 1 thread skipped 599k removals on the 150k sphere
// and 2 threads 439k, and a skip could decide a removal within rounding of its bound).
// The cache is a shortcut only: with it on and off, batched passes on 1, 2 and 3 threads make the
// same mesh through runs separated by reported node moves.
TEST(TopologyPassCache, OnAndOffAndAnyThreadCountGiveTheSameMesh) {
  std::vector<int32_t> reference;
  int64_t reused_on_one_thread = -1;
  for (int threads : {1, 2, 3}) {
    for (bool cache : {true, false}) {
      TetCosts costs;
      TetMesh m = box_mesh_with_costs(8, 5, costs);
      const MeshSnapshot before = snapshot(m, quality::cost);
      TopologyOptions options;
      options.batch = 64;
      options.keep_verdicts = true;
      options.cache_failed_searches = cache;
      WorkerPool pool(threads);
      TopologyPass pass(m, costs, options);
      pass.set_pool(&pool);
      std::vector<int32_t> all, touched;
      for (int round = 0; round < 3; ++round) {
        all = live_tets(m);
        ASSERT_TRUE(pass.run(all, touched));
        // Every third movable node nudged, the moves reported as the smoother reports them.
        pass.invalidate_moved(nudge_nodes(m, costs, round, 3, round % 3));
      }
      EXPECT_GT(pass.stats().total(), 0);
      EXPECT_EQ(pass.stats().edge_failures_reused > 0, cache);
      if (cache && threads == 1) reused_on_one_thread = pass.stats().edge_failures_reused;
      if (cache && threads > 1) {
        EXPECT_EQ(pass.stats().edge_failures_reused, reused_on_one_thread)
            << threads << " threads skip other searches than 1";
      }
      EXPECT_EQ(compare_invariants(before, m, quality::cost), "");
      if (reference.empty())
        reference = m.live_tet_nodes();
      else
        EXPECT_EQ(m.live_tet_nodes(), reference) << threads << " threads, cache " << cache;
    }
  }
}

// The optimizer's parallel batches: flips searched against the mesh as it was at the start of
// the batch, applied in pop order, so the mesh must not depend on how many threads searched.
TEST(TopologyPass, BatchedSearchGivesTheSameMeshForAnyThreadCount) {
  std::vector<int32_t> reference;
  for (int threads : {1, 2, 3}) {
    TetCosts costs;
    TetMesh m = box_mesh_with_costs(8, 11, costs);
    const MeshSnapshot before = snapshot(m, quality::cost);
    TopologyOptions options;
    options.batch = 32;
    WorkerPool pool(threads);
    TopologyPass pass(m, costs, options);
    pass.set_pool(&pool);
    std::vector<int32_t> all, touched;
    for (int32_t t = 0; t < m.tet_slot_count(); ++t) all.push_back(t);
    ASSERT_TRUE(pass.run(all, touched));
    EXPECT_EQ(compare_invariants(before, m, quality::cost), "") << threads;
    EXPECT_GT(pass.stats().total(), 0);
    // Flips early in a batch changed the neighbourhood of later tets of it.
    EXPECT_GT(pass.reexamined(), 0);
    EXPECT_LT(costs.max_cost(m), before.max_cost);
    std::vector<int32_t> tets;
    for (int32_t t = 0; t < m.tet_slot_count(); ++t)
      if (m.tet_alive(t)) tets.insert(tets.end(), m.tet(t), m.tet(t) + 4);
    if (threads == 1)
      reference = tets;
    else
      EXPECT_EQ(tets, reference) << threads << " threads";
  }
}

// keep_verdicts: without multi-face removal a tet's verdict depends only on the tets sharing an
// edge with it, so keeping the verdicts across runs (with the moves reported) must give the
// very mesh that examining every candidate again gives.
TEST(TopologyPass, KeptVerdictsGiveTheMeshFreshVerdictsGive) {
  std::vector<std::vector<int32_t>> results;
  for (bool keep : {false, true}) {
    TetCosts costs;
    TetMesh m = box_mesh_with_costs(7, 5, costs);
    const MeshSnapshot before = snapshot(m, quality::cost);
    TopologyOptions options;
    options.multi_face_depth = 0;
    options.keep_verdicts = keep;
    TopologyPass pass(m, costs, options);
    std::vector<int32_t> all, touched;
    for (int round = 0; round < 3; ++round) {
      all = live_tets(m);
      pass.run(all, touched);
      // Move a few interior nodes a little and report it.
      pass.invalidate_moved(nudge_nodes(m, costs, 60 + round, 37, 0));
    }
    EXPECT_EQ(compare_invariants(before, m, quality::cost), "") << keep;
    EXPECT_GT(pass.stats().total(), 0);
    results.push_back(m.live_tet_nodes());
  }
  EXPECT_EQ(results[0], results[1]);
}

// invalidate_moved drops the verdicts near moved tets in chunks of slots on the pool's threads
// once the mesh has 2^15 slots: the verdicts it leaves, and so the mesh the next runs make,
// must be those of one thread.
TEST(TopologyPass, VerdictsDroppedOnTwoThreadsGiveTheMeshOneThreadGives) {
  std::vector<std::vector<int32_t>> results;
  for (int threads : {1, 2}) {
    TetCosts costs;
    TetMesh m =
        box_mesh_with_costs(18, 9, costs, 0.2);  // 6 * 17^3 = 29478 tets, more slots after flips
    const MeshSnapshot before = snapshot(m, quality::cost);
    TopologyOptions options;
    options.keep_verdicts = true;
    WorkerPool pool(threads);
    TopologyPass pass(m, costs, options);
    pass.set_pool(&pool);
    std::vector<int32_t> all, touched;
    for (int round = 0; round < 3; ++round) {
      all = live_tets(m);
      ASSERT_TRUE(pass.run(all, touched));
      pass.invalidate_moved(nudge_nodes(m, costs, 100 + round, 29, round % 3));
    }
    EXPECT_GE(m.tet_slot_count(), 1 << 15);  // the last scan ran in chunks
    ASSERT_TRUE(pass.run(all, touched));
    EXPECT_EQ(compare_invariants(before, m, quality::cost), "") << threads;
    EXPECT_GT(pass.stats().total(), 0);
    results.push_back(m.live_tet_nodes());
  }
  EXPECT_EQ(results[0], results[1]);
}

// The cached failed searches are only a shortcut: with them the pass must make the very mesh
// it makes searching everything again, through runs, reported node moves, composite moves and
// parallel batches, with multi-face removal and with boundary flips.
TEST(TopologyPass, CachedFailuresGiveTheMeshACachelessPassGives) {
  struct Setup {
    int batch, threads;
    bool boundary_flips;
  };
  for (const Setup& setup : {Setup{0, 1, false}, Setup{32, 2, false}, Setup{0, 1, true}}) {
    std::vector<std::vector<int32_t>> results;
    for (bool cache : {true, false}) {
      TetCosts costs;
      TetMesh m = box_mesh_with_costs(7, 9, costs);
      const MeshSnapshot before = snapshot(m, quality::cost);
      const double volume = m.total_volume();
      TopologyOptions options;
      options.keep_verdicts = true;
      options.batch = setup.batch;
      options.boundary_flips = setup.boundary_flips;
      options.cache_failed_searches = cache;
      WorkerPool pool(setup.threads);
      TopologyPass pass(m, costs, options);
      pass.set_pool(&pool);
      std::vector<int32_t> all, touched, stuck;
      int64_t cached = 0;
      for (int round = 0; round < 3; ++round) {
        all = live_tets(m);
        ASSERT_TRUE(pass.run(all, touched));
        for (int32_t t : all)
          if (m.tet_alive(t)) cached += pass.cached_failures(t) != 0;
        pass.invalidate_moved(nudge_nodes(m, costs, 50 + round, 29, 1));
        stuck.clear();
        for (int32_t t = 0; t < m.tet_slot_count(); ++t)
          if (m.tet_alive(t)) stuck.push_back(t);
        std::sort(stuck.begin(), stuck.end(), [&](int32_t x, int32_t y) {
          return costs.cost[x] != costs.cost[y] ? costs.cost[x] > costs.cost[y] : x < y;
        });
        stuck.resize(4);
        pass.run_composite(stuck, 4, touched);
      }
      EXPECT_GT(pass.stats().total(), 0);
      EXPECT_EQ(cached > 0, cache) << "batch " << setup.batch;
      EXPECT_EQ(pass.stats().edge_failures_reused > 0, cache) << "batch " << setup.batch;
      if (!setup.boundary_flips) {
        EXPECT_EQ(compare_invariants(before, m, quality::cost), "") << "batch " << setup.batch;
      } else {
        EXPECT_TRUE(m.check().ok) << m.check().message;
        EXPECT_NEAR(m.total_volume(), volume, 1e-12 * volume);
      }
      for (int32_t t = 0; t < m.tet_slot_count(); ++t)
        if (m.tet_alive(t)) {
          EXPECT_GT(m.tet_volume(t), 0);
          EXPECT_EQ(costs.cost[t], costs.compute(m, t));
        }
      results.push_back(m.live_tet_nodes());
    }
    EXPECT_EQ(results[0], results[1])
        << "batch " << setup.batch << " boundary flips " << setup.boundary_flips;
  }
}

// A failed edge removal is remembered by edge: another tet of the ring does not search the
// ring again while it is unchanged, and does once a node of the ring has moved.
TEST(TopologyPass, AFailedEdgeRemovalIsNotSearchedAgainFromAnotherTetOfItsRing) {
  // Six nearly regular tets around the edge (0, 1): no flip improves them. Tets 0, 2 and 4
  // have only that edge in common.
  TetMesh m = edge_with_ring(6, 0.5);
  TetCosts costs;
  costs.cost_fn = quality::cost;
  costs.refresh_all(m);
  const MeshSnapshot before = snapshot(m, quality::cost);
  TopologyOptions options;
  options.keep_verdicts = true;
  TopologyPass pass(m, costs, options);
  std::vector<int32_t> touched;
  ASSERT_TRUE(pass.run({0}, touched));
  EXPECT_EQ(pass.stats().edge_failures_reused, 0);
  ASSERT_TRUE(pass.run({2}, touched));
  EXPECT_EQ(pass.stats().edge_failures_reused, 1);
  EXPECT_EQ(pass.stats().total(), 0);
  EXPECT_EQ(compare_invariants(before, m, quality::cost), "");
  // Ring node 2 moves off the plane, reported as the smoother reports its moves.
  m.node(2)[2] += 0.05;
  std::vector<int32_t> star;
  m.tets_around_node(2, star);
  for (int32_t t : star) costs.refresh(m, t);
  pass.invalidate_moved(star);
  ASSERT_TRUE(pass.run({4}, touched));
  EXPECT_EQ(pass.stats().edge_failures_reused, 1);
  EXPECT_EQ(pass.stats().total(), 0);
  EXPECT_TRUE(m.check().ok) << m.check().message;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) {
    EXPECT_GT(m.tet_volume(t), 0);
    EXPECT_EQ(costs.cost[t], costs.compute(m, t));
  }
}

// A failure stays known while the tets it read stay as they are: a node moved and the flips
// around it elsewhere in the mesh leave it, and every search reading a tet that holds the
// moved node is forgotten.
TEST(TopologyPass, CachedFailuresOutsideAChangeStandAndInsideAreForgotten) {
  TetCosts costs;
  TetMesh m = box_mesh_with_costs(9, 4, costs);
  const MeshSnapshot before = snapshot(m, quality::cost);
  TopologyOptions options;
  options.keep_verdicts = true;
  TopologyPass pass(m, costs, options);
  std::vector<int32_t> all, touched, star;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) all.push_back(t);
  ASSERT_TRUE(pass.run(all, touched));
  std::vector<uint32_t> cached(m.tet_slot_count());
  std::vector<std::vector<int32_t>> nodes(m.tet_slot_count());
  for (int32_t t = 0; t < m.tet_slot_count(); ++t)
    if (m.tet_alive(t)) {
      cached[t] = pass.cached_failures(t);
      nodes[t].assign(m.tet(t), m.tet(t) + 4);
    }
  // The movable node nearest the box's centre, moved by a quarter of the spacing or less, so
  // that its star stays valid but gets worse: the next run flips around it.
  const TetMesh& view = m;
  const Vec3 centre{4.5, 4.5, 4.5};  // the grid has unit cells
  int32_t q = -1;
  for (int32_t v = 0; v < m.node_count(); ++v)
    if (m.node_movable(v) &&
        (q < 0 || norm(load(view.node(v)) - centre) < norm(load(view.node(q)) - centre)))
      q = v;
  ASSERT_GE(q, 0);
  const double spacing = 1.0;
  const Vec3 old = load(view.node(q));
  m.tets_around_node(q, star);
  for (double step = 0.25 * spacing; step > 1e-4; step *= 0.5) {
    m.node(q)[0] = old.x + step;
    bool valid = true;
    for (int32_t t : star) valid &= m.tet_volume(t) > 0;
    if (valid) break;
    m.node(q)[0] = old.x;
  }
  for (int32_t t : star) costs.refresh(m, t);
  pass.invalidate_moved(star);
  for (int32_t t : star) EXPECT_EQ(pass.cached_failures(t), 0u) << t;
  ASSERT_TRUE(pass.run(star, touched));
  EXPECT_EQ(compare_invariants(before, m, quality::cost), "");
  // Tets farther than three spacings from q are untouched: their known failures stand.
  int far_kept = 0;
  for (int32_t t = 0; t < static_cast<int32_t>(cached.size()); ++t) {
    if (nodes[t].empty() || !m.tet_alive(t)) continue;
    // Its nodes and the apexes across its faces (a multi-face removal reads tets at those).
    std::vector<int32_t> read = nodes[t];
    for (int f = 0; f < 4; ++f)
      if (m.neighbor(t, f) >= 0) read.push_back(m.tet(m.neighbor(t, f) >> 2)[m.neighbor(t, f) & 3]);
    bool far = true;
    for (int32_t v : read) far &= norm(load(view.node(v)) - old) > 3 * spacing;
    if (!far || !std::equal(nodes[t].begin(), nodes[t].end(), m.tet(t))) continue;
    EXPECT_EQ(pass.cached_failures(t), cached[t]) << t;
    far_kept += cached[t] != 0;
  }
  EXPECT_GT(far_kept, 0);
}

// The three tets around a short axis: its removal (the 3-2 flip) fails and is cached; once the
// axis is long the removal helps, and reporting the changed nodes forgets the failure and the
// tet's "nothing to flip" verdict.
TEST(TopologyPass, AChangedRingIsSearchedAgain) {
  TetMesh m = edge_with_ring(3, 0.3);
  TetCosts costs;
  costs.cost_fn = quality::cost;
  costs.refresh_all(m);
  TopologyOptions options;
  options.keep_verdicts = true;
  TopologyPass pass(m, costs, options);
  std::vector<int32_t> touched;
  ASSERT_TRUE(pass.run({0}, touched));
  ASSERT_EQ(pass.stats().total(), 0);
  const int32_t* n = m.tet(0);
  int axis = -1;
  for (int e = 0; e < 6; ++e)
    if (n[kLocalEdgeNodes[e][0]] + n[kLocalEdgeNodes[e][1]] == 1) axis = e;
  ASSERT_GE(axis, 0);
  const uint32_t axis_bit = 1u << (4 + axis);
  EXPECT_NE(pass.cached_failures(0) & axis_bit, 0u);
  m.node(0)[2] = 1.0;
  m.node(1)[2] = -1.0;
  costs.refresh_all(m);
  const MeshSnapshot before = snapshot(m, quality::cost);
  pass.note_changed_nodes({0, 1, 2, 3, 4});
  EXPECT_EQ(pass.cached_failures(0), 0u);
  // The per-tet verdict goes with it (the lookahead reports its changes only so; a tet kept
  // as "checked" would never be searched again): the removal is found.
  ASSERT_TRUE(pass.run({0}, touched));
  EXPECT_EQ(pass.stats().flips_3_2, 1);
  EXPECT_EQ(compare_invariants(before, m, quality::cost), "");
}

TEST(TopologyPass, BoundaryFlipsKeepTheSurfaceAndItsArea) {
  MeshArrays a = structured_box_mesh(4, 4, 4, 0.3, 3);
  TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
  TopologyOptions options;
  options.boundary_flips = true;
  TetCosts costs;
  costs.cost_fn = quality::cost;
  costs.refresh_all(m);
  const double volume = m.total_volume();
  std::vector<double> pinned;
  for (int32_t v = 0; v < m.node_count(); ++v)
    if (m.node_on_boundary(v)) pinned.insert(pinned.end(), m.node(v), m.node(v) + 3);
  TopologyPass pass(m, costs, options);
  std::vector<int32_t> all, touched;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) all.push_back(t);
  pass.run(all, touched);
  EXPECT_GT(pass.stats().boundary_flips, 0);
  EXPECT_TRUE(m.check().ok) << m.check().message;
  EXPECT_NEAR(m.total_volume(), volume, 1e-12 * volume);
  // Every boundary face still lies on a face of the box and the surface area is 96.
  std::vector<int32_t> tris, tags;
  m.boundary_faces(tris, tags);
  double area = 0;
  for (size_t i = 0; i < tris.size(); i += 3) {
    const double* p = m.node(tris[i]);
    const double* q = m.node(tris[i + 1]);
    const double* s = m.node(tris[i + 2]);
    const double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]},
                 v[3] = {s[0] - p[0], s[1] - p[1], s[2] - p[2]};
    const double c[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                         u[0] * v[1] - u[1] * v[0]};
    area += 0.5 * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    bool on_box_face = false;
    for (int k = 0; k < 3; ++k)
      on_box_face |= (p[k] == q[k] && q[k] == s[k] && (p[k] == 0 || p[k] == 4));
    EXPECT_TRUE(on_box_face);
  }
  EXPECT_NEAR(area, 96.0, 1e-9);
  std::vector<double> pinned_after;
  for (int32_t v = 0; v < m.node_count(); ++v)
    if (m.node_on_boundary(v)) pinned_after.insert(pinned_after.end(), m.node(v), m.node(v) + 3);
  EXPECT_EQ(pinned, pinned_after);
}

TEST(TopologyPass, ProtectedInterfaceFacesAreNeverRemoved) {
  MeshArrays a = structured_box_mesh(4, 4, 4, 0.3, 5);
  // Two regions split at x = 2 (by tet centroid).
  for (size_t t = 0; t < a.tet_refs.size(); ++t) {
    double cx = 0;
    for (int i = 0; i < 4; ++i) cx += a.xyz[3 * a.tets[4 * t + i]] / 4;
    a.tet_refs[t] = cx < 2 ? 1 : 2;
  }
  TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
  PassResult r = run_pass(m);
  EXPECT_EQ(r.invariants, "");  // includes the interface triangles and their tags
}

TEST(TopologyPass, DeclaredInteriorFacesKeepTheirBoundaryListingAcrossFlips) {
  // Regression: boundary_faces() once wound a declared face inside one region from the side
  // with the smaller slot, so flips elsewhere that renumbered slots "changed" the boundary.
  MeshArrays a = structured_box_mesh(4, 4, 4, 0.3, 5);
  TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
  std::vector<int32_t> declared;  // every face of the tets around the center node 62
  std::vector<int32_t> star;
  m.tets_around_node(62, star);
  for (int32_t t : star)
    for (int f = 0; f < 4; ++f)
      if (!m.face_is_boundary(t, f))
        for (int i = 0; i < 3; ++i) declared.push_back(m.tet(t)[kLocalFaceNodes[f][i]]);
  m.set_boundary_triangles(declared, {});
  PassResult r = run_pass(m);
  EXPECT_GT(r.stats.total(), 0);
  EXPECT_EQ(r.invariants, "");
}

// A composite move fixes tets that neither a flip nor smoothing can: the node lattice of a
// jittered box is fixed except for its interior nodes, flips run to exhaustion, then the
// composite pass at the worst tets whose nodes are all fixed (smoothing cannot touch them,
// no flip helps them). On some of the boxes a move of a free neighbour opens a flip; on all
// of them the max never rises and the invariants hold.
TEST(TopologyPass, NodeMoveThenFlipFixesTetsNoSingleMoveImproves) {
  int boxes_fixed = 0;
  for (uint32_t seed = 1; seed <= 12; ++seed) {
    MeshArrays a = structured_box_mesh(4, 4, 4, 0.3, seed);
    TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
    // Fix every other lattice node: tets of four fixed nodes with free neighbours abound.
    std::vector<int32_t> fixed;
    for (int32_t v = 0; v < m.node_count(); v += 2) fixed.push_back(v);
    m.set_fixed_nodes(fixed);
    TetCosts costs;
    costs.cost_fn = quality::cost;
    costs.refresh_all(m);
    const MeshSnapshot before = snapshot(m, quality::cost);
    TopologyPass pass(m, costs, TopologyOptions{});
    std::vector<int32_t> all, touched;
    for (int32_t t = 0; t < m.tet_slot_count(); ++t) all.push_back(t);
    pass.run(all, touched);
    // The stuck ones: no node of theirs can move, and the exhaustive pass left them.
    std::vector<int32_t> stuck;
    for (int32_t t = 0; t < m.tet_slot_count(); ++t) {
      if (!m.tet_alive(t)) continue;
      const int32_t* n = m.tet(t);
      if (!m.node_movable(n[0]) && !m.node_movable(n[1]) && !m.node_movable(n[2]) &&
          !m.node_movable(n[3]))
        stuck.push_back(t);
    }
    std::sort(stuck.begin(), stuck.end(),
              [&](int32_t x, int32_t y) { return costs.cost[x] > costs.cost[y]; });
    stuck.resize(std::min<size_t>(stuck.size(), 8));
    std::vector<double> stuck_cost;
    for (int32_t t : stuck) stuck_cost.push_back(costs.cost[t]);
    const double max_before = costs.max_cost(m);
    const int64_t plain_flips = pass.stats().total();
    const int64_t composites = pass.run_composite(stuck, 8, touched);
    EXPECT_EQ(compare_invariants(before, m, quality::cost), "") << "seed " << seed;
    EXPECT_LE(costs.max_cost(m), max_before) << "seed " << seed;
    for (int32_t t = 0; t < m.tet_slot_count(); ++t)
      if (m.tet_alive(t)) {
        EXPECT_EQ(costs.cost[t], costs.compute(m, t));
      }
    EXPECT_EQ(pass.stats().node_move_flips, composites);
    if (composites > 0) {
      ++boxes_fixed;
      EXPECT_GE(pass.stats().total(), plain_flips + composites);
      // Some stuck tet was replaced by tets all cheaper than it.
      bool replaced = false;
      for (size_t i = 0; i < stuck.size(); ++i)
        replaced |= !m.tet_alive(stuck[i]) || costs.cost[stuck[i]] < stuck_cost[i];
      EXPECT_TRUE(replaced) << "seed " << seed;
    }
  }
  EXPECT_GE(boxes_fixed, 1);
}

// The composite moves' trials skip the searches of the stuck tet that fail where they are and
// read no tet around the moved node: the moves taken and the mesh must be those of trials
// that search everything.
TEST(TopologyPass, CompositeTrialsSkippingUnchangedSearchesTakeTheSameMoves) {
  int64_t composites = 0;
  for (uint32_t seed = 1; seed <= 12; ++seed) {
    std::vector<std::vector<int32_t>> results;
    std::vector<std::vector<double>> positions;
    std::vector<int64_t> moves;
    for (bool cache : {true, false}) {
      MeshArrays a = structured_box_mesh(4, 4, 4, 0.3, seed);
      TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
      std::vector<int32_t> fixed;
      for (int32_t v = 0; v < m.node_count(); v += 2) fixed.push_back(v);
      m.set_fixed_nodes(fixed);
      TetCosts costs;
      costs.cost_fn = quality::cost;
      costs.refresh_all(m);
      const MeshSnapshot before = snapshot(m, quality::cost);
      TopologyOptions options;
      options.cache_failed_searches = cache;
      TopologyPass pass(m, costs, options);
      std::vector<int32_t> all, touched;
      for (int32_t t = 0; t < m.tet_slot_count(); ++t) all.push_back(t);
      pass.run(all, touched);
      std::vector<int32_t> stuck;
      for (int32_t t = 0; t < m.tet_slot_count(); ++t)
        if (m.tet_alive(t)) stuck.push_back(t);
      std::sort(stuck.begin(), stuck.end(), [&](int32_t x, int32_t y) {
        return costs.cost[x] != costs.cost[y] ? costs.cost[x] > costs.cost[y] : x < y;
      });
      stuck.resize(std::min<size_t>(stuck.size(), 8));
      moves.push_back(pass.run_composite(stuck, 8, touched));
      EXPECT_EQ(compare_invariants(before, m, quality::cost), "") << "seed " << seed;
      results.push_back(m.live_tet_nodes());
      positions.push_back(m.coordinates());
    }
    EXPECT_EQ(moves[0], moves[1]) << "seed " << seed;
    EXPECT_EQ(results[0], results[1]) << "seed " << seed;
    EXPECT_EQ(positions[0], positions[1]) << "seed " << seed;
    composites += moves[0];
  }
  EXPECT_GE(composites, 1);
}

}  // namespace
}  // namespace tetmesh

namespace tetmesh {
namespace {

// Two tets on the long edge (a, b) of a tilted planar quad whose corners r0 and rm are
// computed (as adapt's chord midpoints are), so the quad is flat only up to rounding; both
// quad triangles have an angle near 155 degrees at r0 and rm, which no interior move fixes.
TetMesh rounded_flat_quad(double* out_of_plane) {
  const double o[3] = {0.1, 0.2, 0.3}, u[3] = {0.7, 0.3, -0.2}, v[3] = {-0.2, 0.6, 0.5};
  const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                       u[0] * v[1] - u[1] * v[0]};
  std::vector<double> xyz;
  auto add = [&](double su, double sv, double sn) {
    for (int k = 0; k < 3; ++k) xyz.push_back(o[k] + su * u[k] + sv * v[k] + sn * n[k]);
  };
  add(0, 0, 0);        // a
  add(1, 0, 0);        // b
  add(0.5, 0.11, 0);   // r0
  add(0.5, -0.11, 0);  // rm
  add(0.5, 0, 0.4);    // the apex above the quad
  // As the flip's flatness test computes it (not exactly: orient3d is not zero either).
  const Vec3 a = load(&xyz[0]);
  *out_of_plane = dot(load(&xyz[3]) - a, cross(load(&xyz[6]) - a, load(&xyz[9]) - a));
  std::vector<int32_t> tets = {0, 1, 2, 4, 1, 0, 3, 4};
  for (int t = 0; t < 2; ++t)
    if (geometry::orient3d(&xyz[3 * tets[4 * t]], &xyz[3 * tets[4 * t + 1]],
                           &xyz[3 * tets[4 * t + 2]], &xyz[3 * tets[4 * t + 3]]) < 0)
      std::swap(tets[4 * t], tets[4 * t + 1]);
  TetMesh m = TetMesh::from_arrays(xyz, tets, {1, 1});
  // The quad is tag 1, the four sides tag 2.
  m.set_boundary_triangles({0, 1, 2, 0, 1, 3, 0, 2, 4, 1, 2, 4, 0, 3, 4, 1, 3, 4},
                           {1, 1, 2, 2, 2, 2});
  return m;
}

TEST(TopologyPass, BoundaryFlipOfARoundedFlatQuadNeedsTheFlatnessTolerance) {
  double out_of_plane = 0;
  TetMesh exact = rounded_flat_quad(&out_of_plane);
  ASSERT_NE(out_of_plane, 0.0) << "the corners came out exactly coplanar: the test guards nothing";
  TopologyOptions options;
  options.boundary_flips = true;
  EXPECT_EQ(run_pass(exact, options).stats.boundary_flips, 0);

  TetMesh m = rounded_flat_quad(&out_of_plane);
  const double volume = m.total_volume();
  const std::vector<double> nodes = m.coordinates();
  options.boundary_flatness = 1e-12;
  const PassResult r = run_pass(m, options);
  EXPECT_EQ(r.stats.boundary_flips, 1);
  EXPECT_LT(r.after, r.before);
  EXPECT_TRUE(m.check().ok) << m.check().message;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t)
    if (m.tet_alive(t)) {
      EXPECT_GT(m.tet_volume(t), 0);
    }
  EXPECT_NEAR(m.total_volume(), volume, 1e-14 * volume);
  EXPECT_EQ(m.coordinates(), nodes);
  // The quad is now split along (r0, rm), both halves still tag 1.
  std::vector<int32_t> tris, tags;
  m.boundary_faces(tris, tags);
  int quad_halves = 0;
  for (size_t i = 0; i < tags.size(); ++i) {
    if (tags[i] != 1) continue;
    ++quad_halves;
    const int32_t* f = &tris[3 * i];
    EXPECT_TRUE(std::count(f, f + 3, 2) && std::count(f, f + 3, 3));
  }
  EXPECT_EQ(quad_halves, 2);
}

}  // namespace
}  // namespace tetmesh
