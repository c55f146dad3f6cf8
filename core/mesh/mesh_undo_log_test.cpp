#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "adapt/local_cycle.hpp"
#include "insertion/insertion.hpp"
#include "mesh/mesh_builders.hpp"
#include "mesh/mesh_test_util.hpp"
#include "mesh/tet_mesh.hpp"
#include "quality/quality.hpp"
#include "quality/tet_costs.hpp"

namespace tetmesh {
namespace {

// A jittered grid with dead slots in its free list (a tet split at its centroid and merged
// back), so that a rollback must give back the free list's entries in their order.
TetMesh grid_with_dead_slots() {
  const MeshArrays a = structured_box_mesh(4, 4, 4, 0.2, 3);
  TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
  for (int32_t t : {50, 120}) split_and_merge_back(m, t);
  return m;
}

TetCosts costs_of(const TetMesh& m) {
  TetCosts c;
  c.cost_fn = quality::cost;
  c.refresh_all(m);
  return c;
}

// A try as the apex stage makes one: a point inserted by Bowyer-Watson near a boundary face,
// then the local cycle (flips and smoothing) around it. Returns the cycle's report.
adapt::LocalCycleReport insert_and_cycle(TetMesh& m, TetCosts& costs, const double p[3]) {
  const int32_t node = m.add_nodes(p, 1);
  PointInserter inserter(m);
  EXPECT_EQ(inserter.insert_bowyer_watson(node).status, InsertStatus::kInserted);
  std::vector<int32_t> star;
  m.tets_around_node(node, star);
  for (int32_t s : star) costs.refresh(m, s);
  adapt::LocalCycleOptions options;
  options.threshold = 0.05;  // flip and smooth nearly everything in the region
  options.distribution_rounds = 2;
  return adapt::local_cycle(m, costs, {node}, options);
}

TEST(TetMeshUndoLog, RollbackAfterInsertionFlipsAndSmoothingGivesBackEveryArray) {
  TetMesh m = grid_with_dead_slots();
  ASSERT_TRUE(m.check().ok) << m.check().message;
  ASSERT_LT(m.live_tet_count(), m.tet_slot_count());
  const TetMesh before = m;
  TetCosts costs = costs_of(m);
  TetMeshUndoLog log;
  for (int attempt = 0; attempt < 2; ++attempt) {  // the second reuses the log's buffers
    m.start_undo_log(log);
    const double p[3] = {1.1 + 0.7 * attempt, 0.3, 0.12};
    const adapt::LocalCycleReport r = insert_and_cycle(m, costs, p);
    EXPECT_GT(r.flips, 0);
    EXPECT_GT(r.node_moves, 0);
    ASSERT_TRUE(m.check().ok) << m.check().message;
    EXPECT_FALSE(m.same_arrays(before));
    EXPECT_FALSE(log.written_tet_slots().empty());
    EXPECT_EQ(log.start_node_count(), before.node_count());
    m.rollback_undo_log();
    EXPECT_FALSE(m.logging_undo());
    EXPECT_TRUE(m.same_arrays(before)) << "attempt " << attempt;
    costs = costs_of(m);
  }
}

TEST(TetMeshUndoLog, StopKeepsTheChangesAndNamesTheWrittenNodesAndSlots) {
  TetMesh m = grid_with_dead_slots();
  TetCosts costs = costs_of(m);
  const std::vector<double> xyz = m.coordinates();
  const int32_t slots = m.tet_slot_count();
  TetMeshUndoLog log;
  m.start_undo_log(log);
  const double p[3] = {2.2, 1.4, 0.1};
  insert_and_cycle(m, costs, p);
  m.stop_undo_log();
  const TetMesh kept = m;
  EXPECT_TRUE(m.check().ok) << m.check().message;
  EXPECT_EQ(m.node_count(), static_cast<int32_t>(xyz.size() / 3) + 1);
  // Every node that moved is named, and every slot whose nodes changed.
  std::vector<uint8_t> named_node(xyz.size() / 3, 0), named_slot(slots, 0);
  for (int32_t v : log.written_nodes()) named_node[v] = 1;
  for (int32_t t : log.written_tet_slots()) named_slot[t] = 1;
  int moved = 0;
  for (size_t v = 0; v < named_node.size(); ++v)
    if (m.node(static_cast<int32_t>(v))[0] != xyz[3 * v] ||
        m.node(static_cast<int32_t>(v))[1] != xyz[3 * v + 1] ||
        m.node(static_cast<int32_t>(v))[2] != xyz[3 * v + 2]) {
      ++moved;
      EXPECT_TRUE(named_node[v]) << "node " << v;
    }
  EXPECT_GT(moved, 0);
  const TetMesh start = grid_with_dead_slots();
  for (int32_t t = 0; t < slots; ++t) {
    if (m.tet_alive(t) != start.tet_alive(t) ||
        (m.tet_alive(t) && !std::equal(m.tet(t), m.tet(t) + 4, start.tet(t)))) {
      EXPECT_TRUE(named_slot[t]) << "slot " << t;
    }
  }
  // The changes stay: a later rollback has nothing to undo.
  m.start_undo_log(log);
  m.rollback_undo_log();
  EXPECT_TRUE(m.same_arrays(kept));
}

TEST(TetMeshUndoLog, WholeArrayMutatorsAreRefusedWhileLogging) {
  TetMesh m = grid_with_dead_slots();
  TetMeshUndoLog log;
  m.start_undo_log(log);
  EXPECT_EQ(status_of([&] { m.compact(); }), Status::kInternal);
  EXPECT_EQ(status_of([&] { m.compact_spatially(); }), Status::kInternal);
  EXPECT_EQ(status_of([&] { m.reset_tet_origins(); }), Status::kInternal);
  EXPECT_EQ(status_of([&] { m.set_fixed_nodes({1}); }), Status::kInternal);
  EXPECT_EQ(status_of([&] { m.start_undo_log(log); }), Status::kInternal);
  EXPECT_TRUE(m.logging_undo());
  m.rollback_undo_log();
  EXPECT_EQ(status_of([&] { m.rollback_undo_log(); }), Status::kInternal);
  EXPECT_EQ(status_of([&] { m.stop_undo_log(); }), Status::kInternal);
}

TEST(TetMeshUndoLog, ACopyOfALoggingMeshDoesNotLog) {
  TetMesh m = grid_with_dead_slots();
  TetMeshUndoLog log;
  m.start_undo_log(log);
  TetMesh copy = m;
  EXPECT_TRUE(m.logging_undo());
  EXPECT_FALSE(copy.logging_undo());
  copy.node(5)[0] += 0.01;  // not m's change: m's log stays empty
  EXPECT_TRUE(log.written_nodes().empty());
  m.node(5)[0] += 0.02;
  EXPECT_EQ(log.written_nodes(), std::vector<int32_t>{5});
  m.rollback_undo_log();
  EXPECT_TRUE(m.same_arrays(grid_with_dead_slots()));
}

}  // namespace
}  // namespace tetmesh
