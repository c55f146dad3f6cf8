#include "optimize/optimize.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "common/status.hpp"
#include "common/thread_count.hpp"
#include "optimize/lookahead.hpp"
#include "quality/quality.hpp"
#include "quality/statistics.hpp"
#include "smoothing/smoother.hpp"
#include "smoothing/untangle.hpp"
#include "topology/topology_pass.hpp"

namespace tetmesh {

namespace {

// Rounds of (flips above the median cost, distribution smoothing) after the max stage: at
// least the first, more while the result is still worse than the input in the middle of the
// distribution or the angles and the last round still moved nodes.
// Rounds of fewer sweeps than the max stage's (its flips can still lower the max: the three
// boxes' locked worst tet). One round is enough on every benchmark input for a median, p80
// and min dihedral better than the input's (150k sphere median 1.1265 after one, 1.1130
// after three); the second and third cost a quarter of the run for the middle only.
constexpr int kMinDistributionRounds = 1, kMaxDistributionRounds = 10;
constexpr int kDistributionSweeps = 4;
// Max stage: nodes whose star is below this fraction of the working threshold are not tried
// (most of the max stage's moves went there, and they cannot lower the max). With the
// working band at 0.9 (below), 0.4 kept every benchmark input's max (the rocker arm's fell,
// 9.557 -> 9.515); 0.5 raised the rocker arm's and the 150k sphere's.
constexpr double kSmoothingFloor = 0.4;
// The working band: tets within this fraction of the worst improvable tet's cost start a
// cycle. 0.8 spent most of the late cycles on tets that could not become the max; at 0.9
// the seven benchmark inputs kept their max within the targets with 40% fewer node moves.
constexpr double kWorkingBand = 0.9;
// Tets per parallel batch of the topology pass. Fixed, so the result does not depend on the
// thread count.
constexpr int kTopologyBatch = 512;

// The worst cost among tets with at least one movable node. A tet whose four nodes are all
// on the boundary or fixed can only change by a flip, and when none helps it must not
// stall the rest of the mesh.
double max_free_cost(const TetMesh& mesh, const TetCosts& costs) {
  double worst = 0;
  for (int32_t t = 0; t < mesh.tet_slot_count(); ++t) {
    if (!mesh.tet_alive(t) || costs.cost[t] <= worst) continue;
    const int32_t* n = mesh.tet(t);
    if (mesh.node_movable(n[0]) || mesh.node_movable(n[1]) || mesh.node_movable(n[2]) ||
        mesh.node_movable(n[3]))
      worst = costs.cost[t];
  }
  return worst;
}

// Tets a cycle starts from. The seed uses the fixed threshold c; default mode also takes
// every tet within a band below the worst improvable one, so a mesh already below c keeps
// being improved worst-first instead of being left alone.
double working_threshold(const OptimizeOptions& o, double free_max) {
  if (o.mode == static_cast<int>(OptimizeMode::kSeed)) return o.threshold;
  return std::min(o.threshold, kWorkingBand * free_max);
}

// The tets above the threshold and, unless `nodes` is null, their nodes.
void collect_bad(const TetMesh& mesh, const TetCosts& costs, double threshold,
                 std::vector<int32_t>& tets, std::vector<int32_t>* nodes) {
  for (int32_t t = 0; t < mesh.tet_slot_count(); ++t) {
    if (!mesh.tet_alive(t) || !(costs.cost[t] > threshold)) continue;
    tets.push_back(t);
    if (nodes) nodes->insert(nodes->end(), mesh.tet(t), mesh.tet(t) + 4);
  }
}

// Stuck tets tried for composite moves per cycle: the worst ones only, so the search (a few
// hundred trial positions per tet) stays a small share of a cycle.
constexpr int kCompositeBudget = 32;
// Worst tets the lookahead tries when a cycle stalls.
constexpr int kLookaheadBudget = 32;

// The `count` worst live tets, worst first (ties by slot). A heap of the `count` worst so
// far, not a list of every tet: that list was 4 to 8 bytes a tet at every cycle.
void worst_tets(const TetMesh& mesh, const TetCosts& costs, int count, std::vector<int32_t>& out) {
  out.clear();
  if (count <= 0) return;
  auto worse = [&costs](int32_t a, int32_t b) {
    return costs.cost[a] != costs.cost[b] ? costs.cost[a] > costs.cost[b] : a < b;
  };
  // With `worse` as the order, the heap's top is the least bad of the tets kept.
  for (int32_t t = 0; t < mesh.tet_slot_count(); ++t) {
    if (!mesh.tet_alive(t)) continue;
    if (out.size() < static_cast<size_t>(count)) {
      out.push_back(t);
      std::push_heap(out.begin(), out.end(), worse);
    } else if (worse(t, out.front())) {
      std::pop_heap(out.begin(), out.end(), worse);
      out.back() = t;
      std::push_heap(out.begin(), out.end(), worse);
    }
  }
  std::sort_heap(out.begin(), out.end(), worse);
}

// Appends the live tets of `extra` not yet in `tets`; `mark` is zeroed scratch.
void merge_unique(const TetMesh& mesh, std::vector<int32_t>& tets,
                  const std::vector<int32_t>& extra, std::vector<uint8_t>& mark) {
  mark.assign(mesh.tet_slot_count(), 0);
  for (int32_t t : tets) mark[t] = 1;
  for (int32_t t : extra)
    if (t >= 0 && t < mesh.tet_slot_count() && !mark[t] && mesh.tet_alive(t)) {
      mark[t] = 1;
      tets.push_back(t);
    }
}

quality::MeshQuality quality_of(const TetMesh& mesh, int threads) {
  if (mesh.tet_slot_count() == 0) return {};
  return quality::mesh_quality(mesh.coordinates().data(), mesh.node_count(), mesh.tet(0),
                               mesh.tet_slot_count(), threads);
}

// The lexicographic objective's promise: the middle of the distribution and the smallest
// angle are no worse than the input's.
bool distribution_no_worse(const quality::MeshQuality& input, const quality::MeshQuality& now) {
  return now.wcn.median <= input.wcn.median && now.wcn.p80 <= input.wcn.p80 &&
         now.min_dihedral_deg >= input.min_dihedral_deg;
}

// Whether the rounds left can still bring every measure the input beats back to the input's,
// going on at the last round's rate (a round's gain shrinks from round to round). A generated
// mesh's median sits at the BCC tiling's 1.054 and no smoothing reaches it again: the S09 mesh
// gained 0.0051, 0.0013, 0.0004 of a 0.02 gap in its second to fourth rounds, 7 s a round.
bool distribution_within_reach(const quality::MeshQuality& input,
                               const quality::MeshQuality& before, const quality::MeshQuality& now,
                               int rounds_left) {
  auto reachable = [rounds_left](double gap, double gain) {
    return !(gap > 0) || (gain > 0 && gain * rounds_left >= gap);
  };
  return reachable(now.wcn.median - input.wcn.median, before.wcn.median - now.wcn.median) &&
         reachable(now.wcn.p80 - input.wcn.p80, before.wcn.p80 - now.wcn.p80) &&
         reachable(input.min_dihedral_deg - now.min_dihedral_deg,
                   now.min_dihedral_deg - before.min_dihedral_deg);
}

// The cost at the given fraction of the sorted live costs (nearest rank). The copy is freed
// on return, before the passes that follow allocate.
double cost_quantile(const TetMesh& mesh, const TetCosts& costs, double fraction) {
  std::vector<double> scratch;
  scratch.reserve(static_cast<size_t>(mesh.live_tet_count()));
  for (int32_t t = 0; t < mesh.tet_slot_count(); ++t)
    if (mesh.tet_alive(t)) scratch.push_back(costs.cost[t]);
  if (scratch.empty()) return 0;
  const size_t k = std::min(scratch.size() - 1, static_cast<size_t>(fraction * scratch.size()));
  std::nth_element(scratch.begin(), scratch.begin() + k, scratch.end());
  return scratch[k];
}

}  // namespace

OptimizeReport optimize(TetMesh& mesh, const OptimizeOptions& options, const ProgressFn& progress,
                        const LogFn& log, const TetMeshSnapshot* input) {
  for (int i = 0, n = 0; i < (option_specs(&n), n); ++i) {
    const OptionSpec& s = option_specs(nullptr)[i];
    const double v = get_option(options, s.key);
    if (!(v >= s.min_value && v <= s.max_value))
      fail(Status::kInvalidArgument,
           std::string("option '") + s.key + "' = " + std::to_string(v) + " is out of bounds");
  }
  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const bool seed_mode = options.mode == static_cast<int>(OptimizeMode::kSeed);
  const bool lexicographic =
      !seed_mode && options.objective == static_cast<int>(OptimizeObjective::kLexicographic);

  // Nodes and tets along a space-filling curve while optimizing, so star walks, ring
  // rotations and cost evaluations touch nearby memory (measured on a 1M-tet mesh, see the
  // README's benchmark notes). The caller's node numbering is restored at the end.
  // Measured in the caller's tet order, like the caller's own statistics of the input.
  const int threads = resolve_thread_count(options.threads);
  const quality::MeshQuality input_quality = quality_of(mesh, threads);
  // The seed's smoothing has no guard, and the lexicographic objective promises a middle of
  // the distribution no worse than the input's: keep the input to fall back on, as a
  // snapshot (half the memory of a copy), the caller's if it has one.
  const bool keep_input = seed_mode || lexicographic;
  TetMeshSnapshot own_input;
  if (keep_input && !input) own_input = mesh.snapshot();
  // True once own_input holds the untangled mesh in the working order (a tangled input).
  bool input_in_working_order = false;
  const std::vector<int32_t> spatial_id = mesh.spatial_node_order();
  mesh.renumber_nodes(spatial_id);
  // Puts the caller's numbering back on every way out, an exception included.
  struct CallerNumbering {
    TetMesh& mesh;
    const std::vector<int32_t>& spatial_id;
    ~CallerNumbering() {
      try {
        std::vector<int32_t> caller_id(spatial_id.size());
        for (size_t v = 0; v < spatial_id.size(); ++v)
          caller_id[spatial_id[v]] = static_cast<int32_t>(v);
        mesh.renumber_nodes(caller_id);
      } catch (...) {
        // Out of memory while unwinding: nothing better to do than leave the numbering.
      }
    }
  } caller_numbering{mesh, spatial_id};
  mesh.compact_spatially();
  TetCosts costs;
  costs.cost_fn = seed_mode ? quality::cost_seed : quality::cost;
  costs.refresh_all(mesh);
  OptimizeReport report;
  report.initial_median_wcn = input_quality.wcn.median;
  report.initial_p80_wcn = input_quality.wcn.p80;
  report.initial_min_dihedral_deg = input_quality.min_dihedral_deg;
  report.initial_max_cost = costs.max_cost(mesh);
  report.initial_max_wcn = quality::wcn_of_cost(report.initial_max_cost);
  auto say = [&log](LogLevel level, const std::string& message) {
    if (log) log(level, message);
  };
  // A tangled mesh (its nodes moved, e.g. with a boundary) is untangled first.
  const UntangleStats untangled = untangle(mesh);
  report.initial_inverted = untangled.initial_inverted;
  if (untangled.initial_inverted > 0) {
    costs.refresh_all(mesh);
    // The seed mode's fallback hands back the untangled mesh, not the tangled input.
    if (keep_input) {
      own_input = mesh.snapshot();
      input_in_working_order = true;
    }
    say(LogLevel::kInfo, "untangle: " + std::to_string(untangled.initial_inverted) +
                             " inverted tets, " + std::to_string(untangled.final_inverted) +
                             " left after " + std::to_string(untangled.sweeps) + " sweeps (" +
                             std::to_string(untangled.seed_moves) + " seed smoother moves, " +
                             std::to_string(untangled.knupp_moves) + " Knupp moves)");
  }
  say(LogLevel::kInfo, "optimize: " + std::to_string(mesh.live_tet_count()) + " tets, " +
                           std::to_string(mesh.node_count()) + " nodes, max WCN " +
                           std::to_string(report.initial_max_wcn) +
                           (seed_mode ? ", seed mode" : ""));
  // The kept input in the working order (the same node numbering and tet slots as the start
  // of the run), for the fallbacks below.
  auto restore_input = [&] {
    if (input_in_working_order) {
      mesh.restore(std::move(own_input));
      return;
    }
    mesh.restore(input ? TetMeshSnapshot(*input) : std::move(own_input));
    mesh.renumber_nodes(spatial_id);
    mesh.compact_spatially();
  };

  TopologyOptions topology_options;
  topology_options.tolerance = options.tolerance;
  topology_options.max_ring = options.max_ring;
  topology_options.boundary_flips = options.boundary_flips != 0;
  topology_options.seed_ring_triangulation = seed_mode;
  topology_options.requeue_unflagged = !seed_mode;
  // Not one of the seed's moves.
  topology_options.multi_face_depth = seed_mode ? 0 : options.multi_face_depth;
  // Every smoothing run below reports its moves (invalidate_moved).
  topology_options.keep_verdicts = !seed_mode;
  // Flips searched in parallel batches (the seed's one-at-a-time order stays in seed mode).
  topology_options.batch = seed_mode ? 0 : kTopologyBatch;
  // Held so that their memory goes before the final compaction (below).
  std::optional<TopologyPass> topology_holder(std::in_place, mesh, costs, topology_options);
  TopologyPass& topology = *topology_holder;

  SmoothingOptions smoothing_options;
  smoothing_options.sweeps = options.sweeps;
  smoothing_options.beta = options.beta;
  smoothing_options.seed_mode = seed_mode;
  smoothing_options.remember_settled = true;  // every flip below reports its nodes
  smoothing_options.threads = threads;
  std::optional<Smoother> smoother_holder(std::in_place, mesh, costs, smoothing_options);
  Smoother& smoother = *smoother_holder;
  topology.set_pool(smoother.pool());

  bool cancelled = false;
  double current_max = report.initial_max_cost;
  auto report_progress = [&](const char* stage, int cycle) {
    if (!progress || cancelled) return cancelled;
    ProgressInfo info{
        stage,
        cycle,
        options.cycles,
        options.cycles > 0 ? std::min(1.0, static_cast<double>(cycle) / (options.cycles + 1)) : 0.0,
        current_max,
        topology.stats().total(),
        smoother.stats().moves,
        seconds()};
    cancelled = progress(info);
    return cancelled;
  };
  auto cancel_poll = [&] { return report_progress("topology", report.cycles_run); };

  // Which kind of move last lowered the mesh's max cost.
  double last_max = report.initial_max_cost;
  auto note_max = [&](MoveKind kind) {
    const double now = costs.max_cost(mesh);
    if (now < last_max) report.last_improvement = kind;
    last_max = std::min(last_max, now);
  };
  const bool composite = !seed_mode && options.composite_moves != 0;
  LookaheadOptions lookahead_options;
  lookahead_options.tolerance = options.tolerance;
  lookahead_options.max_ring = options.max_ring;
  // Moves below the worst tet changed the later stages' path for nothing (three boxes: 1.9442
  // without the lookahead, 1.9766 with moves at tets below its unfixable worst one).
  lookahead_options.stop_at_first_failure = true;
  std::optional<Lookahead> lookahead_holder(std::in_place, mesh, costs, lookahead_options);
  Lookahead& lookahead = *lookahead_holder;
  const bool use_lookahead = !seed_mode && options.lookahead != 0;
  std::vector<int32_t> candidates, nodes, touched_nodes, touched_tets, stuck, composite_nodes,
      lookahead_nodes;
  std::vector<uint8_t> mark;
  double free_max = max_free_cost(mesh, costs);
  collect_bad(mesh, costs, working_threshold(options, free_max), candidates, &nodes);
  int stalled_cycles = 0;
  // Seconds per stage, for the debug log: where a run's time goes.
  double topology_seconds = 0, smoothing_seconds = 0, composite_seconds = 0;
  double lap = seconds();
  auto end_lap = [&](double& total) {
    const double now = seconds();
    total += now - lap;
    lap = now;
  };
  // Tets whose node moved are re-examined by the next topology pass only above half the
  // working threshold (the seed takes them all). Measured on the benchmark inputs: 0.5 keeps
  // the quality of taking all of them at about half the topology time.
  const double touched_floor = 0.5;
  report.stop_reason = StopReason::kCycleLimit;
  for (int cycle = 1; cycle <= options.cycles && !cancelled; ++cycle) {
    if (candidates.empty() && nodes.empty()) {
      report.stop_reason = StopReason::kConverged;
      break;
    }
    touched_nodes.clear();
    lap = seconds();
    if (!topology.run(candidates, touched_nodes, cancel_poll)) break;
    smoother.invalidate(touched_nodes);
    note_max(MoveKind::kFlip);
    end_lap(topology_seconds);
    nodes.insert(nodes.end(), touched_nodes.begin(), touched_nodes.end());
    if (report_progress("smoothing", cycle)) break;
    touched_tets.clear();
    if (!seed_mode) smoother.set_skip_below(kSmoothingFloor * working_threshold(options, free_max));
    if (!smoother.run(nodes, touched_tets, [&] { return report_progress("smoothing", cycle); }))
      break;
    note_max(MoveKind::kSmoothing);
    topology.invalidate_moved(touched_tets);
    end_lap(smoothing_seconds);
    // The worst tets no flip or node move improved: composite moves around them.
    composite_nodes.clear();
    if (composite) {
      worst_tets(mesh, costs, kCompositeBudget, stuck);
      topology.run_composite(stuck, kCompositeBudget, composite_nodes);
      smoother.invalidate(composite_nodes);
      note_max(MoveKind::kNodeMoveFlip);
      end_lap(composite_seconds);
    }
    report.cycles_run = cycle;
    const double previous_max = current_max, previous_free_max = free_max;
    current_max = costs.max_cost(mesh);
    free_max = max_free_cost(mesh, costs);
    candidates.clear();
    nodes.clear();
    collect_bad(mesh, costs, working_threshold(options, free_max), candidates, &nodes);
    nodes.insert(nodes.end(), composite_nodes.begin(), composite_nodes.end());
    if (!seed_mode) {
      const double floor = touched_floor * working_threshold(options, free_max);
      touched_tets.erase(
          std::remove_if(touched_tets.begin(), touched_tets.end(),
                         [&](int32_t t) { return !mesh.tet_alive(t) || !(costs.cost[t] > floor); }),
          touched_tets.end());
    }
    merge_unique(mesh, candidates, touched_tets, mark);
    say(LogLevel::kDebug,
        "cycle " + std::to_string(cycle) + ": max WCN " +
            std::to_string(quality::wcn_of_cost(current_max)) + ", worst improvable " +
            std::to_string(quality::wcn_of_cost(free_max)) + ", " +
            std::to_string(topology.stats().total()) + " flips, " +
            std::to_string(smoother.stats().moves) + " moves of " +
            std::to_string(smoother.stats().attempts) + " tries (" +
            std::to_string(smoother.stats().skipped_settled) + " settled and " +
            std::to_string(smoother.stats().skipped_good) + " good stars skipped), " +
            std::to_string(seconds()) + " s (topology " + std::to_string(topology_seconds) +
            ", smoothing " + std::to_string(smoothing_seconds) + ", composite " +
            std::to_string(composite_seconds) + ")");
    if (report_progress("cycle", cycle)) break;
    const bool improved = previous_max - current_max >= options.min_improvement ||
                          previous_free_max - free_max >= options.min_improvement;
    stalled_cycles = improved ? 0 : stalled_cycles + 1;
    // Where the loop would end (a second stalled cycle, or the last one): composite moves of
    // depth 2 at the worst tets. Only here, so the run is the same as without them up to
    // that point; moves taken give the cycles another chance.
    if (use_lookahead && (stalled_cycles >= 2 || cycle == options.cycles)) {
      worst_tets(mesh, costs, kLookaheadBudget, stuck);
      lookahead_nodes.clear();
      const int64_t taken = lookahead.run(stuck, lookahead_nodes, [&](LookaheadMove move) {
        note_max(move == LookaheadMove::kFlipFlip ? MoveKind::kFlipFlip : MoveKind::kSmoothFlip);
      });
      if (taken > 0) {
        smoother.invalidate(lookahead_nodes);
        topology.note_changed_nodes(lookahead_nodes);
        nodes.insert(nodes.end(), lookahead_nodes.begin(), lookahead_nodes.end());
        current_max = costs.max_cost(mesh);
        free_max = max_free_cost(mesh, costs);
        std::vector<int32_t> bad;
        collect_bad(mesh, costs, working_threshold(options, free_max), bad, &nodes);
        merge_unique(mesh, candidates, bad, mark);
        stalled_cycles = 0;
      }
    }
    if (stalled_cycles >= 2) {
      report.stop_reason = StopReason::kNoImprovement;
      break;
    }
  }
  if (!cancelled) {
    touched_nodes.clear();
    lap = seconds();
    topology.run(candidates, touched_nodes,
                 [&] { return report_progress("final topology", options.cycles); });
    smoother.invalidate(touched_nodes);
    note_max(MoveKind::kFlip);
    end_lap(topology_seconds);
  }
  say(LogLevel::kDebug, "max stage: " + std::to_string(seconds()) + " s");
  // Lexicographic stage: the max held (no move below raises the mesh's max cost), flips that
  // lower the local max of tets above the median cost, and smoothing that lowers each star's
  // sum of cost^2.
  if (lexicographic && !cancelled) {
    const int64_t flips_before = topology.stats().total();
    // The max is held for the mesh, not per star: a star's worst tet may rise up to the worst
    // improvable tet's cost (not to a locked tet's, which can be far higher). Holding each
    // star's own max left stars whose worst tets tie (the max stage makes many) unable to
    // move, and the median above the input's (V06 with fixed nodes: 1.2015 against 1.1760).
    smoother.set_distribution(true, max_free_cost(mesh, costs));
    smoother.set_sweeps(std::min(options.sweeps, kDistributionSweeps));
    std::vector<int32_t>().swap(nodes);  // the max stage's list; this stage smooths every node
    std::vector<int32_t> all_nodes(mesh.node_count());
    for (int32_t v = 0; v < mesh.node_count(); ++v) all_nodes[v] = v;
    std::optional<quality::MeshQuality> previous_round;
    for (int round = 0; round < kMaxDistributionRounds && !cancelled; ++round) {
      const int64_t moves_before = smoother.stats().distribution_moves;
      if (round >= kMinDistributionRounds) {
        const quality::MeshQuality now = quality_of(mesh, threads);
        say(LogLevel::kDebug, "after distribution round " + std::to_string(round - 1) +
                                  ": median " + std::to_string(now.wcn.median) + " p80 " +
                                  std::to_string(now.wcn.p80) + " min dihedral " +
                                  std::to_string(now.min_dihedral_deg));
        if (distribution_no_worse(input_quality, now)) break;
        if (previous_round && !distribution_within_reach(input_quality, *previous_round, now,
                                                         kMaxDistributionRounds - round)) {
          say(LogLevel::kDebug,
              "distribution rounds stalled: the input's median, p80 and min "
              "dihedral are out of reach at the last round's rate");
          report.distribution_out_of_reach = true;
          break;
        }
        previous_round = now;
      }
      const double floor = cost_quantile(mesh, costs, 0.5);
      candidates.clear();
      collect_bad(mesh, costs, floor, candidates, nullptr);
      touched_nodes.clear();
      ++report.distribution_rounds;
      if (!topology.run(candidates, touched_nodes,
                        [&] { return report_progress("distribution", options.cycles); }))
        break;
      smoother.invalidate(touched_nodes);
      touched_tets.clear();
      if (!smoother.run(all_nodes, touched_tets,
                        [&] { return report_progress("distribution", options.cycles); }))
        break;
      topology.invalidate_moved(touched_tets);
      say(LogLevel::kDebug, "distribution round " + std::to_string(round) + ": " +
                                std::to_string(smoother.stats().distribution_moves - moves_before) +
                                " moves, " + std::to_string(seconds()) + " s");
      if (smoother.stats().distribution_moves == moves_before) break;
    }
    report.distribution_flips = topology.stats().total() - flips_before;
    report.distribution_moves = smoother.stats().distribution_moves;
  }
  if (cancelled) report.stop_reason = StopReason::kCancelled;
  {
    const TopologyStats& t = topology.stats();
    report.node_move_flips = t.node_move_flips;
    report.multi_face_removals = t.multi_face_removals;
    report.flips_2_3 = t.flips_2_3;
    report.flips_3_2 = t.flips_3_2;
    report.flips_4_4 = t.flips_4_4;
    report.edge_removals = t.edge_removals;
    report.boundary_flips = t.boundary_flips;
  }
  report.lookahead_flip_flips = lookahead.stats().flip_flips;
  report.lookahead_smooth_flips = lookahead.stats().smooth_flips;
  report.node_moves = smoother.stats().moves;
  // The passes' per-tet arrays and the work lists are done: free them before the fallbacks
  // and the compaction allocate (the end of a run was its memory peak).
  topology_holder.reset();
  smoother_holder.reset();
  lookahead_holder.reset();
  for (std::vector<int32_t>* v : {&candidates, &nodes, &touched_nodes, &touched_tets, &stuck,
                                  &composite_nodes, &lookahead_nodes})
    std::vector<int32_t>().swap(*v);
  std::vector<uint8_t>().swap(mark);

  current_max = costs.max_cost(mesh);
  if (seed_mode && (current_max > report.initial_max_cost || !mesh.check().ok)) {
    say(LogLevel::kWarning, "seed mode left the mesh worse or invalid; the input is restored");
    restore_input();  // never hand back a worse mesh
    costs.refresh_all(mesh);
    current_max = costs.max_cost(mesh);
  }
  // Untouched tets back in the caller's relative order (their origins survived every
  // reordering), the tets made by flips after them; caller_numbering restores the node ids
  // (of the backup too) on return.
  mesh.compact_by_origin();
  // Measured on the compacted mesh, in the tet order the caller gets.
  quality::MeshQuality final_quality = quality_of(mesh, threads);
  // With inverted input tets the WCN percentiles are over a different set of tets after
  // untangling, so the promise is only about valid inputs.
  // The max cost comes first: a result with a lower max is kept even when the rest of its
  // distribution ends worse than the input's (handing the input back threw away generated
  // meshes' fixed slivers: the bunny's max WCN went back from 11 to 8771). Only a result that
  // did not lower the max and has a worse distribution is replaced by the input.
  if (lexicographic && input_quality.inverted == 0 &&
      !distribution_no_worse(input_quality, final_quality)) {
    if (current_max < report.initial_max_cost) {
      say(LogLevel::kInfo,
          "the result's median/p80 WCN or min dihedral is worse than the input's, its max cost "
          "is lower: kept (max first)");
      report.distribution_fallback = 2;
    } else {
      say(LogLevel::kWarning,
          "the result's median/p80 WCN or min dihedral is worse than the input's and its max "
          "cost is not lower; the input is restored");
      restore_input();
      mesh.compact_by_origin();
      costs.refresh_all(mesh);
      current_max = costs.max_cost(mesh);
      final_quality = quality_of(mesh, threads);
      report.distribution_fallback = 1;
    }
  }
  report.final_median_wcn = final_quality.wcn.median;
  report.final_p80_wcn = final_quality.wcn.p80;
  report.final_min_dihedral_deg = final_quality.min_dihedral_deg;
  report.final_max_cost = current_max;
  report.final_inverted = mesh.inverted_count();
  report.final_max_wcn = quality::wcn_of_cost(current_max);
  report.seconds = seconds();
  say(LogLevel::kInfo, std::string("stopped (") + stop_reason_name(report.stop_reason) +
                           ") after " + std::to_string(report.cycles_run) + " cycles: max WCN " +
                           std::to_string(report.initial_max_wcn) + " -> " +
                           std::to_string(report.final_max_wcn) + " in " +
                           std::to_string(report.seconds) + " s");
  return report;
}

const char* stop_reason_name(StopReason reason) {
  switch (reason) {
    case StopReason::kConverged:
      return "converged";
    case StopReason::kNoImprovement:
      return "no_improvement";
    case StopReason::kCycleLimit:
      return "cycle_limit";
    case StopReason::kCancelled:
      return "cancelled";
  }
  return "unknown";
}

}  // namespace tetmesh
