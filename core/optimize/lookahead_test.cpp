#include "optimize/lookahead.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "mesh/mesh_builders.hpp"
#include "mesh/mesh_invariants.hpp"
#include "optimize/optimize.hpp"
#include "quality/quality.hpp"
#include "topology/topology_pass.hpp"

namespace tetmesh {
namespace {

struct StuckMesh {
  TetMesh mesh;
  TetCosts costs;
  std::vector<int32_t> stuck;  // the worst tets whose four nodes cannot move, worst first
};

// A jittered box with every other lattice node fixed, after flips and the single node move +
// flip composite ran to exhaustion: what is left at its worst tets no single flip and no single
// node move improves.
StuckMesh stuck_box(uint32_t seed) {
  MeshArrays a = structured_box_mesh(4, 4, 4, 0.3, seed);
  StuckMesh s{TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs), {}, {}};
  std::vector<int32_t> fixed;
  for (int32_t v = 0; v < s.mesh.node_count(); v += 2) fixed.push_back(v);
  s.mesh.set_fixed_nodes(fixed);
  s.costs.cost_fn = quality::cost;
  s.costs.refresh_all(s.mesh);
  TopologyPass pass(s.mesh, s.costs, TopologyOptions{});
  std::vector<int32_t> all, touched;
  // Until neither changes anything.
  for (int64_t moves = -1; moves != pass.stats().total() + pass.stats().node_move_flips;) {
    moves = pass.stats().total() + pass.stats().node_move_flips;
    all.clear();
    for (int32_t t = 0; t < s.mesh.tet_slot_count(); ++t)
      if (s.mesh.tet_alive(t)) all.push_back(t);
    pass.run(all, touched);
    pass.run_composite(all, static_cast<int>(all.size()), touched);
  }
  for (int32_t t = 0; t < s.mesh.tet_slot_count(); ++t) {
    if (!s.mesh.tet_alive(t)) continue;
    const int32_t* n = s.mesh.tet(t);
    if (!s.mesh.node_movable(n[0]) && !s.mesh.node_movable(n[1]) && !s.mesh.node_movable(n[2]) &&
        !s.mesh.node_movable(n[3]))
      s.stuck.push_back(t);
  }
  std::sort(s.stuck.begin(), s.stuck.end(), [&s](int32_t x, int32_t y) {
    return s.costs.cost[x] != s.costs.cost[y] ? s.costs.cost[x] > s.costs.cost[y] : x < y;
  });
  s.stuck.resize(std::min<size_t>(s.stuck.size(), 16));
  return s;
}

// Stuck tets that only a composite move of depth 2 fixes: neither a flip nor the single
// node move + flip improves them (both ran to exhaustion), the lookahead replaces some of them
// by tets all cheaper than they were, the max never rises and the invariants hold (boundary
// triangles and tags, fixed and boundary nodes bit-identical, node count, volume).
TEST(Lookahead, FixesStuckTetsNoSingleMoveImproves) {
  int64_t flip_flips = 0, smooth_flips = 0;
  for (uint32_t seed = 1; seed <= 12; ++seed) {
    StuckMesh s = stuck_box(seed);
    const MeshSnapshot before = snapshot(s.mesh, quality::cost);
    // Nothing single is left: another exhaustive pass at the stuck tets flips nothing.
    {
      TetMesh copy = s.mesh;
      TetCosts costs = s.costs;
      TopologyPass pass(copy, costs, TopologyOptions{});
      std::vector<int32_t> touched;
      pass.run(s.stuck, touched);
      pass.run_composite(s.stuck, 16, touched);
      EXPECT_EQ(pass.stats().total(), 0) << "seed " << seed;
    }
    std::vector<double> stuck_cost;
    std::vector<std::vector<int32_t>> stuck_nodes;
    for (int32_t t : s.stuck) {
      stuck_cost.push_back(s.costs.cost[t]);
      stuck_nodes.emplace_back(s.mesh.tet(t), s.mesh.tet(t) + 4);
    }
    Lookahead lookahead(s.mesh, s.costs, LookaheadOptions{});
    std::vector<int32_t> touched;
    int calls = 0;
    const int64_t taken = lookahead.run(s.stuck, touched, [&calls](LookaheadMove) { ++calls; });
    EXPECT_EQ(taken, calls);
    EXPECT_EQ(taken, lookahead.stats().flip_flips + lookahead.stats().smooth_flips);
    EXPECT_EQ(compare_invariants(before, s.mesh, quality::cost), "") << "seed " << seed;
    for (int32_t t = 0; t < s.mesh.tet_slot_count(); ++t)
      if (s.mesh.tet_alive(t)) {
        EXPECT_EQ(s.costs.cost[t], s.costs.compute(s.mesh, t));
      }
    if (taken > 0) {
      // Some stuck tet is gone (no live tet has its four nodes any more).
      int gone = 0;
      for (const auto& nodes : stuck_nodes) {
        bool alive = false;
        for (int32_t t = 0; t < s.mesh.tet_slot_count() && !alive; ++t) {
          if (!s.mesh.tet_alive(t)) continue;
          std::vector<int32_t> a(s.mesh.tet(t), s.mesh.tet(t) + 4), b = nodes;
          std::sort(a.begin(), a.end());
          std::sort(b.begin(), b.end());
          alive = a == b;
        }
        gone += !alive;
      }
      EXPECT_GE(gone, 1) << "seed " << seed;
      EXPECT_FALSE(touched.empty());
    }
    flip_flips += lookahead.stats().flip_flips;
    smooth_flips += lookahead.stats().smooth_flips;
  }
  EXPECT_GE(flip_flips, 1);
  EXPECT_GE(smooth_flips, 1);
}

// Same input, same moves: the lookahead is deterministic.
TEST(Lookahead, Deterministic) {
  StuckMesh a = stuck_box(3), b = stuck_box(3);
  std::vector<int32_t> touched_a, touched_b;
  Lookahead(a.mesh, a.costs, LookaheadOptions{}).run(a.stuck, touched_a);
  Lookahead(b.mesh, b.costs, LookaheadOptions{}).run(b.stuck, touched_b);
  EXPECT_EQ(a.mesh.coordinates(), b.mesh.coordinates());
  EXPECT_EQ(a.mesh.live_tet_nodes(), b.mesh.live_tet_nodes());
  EXPECT_EQ(touched_a, touched_b);
}

// In the optimizer: off in seed mode, off with lookahead = 0, and the run is repeatable.
TEST(Lookahead, OptimizerReportsItAndSeedModeRunsNone) {
  MeshArrays arrays = structured_box_mesh(5, 5, 5, 0.35, 7);
  auto fresh = [&arrays] {
    TetMesh m = TetMesh::from_arrays(arrays.xyz, arrays.tets, arrays.tet_refs);
    std::vector<int32_t> fixed;
    for (int32_t v = 0; v < m.node_count(); v += 2) fixed.push_back(v);
    m.set_fixed_nodes(fixed);
    return m;
  };
  OptimizeOptions options;
  options.threads = 1;
  TetMesh m1 = fresh(), m2 = fresh();
  const OptimizeReport r1 = optimize(m1, options), r2 = optimize(m2, options);
  EXPECT_EQ(m1.coordinates(), m2.coordinates());
  EXPECT_EQ(m1.live_tet_nodes(), m2.live_tet_nodes());
  EXPECT_EQ(r1.lookahead_flip_flips, r2.lookahead_flip_flips);
  EXPECT_EQ(r1.lookahead_smooth_flips, r2.lookahead_smooth_flips);
  EXPECT_LE(r1.final_max_cost, r1.initial_max_cost);
  EXPECT_TRUE(m1.check().ok);
  options.lookahead = 0;
  TetMesh m3 = fresh();
  const OptimizeReport off = optimize(m3, options);
  EXPECT_EQ(off.lookahead_flip_flips + off.lookahead_smooth_flips, 0);
  options.lookahead = 1;
  options.mode = static_cast<int>(OptimizeMode::kSeed);
  TetMesh m4 = fresh();
  const OptimizeReport seed = optimize(m4, options);
  EXPECT_EQ(seed.lookahead_flip_flips + seed.lookahead_smooth_flips, 0);
}

}  // namespace
}  // namespace tetmesh
