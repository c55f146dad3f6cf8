// The failed-search cache of the batched topology pass on several threads
// (TopologyPass::run_batched): which thread searches which tet depends on timing, so neither
// the mesh nor the cache's decisions may. A batch's search only reads the edge-failure table
// and its failures are added after it in batch order: the same searches are skipped on any
// thread count (with a table per thread, 1 thread skipped 599k removals on the 150k sphere
// and 2 threads 439k, and a skip could decide a removal within rounding of its bound).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "quality/costed_box_test_util.hpp"
#include "smoothing/worker_pool.hpp"
#include "topology/topology_pass.hpp"

namespace tetmesh {
namespace {

// The cache is a shortcut only: with it on and off, batched passes on 1 and 2 threads make the
// same mesh through runs separated by reported node moves.
TEST(TopologyPassCache, OnAndOffAndAnyThreadCountGiveTheSameMesh) {
  std::vector<int32_t> reference;
  int64_t reused_on_one_thread = -1;
  for (int threads : {1, 2, 3}) {
    for (bool cache : {true, false}) {
      TetCosts costs;
      TetMesh m = box_mesh_with_costs(8, 5, costs);
      TopologyOptions options;
      options.batch = 64;
      options.keep_verdicts = true;
      options.cache_failed_searches = cache;
      WorkerPool pool(threads);
      TopologyPass pass(m, costs, options);
      pass.set_pool(&pool);
      std::vector<int32_t> all, touched;
      for (int round = 0; round < 3; ++round) {
        all.clear();
        for (int32_t t = 0; t < m.tet_slot_count(); ++t)
          if (m.tet_alive(t)) all.push_back(t);
        ASSERT_TRUE(pass.run(all, touched));
        // Every third movable node nudged, the moves reported as the smoother reports them.
        std::vector<int32_t> moved, star;
        for (int32_t v = round; v < m.node_count(); v += 3) {
          if (!m.node_movable(v) || m.node_tet(v) < 0) continue;
          m.node(v)[round % 3] += 1e-3;
          m.tets_around_node(v, star);
          for (int32_t t : star) costs.refresh(m, t);
          moved.insert(moved.end(), star.begin(), star.end());
        }
        pass.invalidate_moved(moved);
      }
      EXPECT_GT(pass.stats().total(), 0);
      EXPECT_EQ(pass.stats().edge_failures_reused > 0, cache);
      if (cache && threads == 1) reused_on_one_thread = pass.stats().edge_failures_reused;
      if (cache && threads > 1) {
        EXPECT_EQ(pass.stats().edge_failures_reused, reused_on_one_thread)
            << threads << " threads skip other searches than 1";
      }
      EXPECT_TRUE(m.check().ok) << m.check().message;
      if (reference.empty())
        reference = m.live_tet_nodes();
      else
        EXPECT_EQ(m.live_tet_nodes(), reference) << threads << " threads, cache " << cache;
    }
  }
}

}  // namespace
}  // namespace tetmesh
