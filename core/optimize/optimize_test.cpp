#include "optimize/optimize.hpp"

#include <gtest/gtest.h>

#include "common/status.hpp"
#include "mesh/mesh_builders.hpp"
#include "mesh/mesh_invariants.hpp"
#include "quality/quality.hpp"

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

TEST(Optimize, ZeroCyclesStillRunsFinalTopologyPass) {
  TetMesh m = jittered_box(4, 0.3, 8);
  OptimizeOptions o;
  o.cycles = 0;
  OptimizeReport r = optimize(m, o);
  EXPECT_EQ(r.node_moves, 0);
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
