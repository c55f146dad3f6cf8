// Worst-first topological optimization (seed §2.2.3): pop the worst candidate tet, try its
// 4 face flips (2-3) and 6 edge removals (3-2, 4-4, rings of 5+ tets; boundary 2-2 and
// boundary edge flips when allowed), take the one that lowers the local max cost the most,
// push the new tets. A flip is taken only if the max cost of the new tets is below the max
// cost of the tets it replaces by more than the tolerance, and every new tet is valid.
#pragma once

#include <cstdint>
#include <functional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "mesh/tet_mesh.hpp"
#include "quality/tet_costs.hpp"
#include "topology/multi_face_removal.hpp"
#include "topology/ring_triangulation.hpp"

namespace tetmesh {
class WorkerPool;
}

namespace tetmesh {

struct TopologyOptions {
  double tolerance = 1e-6;
  int max_ring = 12;
  bool boundary_flips = false;
  // A boundary flip needs its two triangles coplanar: exactly as computed (0), or with
  // |det(b - a, r0 - a, rm - a)| at most this times |b - a| |r0 - a| |rm - a|. Adapt's surface
  // nodes are midpoints of chords of planar facets, coplanar only up to rounding.
  double boundary_flatness = 0;
  bool seed_ring_triangulation = false;  // ear clipping + 4-4 swaps instead of the optimal DP
  bool skip_checked = true;              // the seed's flags: skip flips already found useless
  bool requeue_unflagged = true;         // a tet un-flagged by a flip is examined again (the
                                         // seed only un-flags it)
  // Multi-face removal (multi_face_removal.hpp) from each face of a popped tet, with the
  // sandwiched triangles at most this many steps from that face; below 2 it is off (depth 1
  // is the 2-3 flip, tried anyway).
  int multi_face_depth = 3;
  // Keep the "no useful flip" verdicts from one run to the next instead of clearing them at
  // the start of each run: a tet's verdict depends only on the tets sharing an edge with it,
  // so it stands until a node of one of those moves or a flip replaces one. The caller must
  // report every node move made outside the pass through invalidate_moved().
  bool keep_verdicts = false;
  // Tets popped per batch of run(): their flips are found in parallel against the mesh as it
  // is at the start of the batch, then applied one by one in pop order, a tet whose
  // neighbourhood an earlier flip of the batch changed being searched again first. The
  // batches depend on this count only, so the result is the same for any thread count.
  // 0: one tet at a time (the seed's order).
  int batch = 0;
  // Remember the face flips, edge removals and multi-face removals of each tet that failed,
  // and skip them while what they read is unchanged (see TopologyPass::known_failures). The
  // result is the same either way; off only to test that.
  bool cache_failed_searches = true;
};

struct TopologyStats {
  int64_t flips_2_3 = 0, flips_3_2 = 0, flips_4_4 = 0, edge_removals = 0, boundary_flips = 0;
  // Composite moves (counted apart, their flips also above): a free node near a stuck tet
  // moved so that a flip of the tet opens up.
  int64_t node_move_flips = 0;
  int64_t multi_face_removals = 0;  // of 3 and more triangles
  // Edge removals not searched because another tet of the ring had just failed the same one
  // (TopologyPass::edge_known_to_fail).
  int64_t edge_failures_reused = 0;
  int64_t total() const {
    return flips_2_3 + flips_3_2 + flips_4_4 + edge_removals + boundary_flips + multi_face_removals;
  }
};

class TopologyPass {
 public:
  TopologyPass(TetMesh& mesh, TetCosts& costs, const TopologyOptions& options);

  // Makes the pass behave as a new one on the same mesh and costs with `options` (the same
  // results), keeping its per-slot and per-node arrays: a caller running many short passes
  // (local_cycle) then pays for what they touch, not for a fill of every slot each time.
  // The mesh may have changed in any way since the last run.
  void reset(const TopologyOptions& options);

  // Runs until no candidate is left. Nodes of every flipped cavity are appended to
  // touched_nodes (may repeat). `cancel` is polled every few hundred pops; returns false if
  // cancelled (the mesh is valid either way).
  bool run(const std::vector<int32_t>& candidates, std::vector<int32_t>& touched_nodes,
           const std::function<bool()>& cancel = {});

  // Composite moves at the tets of `stuck` (worst first) that no single flip improves: for
  // each free node in the stars of the tet's nodes, a pattern search over its position for
  // one where some flip of the tet lowers the local max; the move and the flip are taken
  // together only if every tet they change ends below the stuck tet's cost (never worse for
  // the max). At most `budget` tets are tried. Returns the number of composite moves.
  int64_t run_composite(const std::vector<int32_t>& stuck, int budget,
                        std::vector<int32_t>& touched_nodes);

  const TopologyStats& stats() const { return stats_; }

  // Threads for the batches of run() (see TopologyOptions::batch); null or size 1: the
  // calling thread does all. The pool must outlive the pass's runs.
  void set_pool(WorkerPool* pool) { pool_ = pool; }
  // Tets of the batches searched again because an earlier flip of their batch changed their
  // neighbourhood (batch > 0).
  int64_t reexamined() const { return reexamined_; }

  // With keep_verdicts: `moved_tets` are the tets a node of which moved since the last run
  // (the smoother's touched tets). Every verdict that may depend on them is dropped: the
  // tets with two nodes in one of them (all the tets sharing an edge with one, and a few
  // more).
  void invalidate_moved(const std::vector<int32_t>& moved_tets);
  // With keep_verdicts: `nodes` hold the nodes of every tet changed outside the pass
  // otherwise than by the reported node moves (the lookahead's flips and moves). Their stars
  // are taken as moved (invalidate_moved): the verdicts and the cached failed searches that
  // may depend on them are dropped, including those of slots the outside flips reused.
  void note_changed_nodes(const std::vector<int32_t>& nodes);
  // The searches of t known to fail, skipped at its next search (bits as in known_failures).
  uint32_t cached_failures(int32_t t) const { return known_failures(t); }

 private:
  struct Candidate {
    double max_cost;  // of the new tets
    std::vector<int32_t> old_tets;
    std::vector<int32_t> new_nodes;  // 4 per new tet
    int32_t unmatched_tag;           // kInteriorFace unless a boundary flip
    int kind;  // 0: 2-3, 1: 3-2, 2: 4-4, 3: ring >= 5, 4: boundary, 5: multi-face removal
  };
  struct HeapEntry {
    double cost;
    int32_t tet;
    uint32_t stamp;
    bool operator<(const HeapEntry& o) const { return cost < o.cost; }
  };

  // Failed edge removals by edge, one table for the pass (edge_failures_). A removal
  // reads only the ring around the edge, and the ring's bound (its old max cost less the
  // tolerance) does not depend on which of its tets asks: so a failure found from one tet of
  // the ring holds for the others, under the rule of known_failures for an edge (valid while
  // one end is unchanged since). Without it the other tets of a bad region searched the same
  // rings again (17-27% of the removals on the benchmark meshes). A hash table of fixed size:
  // a newer failure overwrites an older one in its slot, and only an entry with the same edge
  // counts. Its content must not depend on timing: a ring's costs are computed from the tet
  // that asks, in an order of that tet's, so from another tet a result within rounding of the
  // bound may differ. With a table per thread, which thread had searched an edge first decided
  // whether another tet's removal was searched or skipped. So a batch's search only reads the
  // table; the failures it finds are added after it, in batch order, for any thread count.
  // An entry: an edge removal that failed against its ring's own bound, at change count `at`:
  // the edge (lo, hi), lo < hi; lo = -1 in an empty slot. 12 bytes.
  struct EdgeFailure {
    int32_t lo = -1, hi = -1;
    uint32_t at = 0;
  };
  // What one thread needs to look for a flip: find_flip only reads the pass and the mesh.
  // On cache lines of its own: side by side in scratch_, one thread's ring vectors and the
  // next one's counters shared a line written on every ring tet (2-thread searches took 46%
  // more CPU than 1-thread ones on the 150k sphere, 25% with the alignment).
  struct alignas(64) FlipScratch {
    EdgeRing ring;
    RingWorkspace ring_workspace;
    MultiFaceRemoval multi_face;
    // During a batch's search (defer_edge_failures): the failures this thread found, with the
    // batch position of the tet whose search found them (item), added to the pass's table
    // after the search (merge_edge_failures). Otherwise they go to the table at once.
    bool defer_edge_failures = false;
    size_t item = 0;
    std::vector<std::pair<size_t, EdgeFailure>> pending;
    // The removals skipped as known to fail since the last count_edge_failures_reused.
    int64_t edge_failures_reused = 0;
  };

  bool run_serial(const std::function<bool()>& cancel);  // batch 0: one tet at a time
  bool run_batched(const std::function<bool()>& cancel);
  bool neighbourhood_changed(int32_t t) const;
  bool improve(int32_t t);
  bool find_flip(int32_t t, Candidate& best) { return find_flip(t, best, scratch_[0]); }
  bool find_flip(int32_t t, Candidate& best, FlipScratch& scratch) const;
  // find_flip's searches but those in `known` (known_failures' bits), without the cache; the
  // searches that failed for a reason a repeat would repeat are added to `failed`.
  bool search_flips(int32_t t, Candidate& best, FlipScratch& scratch, uint32_t known,
                    uint32_t& failed) const;
  bool improve_with_node_move(int32_t t, bool far_nodes);
  // Each returns true when it failed for a reason a repeat on the same tets would repeat
  // (not a skipped checked neighbour, not a bound lowered by an earlier candidate of t).
  // try_face_flip writes the costs of the 2-3 flip's tets it computes into flip_costs (NaN
  // where not), try_multi_face_removal reads them: its first closing tets are those tets.
  bool try_face_flip(int32_t t, int f, Candidate& best, double flip_costs[3]) const;
  bool try_multi_face_removal(int32_t t, int f, Candidate& best, FlipScratch& scratch,
                              const double flip_costs[3]) const;
  bool try_edge_removal(int32_t t, int32_t a, int32_t b, Candidate& best,
                        FlipScratch& scratch) const;
  // The searches of t (bits: 1 << f face flip f, 1 << (4 + e) removal of local edge e,
  // 1 << (10 + f) multi-face removal from face f) that failed when last run and read nothing
  // changed since.
  uint32_t known_failures(int32_t t) const;
  // A change of the mesh: begin_change() counts it, mark_changed() then lists the nodes of
  // every tet it replaced, made or reshaped (a node of it moved).
  void begin_change();
  // True when the removal of edge (a, b) is known to fail against its ring's own bound.
  bool edge_known_to_fail(int32_t a, int32_t b) const;
  void note_edge_failure(FlipScratch& scratch, int32_t a, int32_t b) const;
  // After a batch's search: the failures it found into edge_failures_, in batch order.
  void merge_edge_failures();
  void count_edge_failures_reused();
  void mark_changed(const int32_t* nodes, size_t count);
  void apply(const Candidate& c, std::vector<int32_t>& touched_nodes);
  void push(int32_t t);
  void drop_verdicts_near(const std::vector<int32_t>& tets);
  uint64_t neighbourhood_signature(int32_t t);
  void grow_slot_arrays();
  // checked_[t] = 1, listed for the next run's reset unless the verdicts are kept.
  void mark_checked(int32_t t);

  TetMesh& mesh_;
  TetCosts& costs_;
  TopologyOptions options_;
  TopologyStats stats_;
  std::vector<HeapEntry> heap_;
  std::vector<uint32_t> stamp_;
  std::vector<uint8_t> checked_;
  // Without keep_verdicts: the tets set in checked_ this run, cleared at the next run's start
  // (a fill of the whole array cost a pass over every slot per run).
  std::vector<int32_t> checked_list_;
  // Slot -> the neighbourhood signature at which a composite move of the tet last failed.
  // The search is a pure function of that neighbourhood, so it is not repeated. A map: the
  // composite moves try a few dozen tets a cycle, a per-slot array took 8 bytes a tet.
  std::unordered_map<int32_t, uint64_t> composite_failed_;
  std::vector<uint8_t> near_;            // per node, scratch of invalidate_moved
  std::vector<FlipScratch> scratch_{1};  // one per thread; [0] for the serial searches
  WorkerPool* pool_ = nullptr;
  // run_batched: the batch's tets, their stamps, what was found for each, and per node the
  // batch in which a flip of the batch changed a tet around it last (batch_id_ counts them).
  std::vector<int32_t> batch_tets_;
  std::vector<uint32_t> batch_stamps_;
  std::vector<Candidate> batch_found_;
  std::vector<uint8_t> batch_has_flip_;
  std::vector<uint32_t> node_changed_in_, tet_in_batch_;
  uint32_t batch_id_ = 0;
  int64_t reexamined_ = 0;
  std::vector<int32_t> scratch_nodes_, scratch_slots_, star_;
  std::vector<uint8_t> visited_;  // scratch for star walks
  std::vector<int32_t>* touched_ = nullptr;
  // The failed-search cache. change_clock_ counts changes of the mesh (a flip, a node move,
  // a batch of reported moves); node_changed_at_[v] is the count at the last change of a tet
  // holding v. failed_at_[t] is the count at which failed_[t] (known_failures' bits) held,
  // valid from cache_floor_ on (raised at each run without keep_verdicts). find_flip writes
  // only its own tet's entry: the parallel searches of a batch write disjoint slots.
  std::vector<uint32_t> node_changed_at_;
  mutable std::vector<uint32_t> failed_at_;
  mutable std::vector<uint16_t> failed_;
  // The failed edge removals (edge_known_to_fail); only read while a batch's search runs.
  mutable std::vector<EdgeFailure> edge_failures_;
  std::vector<std::pair<size_t, EdgeFailure>> merged_;  // merge_edge_failures' scratch
  uint32_t change_clock_ = 1, cache_floor_ = 1;
  bool cache_paused_ = false;  // trial positions of a composite move: nothing is cached
};

}  // namespace tetmesh
