#include "optimize/optimize.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "common/status.hpp"
#include "quality/quality.hpp"
#include "smoothing/smoother.hpp"
#include "topology/topology_pass.hpp"

namespace tetmesh {

namespace {

double wcn_of_cost(double c) { return c < 1 ? 1 / (1 - c) : std::numeric_limits<double>::infinity(); }

// Tets a cycle starts from. The seed uses the fixed threshold c; default mode also takes
// every tet within a band below the current worst, so a mesh already below c keeps being
// improved worst-first instead of being left alone.
double working_threshold(const OptimizeOptions& o, double max_cost) {
  if (o.mode == static_cast<int>(OptimizeMode::kSeed)) return o.threshold;
  return std::min(o.threshold, 0.8 * max_cost);
}

void collect_bad(const TetMesh& mesh, const TetCosts& costs, double threshold,
                 std::vector<int32_t>& tets, std::vector<int32_t>& nodes) {
  for (int32_t t = 0; t < mesh.tet_slot_count(); ++t) {
    if (!mesh.tet_alive(t) || !(costs.cost[t] > threshold)) continue;
    tets.push_back(t);
    nodes.insert(nodes.end(), mesh.tet(t), mesh.tet(t) + 4);
  }
}

}  // namespace

OptimizeReport optimize(TetMesh& mesh, const OptimizeOptions& options, const ProgressFn& progress) {
  for (int i = 0, n = 0; i < (option_specs(&n), n); ++i) {
    const OptionSpec& s = option_specs(nullptr)[i];
    const double v = get_option(options, s.key);
    if (!(v >= s.min_value && v <= s.max_value))
      fail(Status::kInvalidArgument, std::string("option '") + s.key + "' = " + std::to_string(v) + " is out of bounds");
  }
  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const bool seed_mode = options.mode == static_cast<int>(OptimizeMode::kSeed);

  TetCosts costs;
  costs.cost_fn = seed_mode ? quality::cost_seed : quality::cost;
  costs.refresh_all(mesh);
  OptimizeReport report;
  report.initial_max_cost = costs.max_cost(mesh);
  report.initial_max_wcn = wcn_of_cost(report.initial_max_cost);
  // The seed's smoothing has no guard, so keep the input to fall back on.
  TetMesh backup;
  if (seed_mode) backup = mesh;

  TopologyOptions topology_options;
  topology_options.tolerance = options.tolerance;
  topology_options.max_ring = options.max_ring;
  topology_options.boundary_flips = options.boundary_flips != 0;
  topology_options.seed_ring_triangulation = seed_mode;
  TopologyPass topology(mesh, costs, topology_options);

  SmoothingOptions smoothing_options;
  smoothing_options.sweeps = options.sweeps;
  smoothing_options.beta = options.beta;
  smoothing_options.seed_mode = seed_mode;
  Smoother smoother(mesh, costs, smoothing_options);

  bool cancelled = false;
  double current_max = report.initial_max_cost;
  auto report_progress = [&](const char* stage, int cycle) {
    if (!progress || cancelled) return cancelled;
    ProgressInfo info{stage, cycle, options.cycles,
                      options.cycles > 0 ? std::min(1.0, static_cast<double>(cycle) / (options.cycles + 1)) : 0.0,
                      current_max, topology.stats().total(), smoother.stats().moves, seconds()};
    cancelled = progress(info);
    return cancelled;
  };
  auto cancel_poll = [&] { return report_progress("topology", report.cycles_run); };

  std::vector<int32_t> candidates, nodes, touched_nodes, touched_tets;
  collect_bad(mesh, costs, working_threshold(options, current_max), candidates, nodes);
  report.stop_reason = StopReason::kCycleLimit;
  for (int cycle = 1; cycle <= options.cycles && !cancelled; ++cycle) {
    if (candidates.empty() && nodes.empty()) {
      report.stop_reason = StopReason::kConverged;
      break;
    }
    touched_nodes.clear();
    if (!topology.run(candidates, touched_nodes, cancel_poll)) break;
    nodes.insert(nodes.end(), touched_nodes.begin(), touched_nodes.end());
    if (report_progress("smoothing", cycle)) break;
    touched_tets.clear();
    if (!smoother.run(nodes, touched_tets, [&] { return report_progress("smoothing", cycle); })) break;
    report.cycles_run = cycle;
    const double previous_max = current_max;
    current_max = costs.max_cost(mesh);
    candidates.clear();
    nodes.clear();
    collect_bad(mesh, costs, working_threshold(options, current_max), candidates, nodes);
    candidates.insert(candidates.end(), touched_tets.begin(), touched_tets.end());
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    if (report_progress("cycle", cycle)) break;
    if (cycle > 1 && previous_max - current_max < options.min_improvement) {
      report.stop_reason = StopReason::kNoImprovement;
      break;
    }
  }
  if (!cancelled) {
    touched_nodes.clear();
    topology.run(candidates, touched_nodes, [&] { return report_progress("final topology", options.cycles); });
  }
  if (cancelled) report.stop_reason = StopReason::kCancelled;

  current_max = costs.max_cost(mesh);
  if (seed_mode && (current_max > report.initial_max_cost || !mesh.check().ok)) {
    mesh = std::move(backup);  // never hand back a worse mesh
    costs.refresh_all(mesh);
    current_max = costs.max_cost(mesh);
  }
  mesh.compact();
  const TopologyStats& t = topology.stats();
  report.flips_2_3 = t.flips_2_3;
  report.flips_3_2 = t.flips_3_2;
  report.flips_4_4 = t.flips_4_4;
  report.edge_removals = t.edge_removals;
  report.boundary_flips = t.boundary_flips;
  report.node_moves = smoother.stats().moves;
  report.final_max_cost = current_max;
  report.final_max_wcn = wcn_of_cost(current_max);
  report.seconds = seconds();
  return report;
}

}  // namespace tetmesh
