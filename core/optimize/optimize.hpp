// The mesh convergence cycle (seed §2.4): cycles of a worst-first topological pass and
// smoothing sweeps, then a final topological pass. Never makes the mesh worse: the final
// max cost is <= the initial one, no tet is inverted, boundary faces, fixed nodes and the
// node count are unchanged.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "mesh/tet_mesh.hpp"
#include "optimize/options.hpp"

namespace tetmesh {

enum class StopReason : int {
  kConverged = 0,      // no tet above the threshold is left / nothing more to do
  kNoImprovement = 1,  // a cycle lowered the max cost by less than min_improvement
  kCycleLimit = 2,     // ran all cycles
  kCancelled = 3,      // the progress callback asked to stop
};
const char* stop_reason_name(StopReason reason);

// The kinds of move, for OptimizeReport::last_improvement.
enum class MoveKind : int {
  kNone = 0,
  kFlip = 1,
  kSmoothing = 2,
  kNodeMoveFlip = 3,
  kFlipFlip = 4,    // lookahead.hpp: two flips together
  kSmoothFlip = 5,  // lookahead.hpp: 2-ring smoothing, then a flip
};

struct OptimizeReport {
  double initial_max_cost = 0, final_max_cost = 0;
  double initial_max_wcn = 0, final_max_wcn = 0;
  int64_t flips_2_3 = 0, flips_3_2 = 0, flips_4_4 = 0;
  int64_t edge_removals = 0;   // rings of 5 and more tets
  int64_t boundary_flips = 0;  // boundary 2-2 and boundary edge flips
  int64_t node_moves = 0;      // accepted node moves, summed over sweeps
  int cycles_run = 0;
  double seconds = 0;
  // Inverted tets before the run and left after it (untangle.hpp runs first on a tangled mesh).
  int64_t initial_inverted = 0, final_inverted = 0;
  StopReason stop_reason = StopReason::kConverged;
  // The rest of the distribution (nearest-rank WCN percentiles over valid tets, smallest
  // dihedral angle), before and after.
  double initial_median_wcn = 0, final_median_wcn = 0;
  double initial_p80_wcn = 0, final_p80_wcn = 0;
  double initial_min_dihedral_deg = 0, final_min_dihedral_deg = 0;
  int64_t distribution_flips = 0;  // flips of the lexicographic stage (in the counts above too)
  int64_t distribution_moves = 0;  // node moves of the lexicographic stage (in node_moves too)
  // 0: median, p80 and min dihedral no worse than the input's. 1: one of them was worse and
  // the max cost not lower, so the input was handed back. 2: one of them is worse, but the max
  // cost is lower, so the result was kept (the max comes first).
  int distribution_fallback = 0;
  // Rounds of the lexicographic stage run, and whether they stopped because the input's
  // median, p80 or min dihedral was out of reach at the last round's rate (not in the C report).
  int distribution_rounds = 0;
  bool distribution_out_of_reach = false;
  // Composite moves: a free node near a stuck worst tet moved so that a flip of the tet opens
  // up (their flips are in the counts above too).
  int64_t node_move_flips = 0;
  // Multi-face removals of 3 and more triangles (multi_face_removal.hpp).
  int64_t multi_face_removals = 0;
  // Lookahead at stalls (lookahead.hpp): (flip, flip) pairs and (2-ring smoothing, flip)
  // moves taken; their flips and node moves are not in the counts above.
  int64_t lookahead_flip_flips = 0;
  int64_t lookahead_smooth_flips = 0;
  // The kind of move that last lowered the max cost (of the max stage; kNone: none did).
  MoveKind last_improvement = MoveKind::kNone;
};

struct ProgressInfo {
  const char* stage;  // "topology", "smoothing", "cycle" (a cycle ended), "final topology"
  int cycle, cycles;
  double fraction;  // of the whole run, [0, 1]
  double max_cost;
  int64_t flips, node_moves;
  double seconds;
};
// Return true to cancel: the run stops at the next safe point, the mesh stays valid and
// no worse than the input, and the report says kCancelled.
using ProgressFn = std::function<bool(const ProgressInfo&)>;

// Log messages, for a caller that wants them; by default nothing is logged anywhere.
enum class LogLevel : int { kError = 0, kWarning = 1, kInfo = 2, kDebug = 3 };
using LogFn = std::function<void(LogLevel level, const std::string& message)>;

// input: optional, a snapshot of `mesh` exactly as passed, which the fallbacks (seed mode, the
// lexicographic objective's) put back; without it optimize takes its own. A caller that keeps
// one anyway (the C API, for its strong guarantee) saves the memory of a second.
OptimizeReport optimize(TetMesh& mesh, const OptimizeOptions& options,
                        const ProgressFn& progress = {}, const LogFn& log = {},
                        const TetMeshSnapshot* input = nullptr);

}  // namespace tetmesh
