#include "optimize/optimize.hpp"

#include <gtest/gtest.h>

#include "common/status.hpp"
#include "mesh/mesh_builders.hpp"
#include "mesh/mesh_invariants.hpp"
#include "quality/quality.hpp"
#include "quality/statistics.hpp"

namespace tetmesh {
namespace {

TetMesh jittered_box(int n, double jitter, uint32_t seed) {
  MeshArrays a = structured_box_mesh(n, n, n, jitter, seed);
  return TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
}

TEST(Optimize, DefaultModeImprovesAndKeepsEveryInvariant) {
  TetMesh m = jittered_box(6, 0.22, 4);
  m.set_fixed_nodes({100, 101});
  const MeshSnapshot before = snapshot(m, quality::cost);
  OptimizeReport r = optimize(m, OptimizeOptions{});
  EXPECT_EQ(compare_invariants(before, m, quality::cost), "");
  EXPECT_LT(r.final_max_cost, r.initial_max_cost);
  EXPECT_DOUBLE_EQ(r.initial_max_cost, before.max_cost);
  EXPECT_GT(r.flips_2_3 + r.flips_3_2 + r.flips_4_4 + r.edge_removals, 0);
  EXPECT_GT(r.node_moves, 0);
  EXPECT_GE(r.cycles_run, 1);
  EXPECT_EQ(m.live_tet_count(), m.tet_slot_count());  // compacted
}

TEST(Optimize, SeedModeRunsAndIsNeverWorse) {
  TetMesh m = jittered_box(5, 0.3, 9);
  const MeshSnapshot before = snapshot(m, quality::cost_seed);
  OptimizeOptions o;
  o.mode = static_cast<int>(OptimizeMode::kSeed);
  OptimizeReport r = optimize(m, o);
  EXPECT_EQ(compare_invariants(before, m, quality::cost_seed), "");
  EXPECT_LE(r.final_max_cost, r.initial_max_cost);
}

TEST(Optimize, CancelFromProgressLeavesValidMeshNoWorse) {
  TetMesh m = jittered_box(6, 0.3, 5);
  const MeshSnapshot before = snapshot(m, quality::cost);
  int calls = 0;
  OptimizeReport r = optimize(m, OptimizeOptions{}, [&](const ProgressInfo& info) {
    EXPECT_GE(info.fraction, 0.0);
    EXPECT_LE(info.fraction, 1.0);
    return ++calls >= 2;
  });
  EXPECT_EQ(r.stop_reason, StopReason::kCancelled);
  EXPECT_EQ(compare_invariants(before, m, quality::cost), "");
}

TEST(Optimize, SameInputGivesBitIdenticalOutput) {
  TetMesh a = jittered_box(5, 0.3, 6), b = jittered_box(5, 0.3, 6);
  optimize(a, OptimizeOptions{});
  optimize(b, OptimizeOptions{});
  EXPECT_EQ(a.coordinates(), b.coordinates());
  EXPECT_EQ(a.live_tet_nodes(), b.live_tet_nodes());
}

quality::MeshQuality quality_of(const TetMesh& m) {
  const std::vector<int32_t> tets = m.live_tet_nodes();
  return quality::mesh_quality(m.coordinates().data(), m.node_count(), tets.data(),
                               static_cast<int64_t>(tets.size() / 4));
}

TEST(Optimize, LexicographicStageHoldsTheMaxAndImprovesTheMiddle) {
  TetMesh m = jittered_box(6, 0.3, 11);
  m.set_fixed_nodes({100, 101});
  const MeshSnapshot before = snapshot(m, quality::cost);
  const quality::MeshQuality in = quality_of(m);
  OptimizeOptions max_only;
  max_only.objective = static_cast<int>(OptimizeObjective::kMaxOnly);
  TetMesh reference = m;
  const OptimizeReport rm = optimize(reference, max_only);
  const OptimizeReport r = optimize(m, OptimizeOptions{});
  EXPECT_EQ(compare_invariants(before, m, quality::cost), "");
  EXPECT_EQ(r.distribution_fallback, 0);
  EXPECT_GT(r.distribution_moves, 0);
  // The max stage is the same run in both, and the second stage never raises the max.
  EXPECT_LE(r.final_max_cost, rm.final_max_cost);
  const quality::MeshQuality out = quality_of(m);
  EXPECT_LT(out.wcn.median, in.wcn.median);
  EXPECT_LT(out.wcn.p80, in.wcn.p80);
  EXPECT_GE(out.min_dihedral_deg, in.min_dihedral_deg);
  EXPECT_LE(r.final_median_wcn, rm.final_median_wcn);
  EXPECT_DOUBLE_EQ(r.final_median_wcn, out.wcn.median);
  EXPECT_DOUBLE_EQ(r.final_p80_wcn, out.wcn.p80);
  EXPECT_DOUBLE_EQ(r.final_min_dihedral_deg, out.min_dihedral_deg);
  EXPECT_DOUBLE_EQ(r.initial_median_wcn, in.wcn.median);
  EXPECT_EQ(rm.distribution_moves, 0);
}

// A regular lattice (every tet the same shape, so the median is the lattice's own WCN) with a
// few interior nodes pushed far off: the max stage repairs them, the smoothing that follows
// moves lattice nodes too, and no round brings the median back to the lattice's. The rounds
// must stop once the median is out of reach at their rate, well before the last of ten (a
// generated S09 mesh ran all ten: its fourth to tenth took 60 s for a median gain of 0.0008).
TEST(Optimize, DistributionRoundsStopWhenTheInputMedianIsOutOfReach) {
  MeshArrays a = structured_box_mesh(8, 8, 8, 0.0);
  for (int v : {3 * 81 + 3 * 9 + 3, 5 * 81 + 4 * 9 + 3, 4 * 81 + 5 * 9 + 5, 3 * 81 + 5 * 9 + 4}) {
    a.xyz[3 * v + 0] += 0.35;
    a.xyz[3 * v + 1] -= 0.3;
    a.xyz[3 * v + 2] += 0.25;
  }
  TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
  const MeshSnapshot before = snapshot(m, quality::cost);
  const quality::MeshQuality in = quality_of(m);
  const OptimizeReport r = optimize(m, OptimizeOptions{});
  EXPECT_EQ(compare_invariants(before, m, quality::cost), "");
  EXPECT_LT(r.final_max_cost, r.initial_max_cost);
  const quality::MeshQuality out = quality_of(m);
  EXPECT_GT(out.wcn.median, in.wcn.median);
  EXPECT_EQ(r.distribution_fallback, 2);  // the max is lower: kept
  EXPECT_TRUE(r.distribution_out_of_reach);
  EXPECT_GE(r.distribution_rounds, 2);
  EXPECT_LT(r.distribution_rounds, 10);
}

// Smoothing runs colour by colour on `threads` threads of a worker pool: the result must not
// depend on the count nor on the run (2 threads twice), bit for bit.
TEST(Optimize, ResultIsBitIdenticalForAnyThreadCount) {
  std::vector<double> xyz;
  std::vector<int32_t> tets;
  OptimizeReport first;
  for (int threads : {1, 2, 3, 4, 2}) {
    TetMesh m = jittered_box(14, 0.24, 12);
    const MeshSnapshot before = snapshot(m, quality::cost);
    OptimizeOptions o;
    o.cycles = 3;
    o.threads = threads;
    const OptimizeReport r = optimize(m, o);
    EXPECT_EQ(compare_invariants(before, m, quality::cost), "") << threads << " threads";
    if (threads == 1) {
      xyz = m.coordinates();
      tets = m.live_tet_nodes();
      first = r;
      EXPECT_GT(r.node_moves, 1000);
      continue;
    }
    EXPECT_EQ(m.coordinates(), xyz) << threads << " threads";
    EXPECT_EQ(m.live_tet_nodes(), tets) << threads << " threads";
    EXPECT_EQ(r.node_moves, first.node_moves);
    EXPECT_EQ(r.distribution_moves, first.distribution_moves);
    EXPECT_EQ(r.final_max_cost, first.final_max_cost);
    EXPECT_EQ(r.final_median_wcn, first.final_median_wcn);
  }
}

// Cell data of the caller must survive an optimize: tets no flip replaced keep their relative
// order (the optimizer works in a spatial order inside) and name their source tet.
TEST(Optimize, RunThatChangesNothingKeepsTetOrderAndIdentityOrigins) {
  TetMesh m = jittered_box(5, 0.0, 1);
  std::vector<int32_t> all(m.node_count());
  for (int32_t v = 0; v < m.node_count(); ++v) all[v] = v;
  m.set_fixed_nodes(all);
  const std::vector<int32_t> tets_before = m.live_tet_nodes();
  OptimizeOptions o;
  o.tolerance = 0.1;  // no flip of the congruent grid tets gains that much
  const OptimizeReport r = optimize(m, o);
  ASSERT_EQ(r.flips_2_3 + r.flips_3_2 + r.flips_4_4 + r.edge_removals + r.boundary_flips, 0);
  ASSERT_EQ(r.node_moves, 0);
  EXPECT_EQ(m.live_tet_nodes(), tets_before);
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) EXPECT_EQ(m.tet_origin(t), t);
}

TEST(Optimize, TetsUntouchedByFlipsKeepTheirRelativeOrderAndSourceTet) {
  TetMesh m = jittered_box(6, 0.3, 21);
  const std::vector<int32_t> tets_before = m.live_tet_nodes();
  const OptimizeReport r = optimize(m, OptimizeOptions{});
  ASSERT_GT(r.flips_2_3 + r.flips_3_2 + r.flips_4_4 + r.edge_removals, 0);
  int32_t previous = -1, kept = 0;
  bool new_seen = false;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) {
    const int32_t o = m.tet_origin(t);
    if (o < 0) {
      new_seen = true;
      continue;
    }
    ++kept;
    EXPECT_FALSE(new_seen) << "kept tet " << t << " after a new one";
    EXPECT_GT(o, previous) << "tet " << t;
    previous = o;
    for (int k = 0; k < 4; ++k) EXPECT_EQ(m.tet(t)[k], tets_before[4 * o + k]) << "tet " << t;
  }
  EXPECT_TRUE(new_seen);
  EXPECT_GT(kept, 0);
  EXPECT_LT(kept, m.tet_slot_count());
}

TEST(Optimize, ZeroCyclesStillRunsFinalTopologyPass) {
  TetMesh m = jittered_box(4, 0.3, 8);
  OptimizeOptions o;
  o.cycles = 0;
  OptimizeReport r = optimize(m, o);
  EXPECT_EQ(r.node_moves, r.distribution_moves);  // only the lexicographic stage moves nodes
  o.objective = static_cast<int>(OptimizeObjective::kMaxOnly);
  TetMesh max_only = jittered_box(4, 0.3, 8);
  EXPECT_EQ(optimize(max_only, o).node_moves, 0);
  EXPECT_LE(r.final_max_cost, r.initial_max_cost);
}

TEST(Optimize, LogsOnlyToTheGivenCallback) {
  TetMesh m = jittered_box(4, 0.2, 3);
  std::vector<std::pair<LogLevel, std::string>> messages;
  optimize(m, OptimizeOptions{}, {}, [&](LogLevel level, const std::string& text) {
    messages.push_back({level, text});
  });
  ASSERT_GE(messages.size(), 2u);
  EXPECT_EQ(messages.front().first, LogLevel::kInfo);
  EXPECT_NE(messages.front().second.find("tets"), std::string::npos);
  EXPECT_NE(messages.back().second.find("stopped"), std::string::npos);
  bool cycle_line = false;
  for (const auto& m : messages)
    cycle_line |= m.first == LogLevel::kDebug && m.second.rfind("cycle ", 0) == 0;
  EXPECT_TRUE(cycle_line);
}

TEST(OptimizeOptions, KeysHaveBoundsAndUnknownKeysAreRejected) {
  OptimizeOptions o;
  set_option(o, "cycles", 3);
  EXPECT_EQ(o.cycles, 3);
  set_option(o, "beta", 0.25);
  EXPECT_DOUBLE_EQ(get_option(o, "beta"), 0.25);
  EXPECT_THROW(set_option(o, "cycles", -1), Error);
  EXPECT_THROW(set_option(o, "cycles", 2.5), Error);
  EXPECT_THROW(set_option(o, "threshold", 1.5), Error);
  EXPECT_THROW(set_option(o, "no_such_key", 1), Error);
  EXPECT_EQ(o.cycles, 3);  // unchanged by the failed calls
  int count = 0;
  const OptionSpec* specs = option_specs(&count);
  EXPECT_GE(count, 8);
  OptimizeOptions defaults;
  for (int i = 0; i < count; ++i)
    EXPECT_EQ(get_option(defaults, specs[i].key), specs[i].default_value) << specs[i].key;
}

}  // namespace
}  // namespace tetmesh
