// The LSOI convergence cycle restricted to where a batch of insertions changed the mesh:
// the stars of the seed nodes (the inserted points) and their rings of neighbour nodes.
// Worst-first flips of the region's tets above a threshold, guarded smoothing (max cost only)
// of their free nodes, a few cycles, then a final flip pass. Work is proportional to the
// region, not to the mesh, so refinement passes of a few hundred splits stay cheap.
//
// Like optimize(): no tet is inverted, the mesh's max cost never rises, the surface geometry
// (its triangulation too, unless boundary_flips), fixed and boundary nodes and the node count
// are unchanged.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "mesh/tet_mesh.hpp"
#include "quality/tet_costs.hpp"

namespace tetmesh::adapt {

// Defaults measured on S05 (fandisk): 2 cycles, 2 sweeps, threshold 0.5 and one ring left the
// final optimize at max WCN 2.335; these reach the surface's bound, 1.8098.
struct LocalCycleOptions {
  int cycles = 4;           // flip + smoothing cycles
  int sweeps = 4;           // smoothing sweeps per cycle
  double threshold = 0.3;   // cost above which a region tet seeds the flips (WCN 1.43)
  double beta = 0.3;        // smoothing step multiplier
  double tolerance = 1e-6;  // a flip must lower the local max cost by this
  int max_ring = 12;        // largest edge ring considered for removal
  int rings = 2;            // rings of nodes around the seeds whose stars form the region
  // Boundary 2-2 and boundary edge flips (they keep the surface geometry): adapt's splits and
  // collapses change the surface's triangulation, generation's refinement does not.
  bool boundary_flips = false;
  double boundary_flatness = 0;  // TopologyOptions::boundary_flatness
  // Then rounds of the lexicographic objective's second stage over the region (optimize's):
  // the region's max held, flips of its tets above its median cost (with distribution_flips)
  // and smoothing of its free nodes that lowers each star's sum of cost^2. Adapt needs it: a
  // better middle of the distribution lets more collapses pass their quality bound.
  int distribution_rounds = 0;
  bool distribution_flips = true;
  // The distribution smoothing's SmoothingOptions::distribution_gain and
  // distribution_skip_below (the generation defaults: every node, any gain above rounding).
  double distribution_gain = 1e-9;
  double distribution_skip_below = -1;
  // The smoother's threads, lent to the flips' batched search too; 0: the hardware
  // concurrency. Used only on a region of a few thousand nodes or more (below that a thread
  // costs more than it saves). The result is the same for any count.
  int threads = 1;
};

struct LocalCycleReport {
  int64_t region_tets = 0;  // tets in the region at the start
  int64_t flips = 0, node_moves = 0;
  int64_t distribution_moves = 0;  // of node_moves, those of the distribution stage
  double initial_max_cost = 0, final_max_cost = 0;  // over the region's tets
};

// What local_cycle keeps from one call to the next: its passes' per-slot and per-node arrays
// (a flip pass's are about 11 bytes a tet slot, zero-filled when made) and the smoother's
// threads. Without one, each call makes and fills them for the whole mesh, whatever its region
// (on a 2.3M-tet mesh, tens of MB a call for a region of a few hundred tets). The results are
// the same with or without it, for any mesh changes between calls (a workspace used with
// another mesh or costs object starts over). Not for two calls at once.
// Worth it for many calls on small regions (apex insertion's tries). Refinement and adapt run
// a few cycles over most of the mesh, where the fills are a small part of a call; keeping the
// arrays there saved no measurable CPU and raised the peak memory (adapt's uniform 150k case:
// 244 -> 294-340 MB), so they do not keep one.
class LocalCycleWorkspace {
 public:
  LocalCycleWorkspace();
  ~LocalCycleWorkspace();
  LocalCycleWorkspace(const LocalCycleWorkspace&) = delete;
  LocalCycleWorkspace& operator=(const LocalCycleWorkspace&) = delete;

  struct Parts;  // local_cycle.cpp's
  Parts& parts() { return *parts_; }

 private:
  std::unique_ptr<Parts> parts_;
};

// `costs` must hold the current cost (quality::cost) of every live tet, and is kept current.
// With `changed_nodes`, appends (with repeats) the nodes of every tet a flip replaced and every
// node it moved: every edge the cycle made, removed or moved has an endpoint among them.
// `workspace`: kept by a caller that runs many cycles (see LocalCycleWorkspace).
LocalCycleReport local_cycle(TetMesh& mesh, TetCosts& costs, const std::vector<int32_t>& seeds,
                             const LocalCycleOptions& options = {},
                             std::vector<int32_t>* changed_nodes = nullptr,
                             LocalCycleWorkspace* workspace = nullptr);

// `rounds` rounds of the distribution stage over every node of the mesh (options' cycles,
// rings and distribution_rounds are ignored): what adapt and generation run after a max-only
// final optimizer. Refreshes `costs` first (costs.cost_fn must be set).
LocalCycleReport whole_mesh_distribution(TetMesh& mesh, TetCosts& costs, int rounds,
                                         LocalCycleOptions options = {});

}  // namespace tetmesh::adapt
