// Node perturbation (seed §2.3): move a node along the descent direction of the worst tet
// around it, the step clipped by beta times the smallest inscribed radius around the node.
//
// Default mode goes past the seed: nodes are moved one at a time (Gauss-Seidel), and a
// move is kept only if the max cost of the node's star drops; otherwise the step is halved
// a few times and finally rejected. So no tet is ever inverted and the mesh's max cost
// never rises. Seed mode is the published Jacobi sweep without that guard.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "common/geometry.hpp"
#include "mesh/tet_mesh.hpp"
#include "quality/tet_costs.hpp"
#include "quality/wide_cost.hpp"
#include "smoothing/worker_pool.hpp"

namespace tetmesh {

struct SmoothingOptions {
  int sweeps = 5;
  double beta = 0.1;
  bool seed_mode = false;
  int halvings = 6;  // default mode: step halvings before a move is rejected
  // Distribution mode (the lexicographic objective's second stage): a move must lower the
  // star's sum of cost^p without raising the star's max cost, instead of lowering the max.
  bool distribution = false;
  double power = 2;
  // Distribution mode: a star's max may rise up to this cost (never above the mesh's max,
  // which the caller passes at most), so stars whose worst tets tie can still move.
  double distribution_cap = 0;
  // Distribution mode: a move must lower the star's sum of cost^p by this fraction of it (a
  // relative margin, so rounding noise does not count as progress and sweeps end).
  double distribution_gain = 1e-9;
  // Distribution mode: a node whose star's worst cost is at or below this is not tried (its
  // star is already good; the work goes to the stars that hold the middle of the
  // distribution back). Negative: every node is tried.
  double distribution_skip_below = -1;
  // Default mode: nodes of one colour of the node graph (no two share a tet) move at once on
  // this many threads; the result does not depend on the count.
  int threads = 1;
  // Default mode: a node whose move was rejected is not tried again by later runs until its
  // star changes (a guarded move is a function of the star, so the verdict would repeat; the
  // result is the same, the work is not). The caller must then report every node whose star
  // it changes through invalidate().
  bool remember_settled = false;
  // Default mode, max objective: a node whose star's worst cost is at or below this is not
  // tried (its move cannot lower the mesh's max; the work goes where the bad tets are). It
  // is tried again once a neighbour's move or a flip lifts its star above.
  double skip_below = -1;
  // Trial costs and gradients (quality::cost only) four tets at a time in AVX2 lanes where the
  // CPU has AVX2: the same values bit for bit, so the same moves. false: one tet at a time.
  bool wide_costs = true;
};

struct SmoothingStats {
  int64_t moves = 0;               // accepted node moves
  int64_t distribution_moves = 0;  // of them, moves for the distribution objective
  int64_t attempts = 0;            // guarded moves tried (accepted or rejected)
  int64_t skipped_good = 0;        // tries left out because the star was below the floor
  // Nodes a run starts without trying, rejected at their present star before
  // (remember_settled); a neighbour's move in the run makes them tried again.
  int64_t skipped_settled = 0;
};

class Smoother {
 public:
  Smoother(TetMesh& mesh, TetCosts& costs, const SmoothingOptions& options);
  ~Smoother();

  // Makes the smoother behave as a new one on the same mesh and costs with `options` (the
  // same results), keeping its per-node and per-slot arrays and its threads (remade only if
  // the count changes): for callers running many short smoothings (local_cycle). The caller
  // must first invalidate() every node given to a run since the smoother was made or last
  // reset (with remember_settled), so none is left settled.
  void reset(const SmoothingOptions& options);

  // Switches between the max objective and the distribution objective (options above).
  void set_skip_below(double floor) { options_.skip_below = floor; }
  void set_sweeps(int sweeps) { options_.sweeps = sweeps; }
  // The smoother's threads (null with one thread or in seed mode), lent to the topology pass
  // between sweeps.
  WorkerPool* pool() const {
    return options_.threads > 1 && !options_.seed_mode ? pool_.get() : nullptr;
  }
  void set_distribution(bool on, double cap = 0) {
    options_.distribution = on;
    options_.distribution_cap = cap;
    settled_.clear();  // verdicts of the other objective
  }

  // Runs the sweeps over `nodes` (duplicates, fixed and boundary nodes are ignored).
  // Appends every tet whose node moved to touched_tets (once per run). Returns false if
  // cancelled between sweeps.
  bool run(const std::vector<int32_t>& nodes, std::vector<int32_t>& touched_tets,
           const std::function<bool()>& cancel = {});

  const SmoothingStats& stats() const { return stats_; }
  // The nodes the last run moved, once per accepted move (a node moved in two sweeps is
  // listed twice), so callers need not compare coordinates.
  const std::vector<int32_t>& moved_nodes() const { return moved_; }
  // With remember_settled: the nodes whose star changed outside the smoother (flips, moves
  // by others) since the last run; they are tried again.
  void invalidate(const std::vector<int32_t>& nodes);

 private:
  // Per-thread scratch of a move, on cache lines of its own (no line shared by two threads'
  // vector headers, written on every trial).
  struct alignas(64) Scratch {
    std::vector<double> trial_costs;
    std::vector<Vec3> gradients;   // of the nearly-worst tets, or of the whole star
    std::vector<int> order;        // star positions in the order a trial evaluates them
    std::vector<int32_t> star;     // a star walk's output
    std::vector<uint8_t> visited;  // a star walk's scratch (one byte a tet slot)
    // colour_nodes: per node of this thread's part, its earlier marked neighbours' indices
    std::vector<int32_t> earlier_neighbours;
    std::vector<int32_t> seen_by;  // colour_nodes: per marked node, the last node that listed it
    // The wide trials: the four points of each star tet in trial order, padded with copies of
    // the last tet to whole groups of four tets.
    std::vector<const double*> trial_points;
  };
  // A move writes only v's position and its star's cached costs, so moves of nodes that
  // share no tet can run at once.
  // kInlineCost: the cost function is quality::cost, evaluated inline in the trials (the
  // same values bit for bit, without an indirect call per tet and trial position).
  // local_max: the star's worst cached cost (the caller has it from the floor test).
  template <bool kInlineCost>
  bool move_guarded(int32_t v, const int32_t* star, int count, double local_max, Scratch& scratch);
  template <bool kInlineCost>
  bool move_distribution(int32_t v, const int32_t* star, int count, Scratch& scratch);
  template <bool kInlineCost>
  double trial_cost(int32_t t) const;
  // Whether this move's trials take the four-lane kernel.
  bool wide_trials(bool inline_cost) const {
    return inline_cost && four_costs_ != nullptr && four_gradients_ != nullptr &&
           options_.wide_costs;
  }
  // scratch.trial_points of the star's tets star[order[0..count)] (order null: star order).
  void fill_trial_points(const int32_t* star, const int* order, int count, Scratch& scratch) const;
  void colour_nodes(const std::vector<int32_t>& marked);
  // The stars of the marked nodes into star_offsets_ / star_tets_, in their order.
  void walk_stars(const std::vector<int32_t>& marked);
  // After a move: the marked nodes of the star (the moved one too) are to be tried again,
  // none is settled.
  void mark_star_changed(const int32_t* star, int count, bool remember);
  void add_touched(const int32_t* tets, int count, std::vector<int32_t>& touched_tets);
  void seed_sweep(const std::vector<int32_t>& nodes, std::vector<int32_t>& touched_tets);

  TetMesh& mesh_;
  TetCosts& costs_;
  SmoothingOptions options_;
  SmoothingStats stats_;
  std::vector<int32_t> star_;
  std::vector<int32_t> star_offsets_, star_tets_;     // stars of the marked nodes (CSR)
  std::vector<int32_t> star_size_;                    // per node, while the stars are walked
  std::vector<uint8_t> visited_;                      // scratch for star walks
  std::vector<uint8_t> marked_;                       // scratch for de-duplicating nodes
  std::vector<uint8_t> touched_mark_;                 // tets already in this run's touched list
  std::vector<Scratch> scratch_;                      // one per thread
  std::vector<int32_t> class_offsets_, class_items_;  // indices into the marked nodes, by colour
  std::vector<int32_t> work_;                         // the items of one class to try
  std::vector<int32_t> node_index_;                   // colour_nodes' scratch, per node
  std::vector<uint8_t> accepted_;                     // per item of work_
  // Per item of work_: the tets its accepted move reports as touched (written by the colour's
  // parallel loop at the item's offset, appended after it in item order).
  std::vector<int32_t> new_touched_, new_touched_offsets_, new_touched_counts_;
  std::unique_ptr<WorkerPool> pool_;  // threads > 1: started once, used by every sweep
  std::vector<uint8_t> settled_;      // per node: rejected at its present star (remember_settled)
  std::vector<int32_t> moved_;        // the last run's accepted moves, by node
  // The AVX2 cost and gradient kernels, chosen once for the CPU (null without AVX2).
  const quality::FourCostsFn four_costs_;
  const quality::FourGradientsFn four_gradients_;
};

}  // namespace tetmesh
