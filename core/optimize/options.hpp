// The optimizer's options: the struct optimize() takes, and the table of keys, bounds,
// defaults and docs through which the C API and the CLI set them by name.
#pragma once

#include <string>

namespace tetmesh {

enum class OptimizeMode : int { kDefault = 0, kSeed = 1 };
// kLexicographic: lower the max cost, then with the max held improve the rest of the
// distribution. kMaxOnly: the max cost alone (the first round's behaviour).
enum class OptimizeObjective : int { kLexicographic = 0, kMaxOnly = 1 };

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
  int objective = 0;              // OptimizeObjective (ignored in seed mode)   [0, 1]
  int composite_moves = 1;        // 1: node move + flip at stuck worst tets    [0, 1]
  int multi_face_depth = 3;       // multi-face removal reach, < 2: off          [0, 16]
  int lookahead = 1;              // 1: composite moves of lookahead.hpp at stalls [0, 1]
  int threads = 0;                // smoothing threads, 0: hardware concurrency [0, 256]
  // Sizing fields built from an option set (tetmesh_sizing_create_*), as in SizingParams;
  // the optimizer ignores them.
  double hmin = 0.0;   // floor of the sizes, 0: none                   [0, 1e30]
  double hmax = 0.0;   // cap of the sizes, 0: chosen by the builder    [0, 1e30]
  double hgrad = 1.3;  // gradation factor                              [1, 10]
  // Adaptation (tetmesh_adapt, core/adapt); the optimizer ignores them.
  double hausd = 0.0;     // Hausdorff tolerance of boundary collapses, 0: 1% of the box [0, 1e30]
  int adapt_passes = 20;  // split/collapse passes at most                 [0, 1000]
  // Mesh generation (tetmesh_generate*, generation::GenerateOptions); the optimizer ignores
  // them.
  int mesher = 0;               // generation::Mesher: 0 seed, 1 TetGen      [0, 1]
  double feature_angle = 30.0;  // ridges: dihedral angle this far off flat [0, 180]
  int generate_optimize = 1;    // 1: run the convergence cycle at the end  [0, 1]
  int generate_seed = 1;        // insertion order seed                     [0, 2^31 - 1]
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

}  // namespace tetmesh
