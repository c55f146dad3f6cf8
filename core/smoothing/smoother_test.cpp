#include "smoothing/smoother.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "mesh/mesh_builders.hpp"
#include "mesh/mesh_invariants.hpp"
#include "quality/costed_box_test_util.hpp"
#include "quality/quality.hpp"

namespace tetmesh {
namespace {

TEST(Smoother, GuardedSweepsLowerMaxCostAndPinBoundaryAndFixedNodes) {
  TetCosts costs;
  TetMesh m = box_mesh_with_costs(5, 21, costs);
  m.set_fixed_nodes({43, 44, 80});  // interior nodes of the 6x6x6 lattice
  const MeshSnapshot before = snapshot(m, quality::cost);
  SmoothingOptions options;
  options.sweeps = 10;
  Smoother s(m, costs, options);
  std::vector<int32_t> nodes, touched;
  nodes = every_node(m);
  const double x43[3] = {m.node(43)[0], m.node(43)[1], m.node(43)[2]};
  ASSERT_TRUE(s.run(nodes, touched));
  EXPECT_GT(s.stats().moves, 0);
  EXPECT_EQ(compare_invariants(before, m, quality::cost), "");
  EXPECT_LT(costs.max_cost(m), before.max_cost);
  EXPECT_EQ(std::memcmp(x43, m.node(43), sizeof x43), 0);
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) {
    EXPECT_EQ(costs.cost[t], costs.compute(m, t));  // the cache follows the moves
  }
  EXPECT_FALSE(touched.empty());
}

// skip_below: a node whose star's worst tet is at or below the floor is not tried (the max
// stage's work goes where the bad tets are): with the floor at the mesh's max nothing moves;
// without a floor the same sweep moves nodes.
TEST(Smoother, NodesWhoseStarIsBelowTheFloorStayPut) {
  for (double fraction : {1.0, -1.0}) {
    TetCosts costs;
    TetMesh m = box_mesh_with_costs(5, 21, costs);
    const double floor = fraction * costs.max_cost(m);
    const std::vector<double> xyz = m.coordinates();
    SmoothingOptions options;
    options.sweeps = 1;
    options.skip_below = floor;
    Smoother s(m, costs, options);
    std::vector<int32_t> nodes, touched;
    nodes = every_node(m);
    ASSERT_TRUE(s.run(nodes, touched));
    if (fraction == 1.0) {
      EXPECT_EQ(s.stats().moves, 0);
      EXPECT_EQ(m.coordinates(), xyz);
    } else {
      EXPECT_GT(s.stats().moves, 0);
    }
  }
}

// The lexicographic stage's smoothing: each star's max cost is held (so the mesh's max never
// rises) while the sum of cost^2 falls; boundary and fixed nodes stay bit-identical.
TEST(Smoother, DistributionSweepsLowerSumOfSquaresWithoutRaisingAnyStarMax) {
  TetCosts costs;
  TetMesh m = box_mesh_with_costs(5, 22, costs);
  m.set_fixed_nodes({43, 80});
  const MeshSnapshot before = snapshot(m, quality::cost);
  double sum_before = 0;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) sum_before += costs.cost[t] * costs.cost[t];
  SmoothingOptions options;
  options.sweeps = 5;
  options.distribution = true;
  Smoother s(m, costs, options);
  std::vector<int32_t> nodes, touched;
  nodes = every_node(m);
  const double x80[3] = {m.node(80)[0], m.node(80)[1], m.node(80)[2]};
  ASSERT_TRUE(s.run(nodes, touched));
  EXPECT_GT(s.stats().distribution_moves, 0);
  EXPECT_EQ(s.stats().distribution_moves, s.stats().moves);
  EXPECT_EQ(compare_invariants(before, m, quality::cost), "");
  EXPECT_LE(costs.max_cost(m), before.max_cost);
  double sum_after = 0;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) {
    EXPECT_EQ(costs.cost[t], costs.compute(m, t));
    sum_after += costs.cost[t] * costs.cost[t];
  }
  EXPECT_LT(sum_after, sum_before);
  EXPECT_EQ(std::memcmp(x80, m.node(80), sizeof x80), 0);
}

// distribution_skip_below: in the distribution stage too, a node whose star's worst tet is at
// or below the floor is not tried; with the floor at the mesh's max nothing moves.
// distribution_gain: a move must lower its star's sum of cost^2 by that fraction, so a gain
// of 1 (a sum below 0) accepts none. The defaults move nodes on the same mesh.
TEST(Smoother, DistributionFloorAndGainRefuseMovesTheyDoNotAllow) {
  struct Case {
    bool floor_at_max;
    double gain;
    bool moves;
  };
  for (const Case c : {Case{true, 1e-9, false}, Case{false, 1.0, false}, Case{false, 1e-9, true}}) {
    TetCosts costs;
    TetMesh m = box_mesh_with_costs(5, 22, costs);
    const MeshSnapshot before = snapshot(m, quality::cost);
    const std::vector<double> xyz = m.coordinates();
    SmoothingOptions options;
    options.sweeps = 3;
    options.distribution = true;
    options.distribution_gain = c.gain;
    options.distribution_skip_below = c.floor_at_max ? costs.max_cost(m) : -1;
    Smoother s(m, costs, options);
    std::vector<int32_t> nodes, touched;
    nodes = every_node(m);
    ASSERT_TRUE(s.run(nodes, touched));
    EXPECT_EQ(compare_invariants(before, m, quality::cost), "");
    if (c.moves) {
      EXPECT_GT(s.stats().distribution_moves, 0);
    } else {
      EXPECT_EQ(s.stats().moves, 0);
      EXPECT_EQ(m.coordinates(), xyz);
    }
  }
}

// remember_settled only skips tries whose verdict is known (a node rejected at its present
// star): runs with it end bit-identical to runs that try every node, also across an outside
// change reported by invalidate() and a switch of objective.
TEST(Smoother, RememberingSettledNodesGivesTheSameResultAsTryingEveryNode) {
  std::vector<double> xyz[2];
  int64_t moves[2] = {0, 0};
  for (int remember = 0; remember < 2; ++remember) {
    TetCosts costs;
    TetMesh m = box_mesh_with_costs(6, 23, costs);
    SmoothingOptions options;
    options.sweeps = 2;  // leaves nodes unsettled between runs
    options.remember_settled = remember != 0;
    Smoother s(m, costs, options);
    std::vector<int32_t> nodes, touched, star, changed;
    std::vector<uint8_t> visited;
    nodes = every_node(m);
    for (int run = 0; run < 6; ++run) {
      if (run == 3) s.set_distribution(true, costs.max_cost(m));
      ASSERT_TRUE(s.run(nodes, touched));
      // An outside change, as a flip makes: one interior node nudged, its star's costs
      // refreshed and its star's nodes reported.
      const int32_t v = 3 * 49 + 3 * 7 + 3;
      m.node(v)[0] += 1e-3;
      m.tets_around_node(v, star, visited);
      changed.clear();
      for (int32_t t : star) {
        costs.refresh(m, t);
        changed.insert(changed.end(), m.tet(t), m.tet(t) + 4);
      }
      s.invalidate(changed);
    }
    xyz[remember] = m.coordinates();
    moves[remember] = s.stats().moves;
    for (int32_t t = 0; t < m.tet_slot_count(); ++t) ASSERT_EQ(costs.cost[t], costs.compute(m, t));
  }
  EXPECT_GT(moves[0], 0);
  EXPECT_EQ(moves[1], moves[0]);
  EXPECT_EQ(xyz[1], xyz[0]);
}

// A node rejected at its star is not tried again until that star changes: a second run over
// the same nodes after a run that converged makes no try at all, and after one star changes
// (reported by invalidate()) only the reported nodes are tried.
TEST(Smoother, NodeWhoseStarDidNotChangeIsNotTriedAgain) {
  TetCosts costs;
  TetMesh m = box_mesh_with_costs(6, 29, costs);
  SmoothingOptions options;
  options.sweeps = 1000;  // until no node moves
  options.remember_settled = true;
  Smoother s(m, costs, options);
  std::vector<int32_t> nodes, touched, star, changed;
  std::vector<uint8_t> visited;
  nodes = every_node(m);
  ASSERT_TRUE(s.run(nodes, touched));
  ASSERT_GT(s.stats().moves, 0);
  const int64_t tries = s.stats().attempts;
  const std::vector<double> settled_xyz = m.coordinates();

  touched.clear();
  ASSERT_TRUE(s.run(nodes, touched));
  EXPECT_EQ(s.stats().attempts, tries);
  EXPECT_GT(s.stats().skipped_settled, 0);
  EXPECT_TRUE(touched.empty());
  EXPECT_EQ(m.coordinates(), settled_xyz);

  // One star changes outside the smoother (as a flip would change it).
  const int32_t v = 3 * 49 + 3 * 7 + 3;
  ASSERT_TRUE(m.node_movable(v));
  m.node(v)[1] += 2e-3;
  m.tets_around_node(v, star, visited);
  changed.clear();
  for (int32_t t : star) {
    costs.refresh(m, t);
    changed.insert(changed.end(), m.tet(t), m.tet(t) + 4);
  }
  std::sort(changed.begin(), changed.end());
  changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
  s.invalidate(changed);
  const int64_t before = s.stats().attempts;
  s.set_sweeps(1);
  touched.clear();
  ASSERT_TRUE(s.run(nodes, touched));
  const int64_t retried = s.stats().attempts - before;
  EXPECT_GT(retried, 0);
  // The reported nodes, and in later colours of the sweep the neighbours of those that moved:
  // a small part of the free nodes, all of which the first run tried.
  int64_t free_nodes = 0;
  for (int32_t u = 0; u < m.node_count(); ++u) free_nodes += m.node_movable(u);
  EXPECT_LT(retried, free_nodes / 3);
  EXPECT_GE(tries, free_nodes);
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) ASSERT_EQ(costs.cost[t], costs.compute(m, t));
  EXPECT_TRUE(m.check().ok);
}

// A node's settled verdict goes when a neighbour moves, even in a run that leaves the node
// out: the next run, over every node but the one that moved, tries all its neighbours.
TEST(Smoother, NeighbourOfANodeMovedInAnotherRunIsTriedAgain) {
  TetCosts costs;
  TetMesh m = box_mesh_with_costs(6, 29, costs);
  SmoothingOptions options;
  options.sweeps = 1000;  // until no node moves: every node settled
  options.remember_settled = true;
  Smoother s(m, costs, options);
  std::vector<int32_t> nodes, touched, star;
  std::vector<uint8_t> visited;
  nodes = every_node(m);
  ASSERT_TRUE(s.run(nodes, touched));

  // One node pushed off its place and smoothed alone; only it is reported, so its
  // neighbours' verdicts go only through its move.
  const int32_t v = 3 * 49 + 3 * 7 + 3;
  ASSERT_TRUE(m.node_movable(v));
  m.node(v)[1] += 2e-2;
  m.tets_around_node(v, star, visited);
  for (int32_t t : star) costs.refresh(m, t);
  s.invalidate({v});
  s.set_sweeps(1);
  touched.clear();
  ASSERT_TRUE(s.run({v}, touched));
  ASSERT_EQ(s.moved_nodes(), std::vector<int32_t>{v});

  std::vector<int32_t> neighbours;
  for (int32_t t : star)
    for (int k = 0; k < 4; ++k)
      if (m.tet(t)[k] != v && m.node_movable(m.tet(t)[k])) neighbours.push_back(m.tet(t)[k]);
  std::sort(neighbours.begin(), neighbours.end());
  neighbours.erase(std::unique(neighbours.begin(), neighbours.end()), neighbours.end());
  ASSERT_FALSE(neighbours.empty());
  nodes.erase(std::find(nodes.begin(), nodes.end(), v));
  const int64_t before = s.stats().attempts;
  touched.clear();
  ASSERT_TRUE(s.run(nodes, touched));
  EXPECT_GE(s.stats().attempts - before, static_cast<int64_t>(neighbours.size()));
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) ASSERT_EQ(costs.cost[t], costs.compute(m, t));
  EXPECT_TRUE(m.check().ok);
}

// The stars are walked in parallel when a run takes many nodes, each moved node's star is
// marked for retry by the thread that moved it, and the colours move on the pool: none of
// it may change the result. Both objectives, every node (the parallel walk's case) and a
// few nodes (the serial walk's).
TEST(Smoother, SameResultForAnyThreadCount) {
  std::vector<double> xyz[3];
  int64_t moves[3] = {0, 0, 0}, tries[3] = {0, 0, 0};
  // The touched tets, in the order reported (written by the colours' parallel loops).
  std::vector<int32_t> touched_lists[3];
  for (int threads = 1; threads <= 3; ++threads) {
    TetCosts costs;
    TetMesh m = box_mesh_with_costs(7, 31, costs);
    SmoothingOptions options;
    options.sweeps = 3;
    options.remember_settled = true;
    options.threads = threads;
    Smoother s(m, costs, options);
    std::vector<int32_t> all, few, touched;
    for (int32_t v = 0; v < m.node_count(); ++v) all.push_back(v);
    for (int32_t v = 0; v < m.node_count(); v += 13) few.push_back(v);
    ASSERT_TRUE(s.run(all, touched));
    ASSERT_TRUE(s.run(few, touched));
    s.set_distribution(true, costs.max_cost(m));
    ASSERT_TRUE(s.run(all, touched));
    ASSERT_TRUE(s.run(few, touched));
    const int i = threads - 1;
    xyz[i] = m.coordinates();
    moves[i] = s.stats().moves;
    tries[i] = s.stats().attempts;
    touched_lists[i] = touched;
    for (int32_t t = 0; t < m.tet_slot_count(); ++t) ASSERT_EQ(costs.cost[t], costs.compute(m, t));
    EXPECT_TRUE(m.check().ok);
  }
  EXPECT_GT(moves[0], 0);
  for (int i = 1; i < 3; ++i) {
    EXPECT_EQ(moves[i], moves[0]);
    EXPECT_EQ(tries[i], tries[0]);
    EXPECT_EQ(xyz[i], xyz[0]);
    EXPECT_EQ(touched_lists[i], touched_lists[0]);
  }
  EXPECT_FALSE(touched_lists[0].empty());
}

// A run over a few nodes (at most an eighth of the mesh's, whose stars are walked serially)
// lists each node's earlier neighbours for the colouring on the pool's threads, each part into
// its own list: the moves, the positions and the touched tets must be those of one thread
// (which colours from the stars directly).
TEST(Smoother, FewNodesColouredOnThreadsGiveTheOneThreadResult) {
  std::vector<double> xyz[3];
  std::vector<int32_t> touched_lists[3];
  int64_t moves[3] = {0, 0, 0};
  for (int threads = 1; threads <= 3; ++threads) {
    TetCosts costs;
    TetMesh m = box_mesh_with_costs(13, 17, costs);
    const MeshSnapshot before = snapshot(m, quality::cost);
    SmoothingOptions options;
    options.sweeps = 2;
    options.threads = threads;
    Smoother s(m, costs, options);
    std::vector<int32_t> few, touched;
    for (int32_t v = 0; v < m.node_count(); v += 9) few.push_back(v);
    ASSERT_GE(few.size(), 192u);                        // over 3 * 64: three parts
    ASSERT_LE(few.size() * 8, size_t(m.node_count()));  // not the whole-mesh path
    ASSERT_TRUE(s.run(few, touched));
    ASSERT_TRUE(s.run(few, touched));
    const int i = threads - 1;
    xyz[i] = m.coordinates();
    touched_lists[i] = touched;
    moves[i] = s.stats().moves;
    for (int32_t t = 0; t < m.tet_slot_count(); ++t) ASSERT_EQ(costs.cost[t], costs.compute(m, t));
    EXPECT_EQ(compare_invariants(before, m, quality::cost), "") << threads;
  }
  EXPECT_GT(moves[0], 0);
  for (int i = 1; i < 3; ++i) {
    EXPECT_EQ(moves[i], moves[0]);
    EXPECT_EQ(xyz[i], xyz[0]);
    EXPECT_EQ(touched_lists[i], touched_lists[0]);
  }
}

// quality::cost itself, behind another address: the smoother then evaluates its trials through
// the pointer, not inline.
double cost_behind_pointer(const double* p0, const double* p1, const double* p2, const double* p3) {
  return quality::cost(p0, p1, p2, p3);
}

// With quality::cost the trials' costs are computed inline, one tet at a time or (where the
// CPU has AVX2) four at a time in vector lanes: the same values, so the same moves, positions
// and cached costs as through the pointer, for both objectives.
TEST(Smoother, InlineAndWideTrialCostsGiveTheSameMeshAsTheCostPointer) {
  constexpr int kVariants = 3;  // through the pointer, inline one at a time, inline wide
  std::vector<double> xyz[kVariants];
  std::vector<double> cached[kVariants];
  int64_t moves[kVariants] = {0, 0, 0};
  for (int variant = 0; variant < kVariants; ++variant) {
    TetCosts costs;
    TetMesh m =
        box_mesh_with_costs(6, 41, costs, 0.3, variant == 0 ? cost_behind_pointer : quality::cost);
    m.set_fixed_nodes({57, 58});
    const MeshSnapshot before = snapshot(m, quality::cost);
    SmoothingOptions options;
    options.sweeps = 4;
    options.wide_costs = variant == 2;
    Smoother s(m, costs, options);
    std::vector<int32_t> nodes, touched;
    nodes = every_node(m);
    ASSERT_TRUE(s.run(nodes, touched));
    s.set_distribution(true, costs.max_cost(m));
    ASSERT_TRUE(s.run(nodes, touched));
    EXPECT_GT(s.stats().distribution_moves, 0);
    EXPECT_EQ(compare_invariants(before, m, quality::cost), "");  // volumes, boundary, fixed
    EXPECT_LE(costs.max_cost(m), before.max_cost);
    for (int32_t t = 0; t < m.tet_slot_count(); ++t) ASSERT_EQ(costs.cost[t], costs.compute(m, t));
    xyz[variant] = m.coordinates();
    cached[variant] = costs.cost;
    moves[variant] = s.stats().moves;
  }
  EXPECT_GT(moves[0], 0);
  for (int variant = 1; variant < kVariants; ++variant) {
    EXPECT_EQ(moves[variant], moves[0]);
    ASSERT_EQ(xyz[variant].size(), xyz[0].size());
    EXPECT_EQ(std::memcmp(xyz[variant].data(), xyz[0].data(), xyz[0].size() * sizeof(double)), 0);
    EXPECT_EQ(cached[variant], cached[0]);
  }
}

TEST(Smoother, SeedSweepMovesNodesAndKeepsBoundary) {
  TetCosts costs;
  TetMesh m = box_mesh_with_costs(4, 2, costs, 0.2, quality::cost_seed);
  const std::vector<double> xyz = m.coordinates();
  std::vector<int32_t> tris, tags;
  m.boundary_faces(tris, tags);
  SmoothingOptions options;
  options.seed_mode = true;
  options.sweeps = 3;
  Smoother s(m, costs, options);
  std::vector<int32_t> nodes, touched;
  nodes = every_node(m);
  s.run(nodes, touched);
  EXPECT_GT(s.stats().moves, 0);
  std::vector<int32_t> tris_after, tags_after;
  m.boundary_faces(tris_after, tags_after);
  EXPECT_EQ(tris, tris_after);
  for (int32_t v = 0; v < m.node_count(); ++v)
    if (m.node_on_boundary(v)) {
      for (int k = 0; k < 3; ++k) EXPECT_EQ(m.node(v)[k], xyz[3 * v + k]);
    }
}

TEST(Smoother, CancelStopsBetweenSweeps) {
  TetCosts costs;
  TetMesh m = box_mesh_with_costs(3, 2, costs, 0.2);
  Smoother s(m, costs, SmoothingOptions{});
  std::vector<int32_t> nodes = {21, 22}, touched;
  EXPECT_FALSE(s.run(nodes, touched, [] { return true; }));
  EXPECT_EQ(s.stats().moves, 0);
}

}  // namespace
}  // namespace tetmesh
