// The mesh convergence cycle (seed §2.4): cycles of a worst-first topological pass and
// smoothing sweeps, then a final topological pass. Never makes the mesh worse: the final
// max cost is <= the initial one, no tet is inverted, boundary faces, fixed nodes and the
// node count are unchanged.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "mesh/tet_mesh.hpp"

namespace tetmesh {

enum class OptimizeMode : int { kDefault = 0, kSeed = 1 };

struct OptimizeOptions {
  int cycles = 10;                // convergence cycles                        [0, 10000]
  int sweeps = 10;                // smoothing sweeps per cycle                [0, 1000]
  double threshold = 0.5;         // cost threshold c: tets above it seed a pass [0, 1]
  double beta = 0.3;              // smoothing step multiplier (x min inradius) [1e-6, 10]
  double tolerance = 1e-6;        // a flip must lower the max cost by this     [0, 0.1]
  int max_ring = 12;              // largest edge ring considered for removal   [3, 64]
  int boundary_flips = 0;         // 1: allow boundary 2-2 / edge flips (keeps the surface) [0,1]
  int mode = 0;                   // OptimizeMode                               [0, 1]
  double min_improvement = 1e-4;  // stop when a cycle lowers max cost less than this [0, 1]
};

// Options by key, for the C API and the CLI. Keys are the member names above.
struct OptionSpec {
  const char* key;
  bool is_integer;
  double default_value, min_value, max_value;
  const char* doc;
};
// The table of all options; *count receives its length.
const OptionSpec* option_specs(int* count);
// Throws Error(kInvalidArgument) naming the key on an unknown key or out-of-bounds value.
void set_option(OptimizeOptions& options, const std::string& key, double value);
double get_option(const OptimizeOptions& options, const std::string& key);

enum class StopReason : int {
  kConverged = 0,      // no tet above the threshold is left / nothing more to do
  kNoImprovement = 1,  // a cycle lowered the max cost by less than min_improvement
  kCycleLimit = 2,     // ran all cycles
  kCancelled = 3,      // the progress callback asked to stop
};
const char* stop_reason_name(StopReason reason);

struct OptimizeReport {
  double initial_max_cost = 0, final_max_cost = 0;
  double initial_max_wcn = 0, final_max_wcn = 0;
  int64_t flips_2_3 = 0, flips_3_2 = 0, flips_4_4 = 0;
  int64_t edge_removals = 0;   // rings of 5 and more tets
  int64_t boundary_flips = 0;  // boundary 2-2 and boundary edge flips
  int64_t node_moves = 0;      // accepted node moves, summed over sweeps
  int cycles_run = 0;
  double seconds = 0;
  StopReason stop_reason = StopReason::kConverged;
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

OptimizeReport optimize(TetMesh& mesh, const OptimizeOptions& options,
                        const ProgressFn& progress = {}, const LogFn& log = {});

}  // namespace tetmesh
