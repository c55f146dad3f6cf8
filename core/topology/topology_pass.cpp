#include "topology/topology_pass.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "common/geometry.hpp"
#include "common/reserve_headroom.hpp"
#include "mesh/mesh_faces.hpp"
#include "smoothing/worker_pool.hpp"

namespace tetmesh {

namespace {

// The edge failure table: 2^14 slots of 12 bytes, 192 KiB for any mesh (the repeats
// come from the tets around one bad spot, searched close together in the worst-first order:
// 2^16 slots saved 0.35% more instructions on a 10k-tet optimize, 2^12 0.4% fewer; a mesh
// of 1M tets on 2 threads is at the 200 B/tet memory target).
constexpr int kEdgeFailureBits = 14;
constexpr size_t kEdgeFailureSlots = size_t{1} << kEdgeFailureBits;

// The slot of edge (lo, hi), lo < hi: a Fibonacci hash of the pair.
size_t edge_slot(int32_t lo, int32_t hi) {
  const uint64_t key =
      static_cast<uint64_t>(static_cast<uint32_t>(lo)) << 32 | static_cast<uint32_t>(hi);
  return static_cast<size_t>((key * 0x9E3779B97F4A7C15ull) >> (64 - kEdgeFailureBits));
}

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The two boundary triangles (a, b, r0) and (a, b, rm) of a boundary edge flip must lie in
// one plane, so that swapping their diagonal does not move the surface, and the quad
// (a, r0, b, rm) must be convex so the new diagonal (r0, rm) lies inside it.
bool flat_convex_quad(const double* a, const double* b, const double* r0, const double* rm,
                      double flatness) {
  const Vec3 pa = load(a), pb = load(b), p0 = load(r0), pm = load(rm);
  const Vec3 ab = pb - pa, a0 = p0 - pa, am = pm - pa;
  const double scale = norm(ab) * norm(a0) * norm(am);
  if (!(scale > 0)) return false;
  // Exactly flat as computed unless told otherwise: a tolerance lets a flip add or remove a
  // sliver of volume (at most flatness times the quad's size in height).
  const double out_of_plane = dot(ab, cross(a0, am));
  if (flatness > 0 ? !(std::fabs(out_of_plane) <= flatness * scale) : out_of_plane != 0)
    return false;
  const Vec3 normal = cross(ab, a0);
  const Vec3 diagonal = pm - p0;
  const double side_a = dot(normal, cross(diagonal, pa - p0));
  const double side_b = dot(normal, cross(diagonal, pb - p0));
  const double side_0 = dot(normal, cross(ab, a0));
  const double side_m = dot(normal, cross(ab, am));
  return side_a * side_b < 0 && side_0 * side_m < 0;
}

}  // namespace

TopologyPass::TopologyPass(TetMesh& mesh, TetCosts& costs, const TopologyOptions& options)
    : mesh_(mesh), costs_(costs), options_(options) {}

void TopologyPass::reset(const TopologyOptions& options) {
  // A new pass has no verdict set: the listed ones are cleared, kept ones (never listed) by
  // a fill.
  if (options_.keep_verdicts) std::fill(checked_.begin(), checked_.end(), 0);
  for (int32_t t : checked_list_)
    if (static_cast<size_t>(t) < checked_.size()) checked_[t] = 0;
  checked_list_.clear();
  options_ = options;
  stats_ = {};
  composite_failed_.clear();
  pool_ = nullptr;
  reexamined_ = 0;
  touched_ = nullptr;
  cache_paused_ = false;
  // Only run_batched sizes it (apply writes it when it is not empty).
  node_changed_in_.clear();
  // Every cached failure is void once the floor passes its count, and every node's change
  // count is then below any later failure's, as the zeros of a new pass are. The stamps need
  // no reset: a run compares them only with the heap entries it made itself.
  begin_change();
  cache_floor_ = change_clock_;
  // The arrays are kept: room for the mesh as it is and the slots a few flips add.
  const size_t slots = static_cast<size_t>(mesh_.tet_slot_count());
  reserve_with_headroom(stamp_, slots);
  reserve_with_headroom(checked_, slots);
  reserve_with_headroom(failed_at_, slots);
  reserve_with_headroom(failed_, slots);
  reserve_with_headroom(node_changed_at_, static_cast<size_t>(mesh_.node_count()));
}

void TopologyPass::grow_slot_arrays() {
  const size_t slots = mesh_.tet_slot_count();
  if (stamp_.size() < slots) stamp_.resize(slots, 0);
  if (checked_.size() < slots) checked_.resize(slots, 0);
  if (costs_.cost.size() < slots) costs_.cost.resize(slots, -1);
  if (failed_at_.size() < slots) {
    failed_at_.resize(slots, 0);
    failed_.resize(slots, 0);
  }
  const size_t nodes = static_cast<size_t>(mesh_.node_count());
  if (node_changed_at_.size() < nodes) node_changed_at_.resize(nodes, 0);
}

bool TopologyPass::edge_known_to_fail(int32_t a, int32_t b) const {
  if (edge_failures_.empty()) return false;
  const int32_t lo = std::min(a, b), hi = std::max(a, b);
  const EdgeFailure& e = edge_failures_[edge_slot(lo, hi)];
  return e.lo == lo && e.hi == hi && e.at >= cache_floor_ &&
         (node_changed_at_[a] <= e.at || node_changed_at_[b] <= e.at);
}

void TopologyPass::note_edge_failure(FlipScratch& scratch, int32_t a, int32_t b) const {
  const int32_t lo = std::min(a, b), hi = std::max(a, b);
  const EdgeFailure entry{lo, hi, change_clock_};
  if (scratch.defer_edge_failures) {
    scratch.pending.push_back({scratch.item, entry});
    return;
  }
  if (edge_failures_.empty()) edge_failures_.resize(kEdgeFailureSlots);
  edge_failures_[edge_slot(lo, hi)] = entry;
}

void TopologyPass::merge_edge_failures() {
  merged_.clear();
  for (FlipScratch& s : scratch_) {
    s.defer_edge_failures = false;
    merged_.insert(merged_.end(), s.pending.begin(), s.pending.end());
    s.pending.clear();
  }
  if (merged_.empty()) return;
  // One tet's search runs on one thread, in its order: a stable sort by position restores the
  // order of a search of the batch on one thread.
  std::stable_sort(merged_.begin(), merged_.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  if (edge_failures_.empty()) edge_failures_.resize(kEdgeFailureSlots);
  for (const auto& [item, e] : merged_) edge_failures_[edge_slot(e.lo, e.hi)] = e;
}

void TopologyPass::count_edge_failures_reused() {
  for (FlipScratch& s : scratch_) {
    stats_.edge_failures_reused += s.edge_failures_reused;
    s.edge_failures_reused = 0;
  }
}

void TopologyPass::begin_change() {
  if (change_clock_ == UINT32_MAX) {  // wrapped: forget every cached failure
    std::fill(failed_at_.begin(), failed_at_.end(), 0);
    std::fill(node_changed_at_.begin(), node_changed_at_.end(), 0);
    std::fill(edge_failures_.begin(), edge_failures_.end(), EdgeFailure{});
    change_clock_ = cache_floor_ = 1;
  }
  ++change_clock_;
}

void TopologyPass::mark_changed(const int32_t* nodes, size_t count) {
  for (size_t i = 0; i < count; ++i) node_changed_at_[nodes[i]] = change_clock_;
}

uint32_t TopologyPass::known_failures(int32_t t) const {
  const uint32_t at = failed_at_[t];
  if (failed_[t] == 0 || at < cache_floor_) return 0;
  // Every change marks the nodes of each tet it touches. A face flip reads the two tets
  // holding the face, an edge removal the ring of tets holding the edge (their nodes, costs,
  // adjacency and tags): unchanged while one of those nodes is unmarked since the failure.
  // A multi-face removal reads tets holding t's apex p or the far apex q: unchanged only
  // while neither is marked. The bounds (the old tets' max cost less the tolerance) and the
  // options are functions of the same.
  const int32_t* n = mesh_.tet(t);
  bool same[4];
  for (int k = 0; k < 4; ++k) same[k] = node_changed_at_[n[k]] <= at;
  uint32_t valid = 0;
  for (int f = 0; f < 4; ++f)
    if (same[kLocalFaceNodes[f][0]] || same[kLocalFaceNodes[f][1]] || same[kLocalFaceNodes[f][2]])
      valid |= 1u << f;
  for (int e = 0; e < 6; ++e)
    if (same[kLocalEdgeNodes[e][0]] || same[kLocalEdgeNodes[e][1]]) valid |= 1u << (4 + e);
  for (int f = 0; f < 4; ++f) {
    if (!(failed_[t] >> (10 + f) & 1) || !same[f]) continue;
    // A neighbour made since the failure has its nodes marked, q included.
    const int32_t nb = mesh_.neighbor(t, f);
    if (nb < 0 || node_changed_at_[mesh_.tet(nb >> 2)[nb & 3]] <= at) valid |= 1u << (10 + f);
  }
  return failed_[t] & valid;
}

void TopologyPass::mark_checked(int32_t t) {
  checked_[t] = 1;
  if (!options_.keep_verdicts) checked_list_.push_back(t);
}

void TopologyPass::push(int32_t t) {
  heap_.push_back({costs_.cost[t], t, stamp_[t]});
  std::push_heap(heap_.begin(), heap_.end());
}

bool TopologyPass::run(const std::vector<int32_t>& candidates, std::vector<int32_t>& touched_nodes,
                       const std::function<bool()>& cancel) {
  grow_slot_arrays();
  // Smoothing since the last pass may have changed any cost, so earlier "nothing to do"
  // verdicts are void, unless the caller reports the moves (keep_verdicts).
  if (!options_.keep_verdicts) {
    for (int32_t t : checked_list_)
      if (static_cast<size_t>(t) < checked_.size()) checked_[t] = 0;
    checked_list_.clear();
    begin_change();
    cache_floor_ = change_clock_;
  }
  heap_.clear();
  for (int32_t t : candidates)
    if (t >= 0 && t < mesh_.tet_slot_count() && mesh_.tet_alive(t))
      heap_.push_back({costs_.cost[t], t, stamp_[t]});
  std::make_heap(heap_.begin(), heap_.end());
  touched_ = &touched_nodes;
  const bool finished = options_.batch > 0 ? run_batched(cancel) : run_serial(cancel);
  count_edge_failures_reused();
  // The heap's capacity (16 bytes a candidate, up to half the tets) is not kept while the
  // smoother runs.
  std::vector<HeapEntry>().swap(heap_);
  return finished;
}

bool TopologyPass::run_serial(const std::function<bool()>& cancel) {
  int64_t pops = 0;
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end());
    const HeapEntry e = heap_.back();
    heap_.pop_back();
    if (!mesh_.tet_alive(e.tet) || stamp_[e.tet] != e.stamp || checked_[e.tet]) continue;
    if (cancel && (++pops & 255) == 0 && cancel()) return false;
    improve(e.tet);
  }
  return true;
}

bool TopologyPass::neighbourhood_changed(int32_t t) const {
  // Every tet a search at t reads holds a node of t or the apex of a neighbour of t across a
  // face (a multi-face removal's tets hold one of the two apices of the removed face), and a
  // replaced tet's nodes are all marked: unmarked nodes mean the search would find the same.
  const int32_t* n = mesh_.tet(t);
  for (int k = 0; k < 4; ++k) {
    if (node_changed_in_[n[k]] == batch_id_) return true;
    const int32_t nb = mesh_.neighbor(t, k);
    if (nb >= 0 && node_changed_in_[mesh_.tet(nb >> 2)[nb & 3]] == batch_id_) return true;
  }
  return false;
}

bool TopologyPass::run_batched(const std::function<bool()>& cancel) {
  const int threads = pool_ ? pool_->size() : 1;
  if (scratch_.size() < static_cast<size_t>(threads)) scratch_.resize(threads);
  node_changed_in_.assign(mesh_.node_count(), 0);
  // batch_id_ keeps counting across runs: tet_in_batch_ keeps the ids of earlier runs, and
  // restarting at 0 made a tet marked in an earlier run's batch k look "pushed twice" in this
  // run's batch k, so it was dropped from the heap unsearched.
  if (batch_id_ > UINT32_MAX - (1u << 20)) {
    batch_id_ = 0;
    std::fill(tet_in_batch_.begin(), tet_in_batch_.end(), 0);
  }
  const size_t batch = static_cast<size_t>(options_.batch);
  while (!heap_.empty()) {
    if (cancel && cancel()) return false;
    if (tet_in_batch_.size() < costs_.cost.size()) tet_in_batch_.resize(costs_.cost.size(), 0);
    ++batch_id_;
    batch_tets_.clear();
    batch_stamps_.clear();
    while (!heap_.empty() && batch_tets_.size() < batch) {
      std::pop_heap(heap_.begin(), heap_.end());
      const HeapEntry e = heap_.back();
      heap_.pop_back();
      if (!mesh_.tet_alive(e.tet) || stamp_[e.tet] != e.stamp || checked_[e.tet]) continue;
      if (tet_in_batch_[e.tet] == batch_id_) continue;  // pushed twice
      tet_in_batch_[e.tet] = batch_id_;
      batch_tets_.push_back(e.tet);
      batch_stamps_.push_back(e.stamp);
    }
    const size_t count = batch_tets_.size();
    if (batch_found_.size() < count) batch_found_.resize(count);
    batch_has_flip_.assign(count, 0);
    // Read-only: the mesh, the costs and the verdicts do not change until every search ends.
    auto search = [this](size_t begin, size_t end, int worker) {
      FlipScratch& scratch = scratch_[worker];
      for (size_t i = begin; i < end; ++i) {
        scratch.item = i;
        batch_has_flip_[i] = find_flip(batch_tets_[i], batch_found_[i], scratch);
      }
    };
    constexpr size_t kSerialBelow = 16;  // a batch this small is not worth waking the pool
    constexpr size_t kTetsPerGrain = 8;  // 96% find nothing quickly, a few search long
    for (FlipScratch& s : scratch_) s.defer_edge_failures = true;
    if (threads > 1 && count >= kSerialBelow)
      pool_->run_shared(count, threads, kTetsPerGrain, search);
    else
      search(0, count, 0);
    merge_edge_failures();
    for (size_t i = 0; i < count; ++i) {
      const int32_t t = batch_tets_[i];
      if (!mesh_.tet_alive(t) || stamp_[t] != batch_stamps_[i] || checked_[t]) continue;
      if (neighbourhood_changed(t)) {
        // Searched again at once, on this thread. Putting it back in the heap for a later
        // (parallel) batch was 3% fewer serial instructions but changed the greedy order
        // enough to end worse on two inputs (bunny max WCN 2.59 -> 2.89, rocker 9.56 -> 10.26).
        ++reexamined_;
        improve(t);
      } else if (batch_has_flip_[i]) {
        apply(batch_found_[i], *touched_);
      } else {
        mark_checked(t);
      }
    }
  }
  return true;
}

void TopologyPass::invalidate_moved(const std::vector<int32_t>& moved_tets) {
  grow_slot_arrays();
  near_.assign(mesh_.node_count(), 0);
  for (int32_t s : moved_tets)
    if (s >= 0 && s < mesh_.tet_slot_count() && mesh_.tet_alive(s))
      for (int k = 0; k < 4; ++k) near_[mesh_.tet(s)[k]] = 1;
  // A tet sharing an edge with a moved tet has that edge's two nodes in it. Each slot's
  // verdict depends on that slot and near_ alone, so the scan splits into chunks of slots.
  auto drop_range = [this](size_t begin, size_t end, int) {
    for (size_t t = begin; t < end; ++t) {
      if (!checked_[t] || !mesh_.tet_alive(static_cast<int32_t>(t))) continue;
      const int32_t* n = mesh_.tet(static_cast<int32_t>(t));
      if (near_[n[0]] + near_[n[1]] + near_[n[2]] + near_[n[3]] >= 2) checked_[t] = 0;
    }
  };
  const size_t slots = static_cast<size_t>(mesh_.tet_slot_count());
  constexpr size_t kSerialSlotsBelow = 1 << 15;  // a small mesh's scan is not worth the wake-up
  if (pool_ && pool_->size() > 1 && slots >= kSerialSlotsBelow)
    pool_->run(slots, pool_->size(), drop_range);
  else
    drop_range(0, slots, 0);
  begin_change();
  for (int32_t s : moved_tets)
    if (s >= 0 && s < mesh_.tet_slot_count() && mesh_.tet_alive(s)) mark_changed(mesh_.tet(s), 4);
}

void TopologyPass::note_changed_nodes(const std::vector<int32_t>& nodes) {
  // A tet holding one of the nodes was moved or made (in a slot whose old verdict would
  // otherwise stand): the same as reporting their stars as moved.
  std::vector<int32_t> changed;
  for (int32_t v : nodes) {
    if (v < 0 || v >= mesh_.node_count()) continue;
    mesh_.tets_around_node(v, star_, visited_);
    changed.insert(changed.end(), star_.begin(), star_.end());
  }
  invalidate_moved(changed);
}

void TopologyPass::drop_verdicts_near(const std::vector<int32_t>& tets) {
  // The local form of invalidate_moved, for a few tets.
  scratch_nodes_.clear();
  for (int32_t s : tets)
    scratch_nodes_.insert(scratch_nodes_.end(), mesh_.tet(s), mesh_.tet(s) + 4);
  std::sort(scratch_nodes_.begin(), scratch_nodes_.end());
  scratch_nodes_.erase(std::unique(scratch_nodes_.begin(), scratch_nodes_.end()),
                       scratch_nodes_.end());
  auto is_near = [this](int32_t v) {
    return std::binary_search(scratch_nodes_.begin(), scratch_nodes_.end(), v);
  };
  for (int32_t v : scratch_nodes_) {
    mesh_.tets_around_node(v, star_, visited_);
    for (int32_t u : star_) {
      if (!checked_[u]) continue;
      const int32_t* n = mesh_.tet(u);
      if (is_near(n[0]) + is_near(n[1]) + is_near(n[2]) + is_near(n[3]) >= 2) checked_[u] = 0;
    }
  }
}

bool TopologyPass::find_flip(int32_t t, Candidate& best, FlipScratch& scratch) const {
  const bool caching = options_.cache_failed_searches && !cache_paused_;
  const uint32_t known = caching ? known_failures(t) : 0;
  uint32_t failed = known;
  const bool found = search_flips(t, best, scratch, known, failed);
  if (caching) {
    failed_at_[t] = change_clock_;
    failed_[t] = static_cast<uint16_t>(failed);
  }
  return found;
}

bool TopologyPass::search_flips(int32_t t, Candidate& best, FlipScratch& scratch, uint32_t known,
                                uint32_t& failed) const {
  best.max_cost = kInfinity;
  best.kind = -1;
  // A search known to fail finds nothing and leaves `best` as it is: skipping it changes
  // nothing else.
  double flip_costs[4][3];
  std::fill(&flip_costs[0][0], &flip_costs[0][0] + 12, std::numeric_limits<double>::quiet_NaN());
  for (int f = 0; f < 4; ++f)
    if (!(known >> f & 1) && try_face_flip(t, f, best, flip_costs[f])) failed |= 1u << f;
  const int32_t nodes[4] = {mesh_.tet(t)[0], mesh_.tet(t)[1], mesh_.tet(t)[2], mesh_.tet(t)[3]};
  for (int e = 0; e < 6; ++e)
    if (!(known >> (4 + e) & 1) && try_edge_removal(t, nodes[kLocalEdgeNodes[e][0]],
                                                    nodes[kLocalEdgeNodes[e][1]], best, scratch))
      failed |= 1u << (4 + e);
  // Multi-face removal only where no single flip helps: it changes larger cavities, and as a
  // first choice it steers the greedy pass elsewhere (rocker arm: max WCN 10.24 -> 10.41).
  if (best.kind < 0 && options_.multi_face_depth >= 2)
    for (int f = 0; f < 4; ++f)
      if (!(known >> (10 + f) & 1) && try_multi_face_removal(t, f, best, scratch, flip_costs[f]))
        failed |= 1u << (10 + f);
  return best.kind >= 0;
}

bool TopologyPass::improve(int32_t t) {
  Candidate best;
  if (!find_flip(t, best)) {
    mark_checked(t);
    return false;
  }
  apply(best, *touched_);
  return true;
}

bool TopologyPass::try_face_flip(int32_t t, int f, Candidate& best, double flip_costs[3]) const {
  if (mesh_.face_is_boundary(t, f)) return true;
  const int32_t nb = mesh_.neighbor(t, f);
  if (nb < 0) return true;
  const int32_t u = nb >> 2;
  if (options_.skip_checked && checked_[u]) return false;
  const double old_max = std::max(costs_.cost[t], costs_.cost[u]);
  // The flip's own bound, unless an earlier candidate of t set a lower one (a failure
  // against that is no failure against the flip's own).
  const double own_bound = old_max - options_.tolerance;
  const bool settled = !(best.max_cost < own_bound);
  const double bound = std::min(own_bound, best.max_cost);
  if (!(bound > 0)) return settled;
  int32_t nodes[12];
  double worst = 0;
  if (!face_flip_tets(mesh_, costs_.cost_fn, t, f, nb, bound, nodes, worst, flip_costs))
    return settled;
  best.max_cost = worst;
  best.old_tets.assign({t, u});
  best.new_nodes.assign(nodes, nodes + 12);
  best.unmatched_tag = kInteriorFace;
  best.kind = 0;
  return false;
}

bool TopologyPass::try_multi_face_removal(int32_t t, int f, Candidate& best, FlipScratch& scratch,
                                          const double flip_costs[3]) const {
  const int32_t nb = mesh_.neighbor(t, f);
  if (nb < 0 || mesh_.face_is_boundary(t, f)) return true;
  const double old_max = std::max(costs_.cost[t], costs_.cost[nb >> 2]);
  // Only a removal of 3 and more triangles is new here; its old tets include t's, so the
  // bound below t's own cost (less the tolerance) keeps the move never worse for the max.
  const double own_bound = old_max - options_.tolerance;
  const bool settled = !(best.max_cost < own_bound);
  const double bound = std::min(own_bound, best.max_cost);
  if (!(bound > 0)) return settled;
  if (!find_multi_face_removal(mesh_, costs_, t, f, bound, options_.multi_face_depth,
                               scratch.multi_face, flip_costs))
    return settled;
  // The 2-3 and 4-4 flips already cover these.
  if (scratch.multi_face.old_tets.size() < 6) return settled;
  double removed_max = 0;
  for (int32_t u : scratch.multi_face.old_tets) removed_max = std::max(removed_max, costs_.cost[u]);
  if (!(scratch.multi_face.max_cost < removed_max - options_.tolerance)) return settled;
  best.max_cost = scratch.multi_face.max_cost;
  best.old_tets = scratch.multi_face.old_tets;
  best.new_nodes = scratch.multi_face.new_nodes;
  best.unmatched_tag = kInteriorFace;
  best.kind = 5;
  return false;
}

bool TopologyPass::try_edge_removal(int32_t t, int32_t a, int32_t b, Candidate& best,
                                    FlipScratch& scratch) const {
  const bool caching = options_.cache_failed_searches && !cache_paused_;
  if (caching && edge_known_to_fail(a, b)) {
    ++scratch.edge_failures_reused;
    return true;
  }
  // A failure that depends only on the ring (its shape, its bound, the options).
  auto ring_fails = [&] {
    if (caching) note_edge_failure(scratch, a, b);
    return true;
  };
  if (options_.skip_checked) {
    // The tets across t's two faces at the edge are in its ring when the walk crosses those
    // faces (untagged, not on the hull): one of them checked fails the removal below
    // whatever the rest of the ring is, so it is not walked.
    const int32_t* n = mesh_.tet(t);
    for (int k = 0; k < 4; ++k) {
      if (n[k] == a || n[k] == b || mesh_.face_is_boundary(t, k)) continue;
      const int32_t nb = mesh_.neighbor(t, k);
      if (nb >= 0 && checked_[nb >> 2]) return false;
    }
  }
  EdgeRing& ring = scratch.ring;
  mesh_.edge_ring(t, a, b, ring, !options_.boundary_flips, options_.max_ring);
  int32_t unmatched_tag = kInteriorFace;
  int kind;
  if (ring.closed) {
    const int n = static_cast<int>(ring.ring.size());
    if (n < 3 || n > options_.max_ring) return ring_fails();
    kind = n == 3 ? 1 : n == 4 ? 2 : 3;
  } else {
    if (!options_.boundary_flips) return ring_fails();
    const int m = static_cast<int>(ring.tets.size());
    if (m < 2 || m + 1 > options_.max_ring) return ring_fails();
    const int32_t f0 = ring.first_face, f1 = ring.last_face;
    if (mesh_.neighbor(f0 >> 2, f0 & 3) >= 0 || mesh_.neighbor(f1 >> 2, f1 & 3) >= 0)
      return ring_fails();
    if (mesh_.face_tag(f0 >> 2, f0 & 3) != mesh_.face_tag(f1 >> 2, f1 & 3)) return ring_fails();
    if (!flat_convex_quad(std::as_const(mesh_).node(a), std::as_const(mesh_).node(b),
                          std::as_const(mesh_).node(ring.ring.front()),
                          std::as_const(mesh_).node(ring.ring.back()), options_.boundary_flatness))
      return ring_fails();
    // The ring walk sees one fan of tets around (a, b); where two fans meet along the edge,
    // removing it from one would leave it in the other.
    if (mesh_.node_nonmanifold(a) || mesh_.node_nonmanifold(b)) return ring_fails();
    unmatched_tag = mesh_.face_tag(f0 >> 2, f0 & 3);
    kind = 4;
  }
  for (int32_t u : ring.tets)
    if (u != t && options_.skip_checked && checked_[u]) return false;
  double old_max = 0;
  for (int32_t u : ring.tets) old_max = std::max(old_max, costs_.cost[u]);
  // As in try_face_flip: a failure is the ring's own only against the ring's own bound (the
  // triangulation's min-max cost does not depend on the bound, only whether it is found).
  const double own_bound = old_max - options_.tolerance;
  const bool settled = !(best.max_cost < own_bound);
  const double bound = std::min(own_bound, best.max_cost);
  if (!(bound > 0)) return settled;
  RingTriangulator triangulator(mesh_.coordinates().data(), a, b, ring.ring, costs_.cost_fn,
                                &scratch.ring_workspace);
  RingTriangulation result;
  if (options_.seed_ring_triangulation && kind != 1) {
    if (!triangulator.ear_clip_then_swap(options_.tolerance, result) || !(result.max_cost < bound))
      return settled && ring_fails();
  } else if (!triangulator.optimal(bound, result)) {
    return settled && ring_fails();
  }
  best.max_cost = result.max_cost;
  best.old_tets = ring.tets;
  triangulator.tets_of(result, best.new_nodes);
  best.unmatched_tag = unmatched_tag;
  best.kind = kind;
  return false;
}

void TopologyPass::apply(const Candidate& c, std::vector<int32_t>& touched_nodes) {
  begin_change();
  for (int32_t u : c.old_tets) {
    const int32_t* n = mesh_.tet(u);
    touched_nodes.insert(touched_nodes.end(), n, n + 4);
    mark_changed(n, 4);
    if (!node_changed_in_.empty())
      for (int k = 0; k < 4; ++k) node_changed_in_[n[k]] = batch_id_;
    ++stamp_[u];
    costs_.cost[u] = -1;
  }
  const int new_count = static_cast<int>(c.new_nodes.size() / 4);
  mesh_.replace_tets(c.old_tets.data(), static_cast<int>(c.old_tets.size()), c.new_nodes.data(),
                     new_count, mesh_.region(c.old_tets[0]), c.unmatched_tag, scratch_slots_);
  grow_slot_arrays();
  mark_changed(c.new_nodes.data(), c.new_nodes.size());
  for (int32_t u : scratch_slots_) {
    ++stamp_[u];
    costs_.refresh(mesh_, u);
  }
  // Tets sharing an edge with a new tet may now have a useful flip: clear their flags.
  scratch_nodes_.assign(c.new_nodes.begin(), c.new_nodes.end());
  std::sort(scratch_nodes_.begin(), scratch_nodes_.end());
  scratch_nodes_.erase(std::unique(scratch_nodes_.begin(), scratch_nodes_.end()),
                       scratch_nodes_.end());
  for (int32_t v : scratch_nodes_) {
    mesh_.tets_around_node(v, star_, visited_);
    for (int32_t u : star_)
      if (checked_[u]) {
        checked_[u] = 0;
        if (options_.requeue_unflagged) push(u);  // its heap entry was used up when checked
      }
  }
  for (int32_t u : scratch_slots_) push(u);
  switch (c.kind) {
    case 0:
      ++stats_.flips_2_3;
      break;
    case 1:
      ++stats_.flips_3_2;
      break;
    case 2:
      ++stats_.flips_4_4;
      break;
    case 3:
      ++stats_.edge_removals;
      break;
    case 5:
      ++stats_.multi_face_removals;
      break;
    default:
      ++stats_.boundary_flips;
      break;
  }
}

}  // namespace tetmesh
