// The adaptation loop: passes of refinement (edge splits), coarsening (edge collapses) and
// the LSOI cycle toward L = |e| / h in [min_ratio, max_ratio], then the worst-first
// optimizer. Bounded: at most max_passes passes; the report says why it stopped.
// The mesh stays valid throughout, fixed nodes keep their coordinates, and the surface keeps
// its tags, ridges and corners (boundary splits lie on the discrete surface, boundary
// collapses stay within hausd). On return, the mesh is compacted: nodes removed by collapses
// are dropped, untouched tets keep their relative order (new tets follow), tet_origin()
// gives the input tet of each tet (-1 for a new one) and node_origin the input node of each
// node (-1 for a new one).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "adapt/conformity.hpp"
#include "adapt/local_cycle.hpp"
#include "mesh/tet_mesh.hpp"
#include "optimize/optimize.hpp"
#include "sizing/sizing_field.hpp"

namespace tetmesh::adapt {

struct AdaptOptions {
  double min_ratio = kMinConformRatio;
  double max_ratio = kMaxConformRatio;
  int max_passes = 20;
  int collapse_rounds = 6;  // collapse passes per pass (each an independent set)
  // Split passes per pass (each an independent set), for large refinements (V04 grows 200-fold
  // over 20 passes with one). 3 lowered V05's one-pass conformity from 0.930 to 0.914.
  int split_rounds = 1;
  // Converged when a pass changes (splits + collapses) fewer than this fraction of the tets:
  // a split can make an edge a later pass collapses, so exact stillness may never come.
  double converged_fraction = 0.002;
  // The per-pass cycle runs only after a pass that changed (split + collapsed) at least this
  // fraction of the tets; the final optimizer runs anyway. 0: after every pass.
  double pass_optimize_fraction = 0.0;
  double hausd = 0.0;  // Hausdorff tolerance of boundary collapses; 0: 1% of the box extent
  double collapse_max_wcn = 2.0;  // quality bound of the tets a collapse makes
  bool collapse_relocate = true;  // interior collapses may move the survivor to the midpoint
  double ridge_angle_deg = 45.0;
  bool split_boundary = true;
  bool collapse_boundary = true;
  // After each pass, the LSOI cycle on the stars of the pass's split midpoints and collapse
  // survivors and rings around them (local_cycle.hpp): work ~ the changes, not the mesh.
  // Off: the whole-mesh cycle pass_optimize instead. Then the worst-first optimizer at the
  // end. All with boundary flips, which keep the surface geometry (the passes change its
  // triangulation).
  // Then rounds of collapses for quality (collapse_for_quality) at the tets left above
  // collapse_max_wcn, each followed by the local cycle: the needle and cap surface triangles
  // the boundary splits leave, which no flip that keeps the surface geometry removes. Each
  // round also splits the long edges of obtuse boundary triangles under bad tets
  // (quality_split.hpp) and moves the bad tets' nodes, boundary nodes within their flat facet
  // or along their straight ridge (quality_slide.hpp). Up to 3x this many rounds while a
  // round still lowers the worst bad tet or their count.
  int quality_rounds = 4;
  // The longest new edge (in units of the size) a quality collapse may make: at max_ratio,
  // V04's needles and caps (short edge L 0.3-0.7 next to edges near sqrt2) could not collapse.
  double quality_max_ratio = 2.0;
  bool local_pass_cycle = true;
  // After the final optimizer (max-only by default: its whole-mesh lexicographic stage was
  // half of a uniform 8x refinement's time), this many rounds of the local cycle's
  // distribution stage over the whole mesh (pass_cycle's sweeps; 0: none). They hold V05's
  // one-pass conformity, which the max-only optimizer alone lowered from 0.930 to 0.925.
  // Only after a max-only final optimizer: a lexicographic one has its own stage.
  int final_distribution_rounds = 2;
  // Its threads: kFinalOptimizeThreads (the default) takes final_optimize.threads; any other
  // value is the caller's (0: the hardware concurrency, as LocalCycleOptions::threads). Also
  // the threads of the whole-mesh distribution rounds.
  LocalCycleOptions pass_cycle;
  static constexpr int kFinalOptimizeThreads = -1;
  OptimizeOptions pass_optimize;
  OptimizeOptions final_optimize;
  AdaptOptions();
};

// The threads the pass cycles and the whole-mesh distribution rounds run on (the rule at
// AdaptOptions::pass_cycle).
int pass_cycle_threads(const AdaptOptions& options);

enum class AdaptStop : int {
  kConverged = 0,  // no (or fewer than converged_fraction) edges left that an operation changes
  kStalled = 1,    // edges are left outside, but no split or collapse passes its checks
  kPassLimit = 2,  // ran max_passes
  kCancelled = 3,  // the progress callback asked to stop
};
const char* adapt_stop_name(AdaptStop stop);

struct AdaptReport {
  int64_t splits = 0, boundary_splits = 0;
  int64_t collapses = 0, boundary_collapses = 0, relocated_collapses = 0;
  int64_t quality_collapses = 0;  // of collapses, those of the quality rounds
  int64_t quality_splits = 0;     // of (boundary) splits, those of the quality rounds
  int64_t flips = 0, node_moves = 0;
  int passes = 0;
  AdaptStop stop = AdaptStop::kConverged;
  // Short edges the last pass could not collapse, by reason (CollapseReport::rejected_by).
  int64_t collapse_rejected_by[4] = {0, 0, 0, 0};
  RatioStats before, after;
  double max_wcn_before = 0, max_wcn_after = 0;
  int64_t inverted_after = 0;
  int64_t nodes_before = 0, nodes_after = 0, tets_before = 0, tets_after = 0;
  double hausd = 0;  // the tolerance used
  double seconds = 0;
  // Of those, in the splits, the collapses, the per-pass cycles (local or whole-mesh), the
  // quality rounds and the final optimizer.
  double seconds_split = 0, seconds_collapse = 0, seconds_pass_optimize = 0, seconds_quality = 0,
         seconds_final_optimize = 0;
};

struct AdaptProgress {
  int pass, passes;
  int64_t splits, collapses;
  int64_t tets;
  double seconds;
  // This pass's local cycle (zero when it ran none): its region and what it changed.
  int64_t cycle_region_tets = 0, cycle_flips = 0, cycle_moves = 0;
  double cycle_seconds = 0;
  int64_t long_edges_left = 0;  // long edges this pass's splits left (unprotected)
  // Edges out of range: long at the pass's start + short at its collapses' start (after its
  // splits). Late passes that split and collapse about as much still lower it (s150k to 2x
  // finer: -41%, -27%, -19%, -11% in passes 9-12).
  int64_t out_of_range = 0;
};
// Return true to cancel: the loop stops after the current pass (the mesh stays valid).
using AdaptProgressFn = std::function<bool(const AdaptProgress&)>;

// Throws Error(kInvalidArgument) naming the option for out-of-range options, and
// Error(kInvalidMesh) for a mesh with an inverted tet.
AdaptReport adapt_to_size(TetMesh& mesh, const sizing::SizingField& sizing,
                          const AdaptOptions& options, std::vector<int32_t>* node_origin = nullptr,
                          const AdaptProgressFn& progress = {});

}  // namespace tetmesh::adapt
