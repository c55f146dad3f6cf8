// The option table and setting options by key, with bounds and integer checks.
#include "optimize/options.hpp"

#include <cmath>
#include <cstring>
#include <string>

#include "common/status.hpp"

namespace tetmesh {

namespace {

const OptionSpec kSpecs[] = {
    {"cycles", true, 10, 0, 10000, "convergence cycles (topological pass + smoothing sweeps)"},
    {"sweeps", true, 10, 0, 1000, "smoothing sweeps per cycle"},
    {"threshold", false, 0.5, 0, 1, "cost threshold c: tets with a higher cost start each cycle"},
    {"beta", false, 0.3, 1e-6, 10,
     "smoothing step multiplier, times the smallest inradius around a node"},
    {"tolerance", false, 1e-6, 0, 0.1, "a flip must lower the local max cost by more than this"},
    {"max_ring", true, 12, 3, 64, "largest number of tets around an edge considered for removal"},
    {"boundary_flips", true, 0, 0, 1,
     "1: allow boundary flips (they change the boundary triangulation)"},
    {"mode", true, 0, 0, 1, "0: default, 1: the seed's algorithms exactly as published"},
    {"min_improvement", false, 1e-4, 0, 1,
     "stop when a cycle lowers the max cost by less than this"},
    {"objective", true, 0, 0, 1,
     "0: max cost first, then the rest of the distribution with the max held; 1: max cost only"},
    {"composite_moves", true, 1, 0, 1,
     "1: at stuck worst tets, move a nearby free node so that a flip opens up (not in seed mode)"},
    {"multi_face_depth", true, 3, 0, 16,
     "multi-face removal: sandwiched triangles at most this many steps from the start (< 2: "
     "off; not in seed mode)"},
    {"lookahead", true, 1, 0, 1,
     "1: when a cycle stalls, (flip, flip) pairs and 2-ring smoothing + flip at the worst tets "
     "(not in seed mode)"},
    {"threads", true, 0, 0, 256,
     "threads of the optimizer and of the sizing build (0: the hardware concurrency); the result "
     "is the same for any"},
    {"hmin", false, 0, 0, 1e30, "sizing: smallest target edge length (0: no floor)"},
    {"hmax", false, 0, 0, 1e30,
     "sizing: largest target edge length, also the size far away (0: chosen from the data)"},
    {"hgrad", false, 1.3, 1, 10,
     "sizing: gradation factor g, |h(x) - h(y)| <= (g - 1)|x - y| (like MMG's -hgrad)"},
    {"hausd", false, 0, 0, 1e30,
     "adapt: how far a boundary collapse may move the surface (0: 1% of the bounding box)"},
    {"adapt_passes", true, 20, 0, 1000, "adapt: split and collapse passes at most"},
    {"mesher", true, 0, 0, 1, "generation: 0 the seed's pipeline, 1 TetGen (when built in)"},
    {"feature_angle", false, 30, 0, 180,
     "generation: edges whose dihedral angle is more than this off flat are ridges (degrees)"},
    {"generate_optimize", true, 1, 0, 1,
     "generation: 1 runs the convergence cycle on the generated mesh"},
    {"generate_seed", true, 1, 0, 2147483647,
     "generation: seed of the insertion order (the result is deterministic for a seed)"},
};

template <typename Options, typename F>
auto visit(Options& o, const std::string& key, F&& f) {
  if (key == "cycles") return f(o.cycles);
  if (key == "sweeps") return f(o.sweeps);
  if (key == "threshold") return f(o.threshold);
  if (key == "beta") return f(o.beta);
  if (key == "tolerance") return f(o.tolerance);
  if (key == "max_ring") return f(o.max_ring);
  if (key == "boundary_flips") return f(o.boundary_flips);
  if (key == "mode") return f(o.mode);
  if (key == "min_improvement") return f(o.min_improvement);
  if (key == "objective") return f(o.objective);
  if (key == "composite_moves") return f(o.composite_moves);
  if (key == "multi_face_depth") return f(o.multi_face_depth);
  if (key == "lookahead") return f(o.lookahead);
  if (key == "threads") return f(o.threads);
  if (key == "hmin") return f(o.hmin);
  if (key == "hmax") return f(o.hmax);
  if (key == "hgrad") return f(o.hgrad);
  if (key == "hausd") return f(o.hausd);
  if (key == "adapt_passes") return f(o.adapt_passes);
  if (key == "mesher") return f(o.mesher);
  if (key == "feature_angle") return f(o.feature_angle);
  if (key == "generate_optimize") return f(o.generate_optimize);
  if (key == "generate_seed") return f(o.generate_seed);
  fail(Status::kInvalidArgument, "unknown option key '" + key + "'");
}

const OptionSpec& spec(const std::string& key) {
  for (const OptionSpec& s : kSpecs)
    if (key == s.key) return s;
  fail(Status::kInvalidArgument, "unknown option key '" + key + "'");
}

}  // namespace

const OptionSpec* option_specs(int* count) {
  if (count) *count = static_cast<int>(sizeof(kSpecs) / sizeof(kSpecs[0]));
  return kSpecs;
}

void set_option(OptimizeOptions& options, const std::string& key, double value) {
  const OptionSpec& s = spec(key);
  if (!std::isfinite(value) || value < s.min_value || value > s.max_value)
    fail(Status::kInvalidArgument, "option '" + key + "' = " + std::to_string(value) +
                                       " is out of bounds [" + std::to_string(s.min_value) + ", " +
                                       std::to_string(s.max_value) + "]");
  if (s.is_integer && value != std::floor(value))
    fail(Status::kInvalidArgument,
         "option '" + key + "' must be an integer, got " + std::to_string(value));
  visit(options, key,
        [value](auto& member) { member = static_cast<std::decay_t<decltype(member)>>(value); });
}

double get_option(const OptimizeOptions& options, const std::string& key) {
  return visit(options, key, [](const auto& member) { return static_cast<double>(member); });
}

}  // namespace tetmesh
