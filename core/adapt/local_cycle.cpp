#include "adapt/local_cycle.hpp"

#include <algorithm>
#include <optional>

#include "common/reserve_headroom.hpp"
#include "common/thread_count.hpp"
#include "smoothing/smoother.hpp"
#include "topology/topology_pass.hpp"

namespace tetmesh::adapt {

namespace {

// Region nodes from which the cycle runs on the caller's threads.
constexpr size_t kThreadedRegionNodes = 4096;

}  // namespace

// What a call leaves for the next: scratch whose marks are all clear between calls (the
// region's node marks are cleared by the region that set them), the passes, and the nodes
// given to the smoother (their settled flags are cleared at the next call's start).
struct LocalCycleWorkspace::Parts {
  std::vector<uint8_t> node_mark, visited, tet_mark, moved_mark, smoothed_mark;
  std::vector<int32_t> nodes, tets, star;
  std::vector<int32_t> candidates, smooth_nodes, touched_nodes, touched_tets, flipped;
  const TetMesh* mesh = nullptr;  // the mesh and costs the passes were made for
  const TetCosts* costs = nullptr;
  std::optional<TopologyPass> topology;
  std::optional<Smoother> smoother;
  std::vector<int32_t> smoothed;  // every node given to a smoother run since its reset, once
  bool in_use = false;            // a call did not return (an exception left marks set): start over

  void start_over() {
    topology.reset();
    smoother.reset();
    for (std::vector<uint8_t>* v : {&node_mark, &visited, &tet_mark, &moved_mark, &smoothed_mark})
      std::vector<uint8_t>().swap(*v);
    nodes.clear();
    smoothed.clear();
    mesh = nullptr;
    costs = nullptr;
  }
};

LocalCycleWorkspace::LocalCycleWorkspace() : parts_(std::make_unique<Parts>()) {}
LocalCycleWorkspace::~LocalCycleWorkspace() = default;

namespace {

using Parts = LocalCycleWorkspace::Parts;

// The region's nodes and tets, with marks so each enters once (the workspace's arrays).
class Region {
 public:
  Region(const TetMesh& mesh, Parts& parts)
      : mesh_(mesh),
        node_mark_(parts.node_mark),
        visited_(parts.visited),
        tet_mark_(parts.tet_mark),
        nodes_(parts.nodes),
        tets_(parts.tets),
        star_(parts.star) {
    if (node_mark_.size() < static_cast<size_t>(mesh.node_count())) {
      reserve_with_headroom(node_mark_, static_cast<size_t>(mesh.node_count()));
      node_mark_.resize(static_cast<size_t>(mesh.node_count()), 0);
    }
    nodes_.clear();
    tets_.clear();
  }
  ~Region() {
    for (int32_t v : nodes_) node_mark_[v] = 0;
    nodes_.clear();
  }
  Region(const Region&) = delete;
  Region& operator=(const Region&) = delete;

  void add_node(int32_t v) {
    if (v < 0 || v >= mesh_.node_count() || node_mark_[v] || mesh_.node_tet(v) < 0) return;
    node_mark_[v] = 1;
    nodes_.push_back(v);
    fresh_ = false;
  }
  // Adds the nodes of the stars of the nodes [from, end).
  void add_ring(size_t from) {
    const size_t end = nodes_.size();
    for (size_t i = from; i < end; ++i) {
      star(nodes_[i]);
      for (int32_t t : star_)
        for (int k = 0; k < 4; ++k) add_node(mesh_.tet(t)[k]);
    }
  }
  // The live tets of the stars of the region's nodes, each once. Kept until connectivity()
  // reports a change (smoothing moves nodes only), since each call walks every star.
  const std::vector<int32_t>& tets() {
    if (fresh_) return tets_;
    fresh_ = true;
    if (tet_mark_.size() < static_cast<size_t>(mesh_.tet_slot_count())) {
      reserve_with_headroom(tet_mark_, static_cast<size_t>(mesh_.tet_slot_count()));
      tet_mark_.resize(static_cast<size_t>(mesh_.tet_slot_count()), 0);
    }
    tets_.clear();
    // A region of many nodes (a refinement pass covers most of the mesh): one scan of the tet
    // slots is cheaper than a walk around each node's star.
    if (kScanFactor * nodes_.size() >= static_cast<size_t>(mesh_.tet_slot_count())) {
      for (int32_t t = 0; t < mesh_.tet_slot_count(); ++t) {
        if (!mesh_.tet_alive(t)) continue;
        const int32_t* n = mesh_.tet(t);
        if (node_mark_[n[0]] || node_mark_[n[1]] || node_mark_[n[2]] || node_mark_[n[3]])
          tets_.push_back(t);
      }
      return tets_;
    }
    for (int32_t v : nodes_) {
      star(v);
      for (int32_t t : star_)
        if (!tet_mark_[t]) {
          tet_mark_[t] = 1;
          tets_.push_back(t);
        }
    }
    for (int32_t t : tets_) tet_mark_[t] = 0;
    return tets_;
  }
  // Flips changed the region's tets (or add_ring its nodes).
  void connectivity_changed() { fresh_ = false; }
  size_t node_count() const { return nodes_.size(); }
  static constexpr size_t kScanFactor = 32;
  const std::vector<int32_t>& nodes() const { return nodes_; }

 private:
  void star(int32_t v) {
    if (visited_.size() < static_cast<size_t>(mesh_.tet_slot_count())) {
      reserve_with_headroom(visited_, static_cast<size_t>(mesh_.tet_slot_count()));
      visited_.resize(static_cast<size_t>(mesh_.tet_slot_count()), 0);
    }
    mesh_.tets_around_node(v, star_, visited_);
  }

  const TetMesh& mesh_;
  std::vector<uint8_t>&node_mark_, &visited_, &tet_mark_;
  std::vector<int32_t>&nodes_, &tets_, &star_;
  bool fresh_ = false;  // tets_ is current
};

// A flip pass over the candidates; the region's tets are stale if it changed any (every
// applied flip reports the nodes of the tets it replaced). Returns whether it flipped.
// The smoother remembers its rejected nodes until their stars change: the flips' nodes are
// reported to it.
bool flip(TopologyPass& topology, Region& region, Smoother& smoother,
          const std::vector<int32_t>& candidates, std::vector<int32_t>& touched_nodes,
          std::vector<int32_t>* changed, std::vector<int32_t>& flipped) {
  const size_t before = touched_nodes.size();
  topology.run(candidates, touched_nodes);
  if (touched_nodes.size() == before) return false;
  region.connectivity_changed();
  flipped.assign(touched_nodes.begin() + before, touched_nodes.end());
  smoother.invalidate(flipped);
  if (changed) changed->insert(changed->end(), flipped.begin(), flipped.end());
  return true;
}

// A smoothing run; returns whether it moved a node. The nodes it moved go to `changed`, in
// the order (and with the repeats) of `nodes`, from the smoother's list of accepted moves.
// `nodes` go to parts.smoothed too (the next call clears their settled flags).
bool smooth(const TetMesh& mesh, Smoother& smoother, const std::vector<int32_t>& nodes,
            Parts& parts, std::vector<int32_t>* changed) {
  std::vector<int32_t>& touched_tets = parts.touched_tets;
  std::vector<uint8_t>& moved_mark = parts.moved_mark;
  // Once each (the lists repeat nodes, and a call's runs repeat them again).
  std::vector<uint8_t>& listed = parts.smoothed_mark;
  if (listed.size() < static_cast<size_t>(mesh.node_count())) {
    reserve_with_headroom(listed, static_cast<size_t>(mesh.node_count()));
    listed.resize(static_cast<size_t>(mesh.node_count()), 0);
  }
  for (int32_t v : nodes)
    if (v >= 0 && v < mesh.node_count() && !listed[v]) {
      listed[v] = 1;
      parts.smoothed.push_back(v);
    }
  touched_tets.clear();
  smoother.run(nodes, touched_tets);
  const std::vector<int32_t>& moved = smoother.moved_nodes();
  if (!changed || moved.empty()) return !moved.empty();
  reserve_with_headroom(moved_mark, static_cast<size_t>(mesh.node_count()));
  moved_mark.resize(static_cast<size_t>(mesh.node_count()), 0);
  for (int32_t v : moved) moved_mark[v] = 1;
  for (int32_t v : nodes)
    if (v >= 0 && v < mesh.node_count() && moved_mark[v]) changed->push_back(v);
  for (int32_t v : moved) moved_mark[v] = 0;
  return true;
}

double max_over(const TetCosts& costs, const std::vector<int32_t>& tets) {
  double worst = 0;
  for (int32_t t : tets) worst = std::max(worst, costs.cost[t]);
  return worst;
}

// The region's lexicographic stage: its max held (a star may rise to the region's max, which is
// at most the mesh's), flips above its median cost, then sum-of-squares smoothing of its nodes.
void distribution_stage(const TetMesh& mesh, TetCosts& costs, Region& region,
                        TopologyPass& topology, Smoother& smoother, Parts& parts,
                        const LocalCycleOptions& options, std::vector<int32_t>* changed) {
  smoother.set_distribution(true, max_over(costs, region.tets()));
  if (!options.distribution_flips) {
    // Without flips the stars do not change between rounds, and a guarded move is a function
    // of its star: a round would retry every node the last one rejected, to the same verdict.
    // One run of all the rounds' sweeps moves the same nodes the same way, without that
    // retry sweep or the star walks and colouring of each round.
    smoother.set_sweeps(options.sweeps * options.distribution_rounds);
    smooth(mesh, smoother, region.nodes(), parts, changed);
    smoother.set_sweeps(options.sweeps);
    smoother.set_distribution(false);
    return;
  }
  std::vector<double> region_costs;
  std::vector<int32_t>& candidates = parts.candidates;
  std::vector<int32_t>& touched_nodes = parts.touched_nodes;
  for (int round = 0; round < options.distribution_rounds; ++round) {
    const std::vector<int32_t>& tets = region.tets();
    if (options.distribution_flips && !tets.empty()) {
      region_costs.clear();
      for (int32_t t : tets) region_costs.push_back(costs.cost[t]);
      std::nth_element(region_costs.begin(), region_costs.begin() + region_costs.size() / 2,
                       region_costs.end());
      const double median = region_costs[region_costs.size() / 2];
      candidates.clear();
      for (int32_t t : tets)
        if (costs.cost[t] > median) candidates.push_back(t);
      touched_nodes.clear();
      flip(topology, region, smoother, candidates, touched_nodes, changed, parts.flipped);
    }
    if (!smooth(mesh, smoother, region.nodes(), parts, changed)) break;
  }
  smoother.set_distribution(false);
}

}  // namespace

LocalCycleReport local_cycle(TetMesh& mesh, TetCosts& costs, const std::vector<int32_t>& seeds,
                             const LocalCycleOptions& options, std::vector<int32_t>* changed_nodes,
                             LocalCycleWorkspace* workspace) {
  std::optional<LocalCycleWorkspace> own;
  if (!workspace) workspace = &own.emplace();
  Parts& parts = workspace->parts();
  if (parts.in_use || parts.mesh != &mesh || parts.costs != &costs) parts.start_over();
  parts.mesh = &mesh;
  parts.costs = &costs;
  parts.in_use = true;
  LocalCycleReport report;
  Region region(mesh, parts);
  for (int32_t v : seeds) region.add_node(v);
  if (region.node_count() == 0) {
    parts.in_use = false;
    return report;
  }
  for (int r = 0; r < options.rings; ++r) region.add_ring(0);
  report.region_tets = static_cast<int64_t>(region.tets().size());
  report.initial_max_cost = max_over(costs, region.tets());

  TopologyOptions topology_options;
  topology_options.tolerance = options.tolerance;
  topology_options.max_ring = options.max_ring;
  topology_options.boundary_flips = options.boundary_flips;
  topology_options.boundary_flatness = options.boundary_flatness;
  // Multi-face removal makes a new edge between two apexes, often longer than the sizing
  // allows: inside the refinement loop the next pass splits it again, so that the loop hits
  // its pass limit (RefineToSize.GradedSizeWithBoundarySplitsConvergesEverywhere).
  topology_options.multi_face_depth = 0;
  if (!parts.topology) parts.topology.emplace(mesh, costs, topology_options);
  parts.topology->reset(topology_options);  // sizes the arrays on a new one too
  TopologyPass& topology = *parts.topology;
  SmoothingOptions smoothing_options;
  smoothing_options.sweeps = options.sweeps;
  smoothing_options.beta = options.beta;
  smoothing_options.distribution_gain = options.distribution_gain;
  smoothing_options.distribution_skip_below = options.distribution_skip_below;
  // Threads pay off on a large region only (a refinement pass over most of the mesh, the
  // whole-mesh rounds); the mesh is the same for any count.
  const int threads = resolve_thread_count(options.threads);
  smoothing_options.threads = region.node_count() >= kThreadedRegionNodes ? threads : 1;
  // A node rejected at its star is not tried again until a move or flip changes the star:
  // the same verdicts, without the retries of every later cycle.
  smoothing_options.remember_settled = true;
  if (!parts.smoother) parts.smoother.emplace(mesh, costs, smoothing_options);
  // The last call's settled verdicts are of its stars: a new smoother has none.
  parts.smoother->invalidate(parts.smoothed);
  parts.smoother->reset(smoothing_options);
  for (int32_t v : parts.smoothed) parts.smoothed_mark[v] = 0;
  parts.smoothed.clear();
  Smoother& smoother = *parts.smoother;
  topology.set_pool(smoother.pool());

  std::vector<int32_t>& candidates = parts.candidates;
  std::vector<int32_t>& nodes = parts.smooth_nodes;
  std::vector<int32_t>& touched_nodes = parts.touched_nodes;
  std::vector<int32_t>& flipped = parts.flipped;
  // The region's tets above the working threshold (a band below its worst tet, as optimize
  // does, so a region already below the threshold still improves worst-first).
  auto collect = [&] {
    const std::vector<int32_t>& tets = region.tets();
    const double threshold = std::min(options.threshold, 0.8 * max_over(costs, tets));
    candidates.clear();
    for (int32_t t : tets)
      if (costs.cost[t] > threshold) candidates.push_back(t);
  };
  // A cycle that changed nothing leaves the state its verdicts came from: the next cycles and
  // the final flip pass would repeat them, so they are skipped (same mesh, less work).
  bool still = false;
  for (int cycle = 0; cycle < options.cycles; ++cycle) {
    collect();
    if (candidates.empty()) break;
    nodes.clear();
    for (int32_t t : candidates) nodes.insert(nodes.end(), mesh.tet(t), mesh.tet(t) + 4);
    touched_nodes.clear();
    const bool flipped_any =
        flip(topology, region, smoother, candidates, touched_nodes, changed_nodes, flipped);
    nodes.insert(nodes.end(), touched_nodes.begin(), touched_nodes.end());
    // Nodes of flipped-away candidates may be gone from the bad set; the smoother ignores
    // boundary, fixed and isolated nodes itself.
    const bool moved_any = smooth(mesh, smoother, nodes, parts, changed_nodes);
    still = !flipped_any && !moved_any;
    if (still) break;
  }
  touched_nodes.clear();
  if (!still) {
    collect();
    if (!candidates.empty())
      flip(topology, region, smoother, candidates, touched_nodes, changed_nodes, flipped);
  }
  if (options.distribution_rounds > 0)
    distribution_stage(mesh, costs, region, topology, smoother, parts, options, changed_nodes);
  report.final_max_cost = max_over(costs, region.tets());
  report.flips = topology.stats().total();
  report.node_moves = smoother.stats().moves;
  report.distribution_moves = smoother.stats().distribution_moves;
  parts.in_use = false;
  return report;
}

LocalCycleReport whole_mesh_distribution(TetMesh& mesh, TetCosts& costs, int rounds,
                                         LocalCycleOptions options) {
  options.cycles = 0;
  options.rings = 0;
  options.distribution_rounds = rounds;
  costs.refresh_all(mesh);
  std::vector<int32_t> seeds;
  for (int32_t v = 0; v < mesh.node_count(); ++v)
    if (mesh.node_tet(v) >= 0) seeds.push_back(v);
  return local_cycle(mesh, costs, seeds, options);
}

}  // namespace tetmesh::adapt
