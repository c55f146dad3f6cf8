#include "adapt/adapt.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>

#include "adapt/collapse.hpp"
#include "adapt/quality_slide.hpp"
#include "adapt/quality_split.hpp"
#include "adapt/refine.hpp"
#include "common/status.hpp"
#include "insertion/insertion.hpp"
#include "quality/quality.hpp"

namespace tetmesh::adapt {

AdaptOptions::AdaptOptions() : pass_optimize(lsoi_default_options()) {
  pass_cycle.boundary_flips = true;
  // Collapses need a good middle of the distribution, not only a good max: without this stage
  // V05's one-pass conformity fell from 0.923 (whole-mesh lexicographic cycle) to 0.885. Its
  // flips make new long edges, which the next pass splits again.
  pass_cycle.distribution_rounds = 2;
  pass_cycle.distribution_flips = false;
  // A pass's changes are dense (V05's first collapses most of the mesh): a short cycle over
  // one ring. On V05, 2 x 2 and one ring cost 4.1 s CPU for conformity 0.930, the generation
  // defaults (4 x 4, two rings) 5.4 s for 0.921, the whole-mesh cycle 5.9 s for 0.923.
  pass_cycle.cycles = 2;
  pass_cycle.sweeps = 2;
  pass_cycle.rings = 1;
  pass_cycle.threads = kFinalOptimizeThreads;
  pass_optimize.boundary_flips = 1;
  final_optimize.boundary_flips = 1;
  // Multi-face removal makes new edges between two apexes, often longer than the target
  // size: off here, so that the optimizer does not undo the size conformity adapt reaches.
  pass_optimize.multi_face_depth = 0;
  final_optimize.multi_face_depth = 0;
  // The passes' local cycles already ran the distribution stage where the mesh changed; the
  // whole-mesh rounds follow, cheaper, as final_distribution_rounds.
  final_optimize.objective = static_cast<int>(OptimizeObjective::kMaxOnly);
}

const char* adapt_stop_name(AdaptStop stop) {
  switch (stop) {
    case AdaptStop::kConverged:
      return "converged";
    case AdaptStop::kStalled:
      return "stalled";
    case AdaptStop::kPassLimit:
      return "pass limit";
    case AdaptStop::kCancelled:
      return "cancelled";
  }
  return "unknown";
}

int pass_cycle_threads(const AdaptOptions& options) {
  return options.pass_cycle.threads == AdaptOptions::kFinalOptimizeThreads
             ? options.final_optimize.threads
             : options.pass_cycle.threads;
}

namespace {

void validate(const AdaptOptions& o) {
  auto bad = [](const std::string& what) { fail(Status::kInvalidArgument, "adapt: " + what); };
  if (!(o.min_ratio > 0) || !(o.max_ratio > 1) || !std::isfinite(o.max_ratio))
    bad("min_ratio must be > 0 and max_ratio finite and > 1");
  // A collapse must not make an edge that the next pass splits again: collapse below
  // max_ratio / 2 at most.
  if (!(2 * o.min_ratio <= o.max_ratio))
    bad("min_ratio must be at most max_ratio / 2 (" + std::to_string(o.max_ratio / 2) + ")");
  if (o.max_passes < 0) bad("max_passes must be >= 0");
  if (o.pass_cycle.threads < AdaptOptions::kFinalOptimizeThreads)
    bad("pass_cycle.threads must be >= 0, or kFinalOptimizeThreads (-1)");
  if (o.split_rounds < 1) bad("split_rounds must be >= 1");
  if (!(o.converged_fraction >= 0 && o.converged_fraction < 1))
    bad("converged_fraction must be in [0, 1)");
  if (!(o.pass_optimize_fraction >= 0 && o.pass_optimize_fraction <= 1))
    bad("pass_optimize_fraction must be in [0, 1]");
  if (!(o.hausd >= 0) || !std::isfinite(o.hausd)) bad("hausd must be finite and >= 0");
  if (!(o.collapse_max_wcn >= 1)) bad("collapse_max_wcn must be >= 1");
  if (o.quality_rounds < 0) bad("quality_rounds must be >= 0");
  if (o.final_distribution_rounds < 0) bad("final_distribution_rounds must be >= 0");
  if (!(o.quality_max_ratio >= o.max_ratio) || !std::isfinite(o.quality_max_ratio))
    bad("quality_max_ratio must be finite and >= max_ratio");
  if (!(o.ridge_angle_deg > 0 && o.ridge_angle_deg < 180))
    bad("ridge_angle_deg must be in (0, 180)");
}

double box_extent(const TetMesh& mesh) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int32_t v = 0; v < mesh.node_count(); ++v) {
    if (mesh.node_tet(v) < 0) continue;
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], mesh.node(v)[k]);
      hi[k] = std::max(hi[k], mesh.node(v)[k]);
    }
  }
  return std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 0.0});
}

void add_flips(const OptimizeReport& r, AdaptReport& report) {
  report.flips += r.flips_2_3 + r.flips_3_2 + r.flips_4_4 + r.edge_removals + r.boundary_flips;
  report.node_moves += r.node_moves;
}

void bad_tets(const TetMesh& mesh, double bound, std::vector<int32_t>& bad) {
  bad.clear();
  for (int32_t t = 0; t < mesh.tet_slot_count(); ++t) {
    if (!mesh.tet_alive(t)) continue;
    if (quality::tet_wcn(mesh, t) > bound) bad.push_back(t);
  }
}

// Rounds at the tets above the bound: collapses for quality, then splits of the long edges of
// the obtuse boundary triangles left under them, then the local cycle (with its near-coplanar
// boundary flips) around the survivors, the cut points and the bad tets' nodes.
void quality_rounds(TetMesh& mesh, const sizing::SizingField& sizing,
                    const CollapseOptions& length_collapse, const AdaptOptions& options,
                    TetCosts& costs, AdaptReport& report) {
  if (options.quality_rounds == 0) return;
  CollapseOptions collapse = length_collapse;
  collapse.max_ratio = options.quality_max_ratio;
  if (!options.local_pass_cycle) costs.refresh_all(mesh);  // not kept current by the passes
  // The split surface's nodes are chord midpoints, off their planar facet by rounding: with
  // exact flatness no flip could swap the long edge of V04's obtuse cylinder triangles (their
  // neighbours across it are coplanar to 1e-15), whose tets stayed at max WCN 2.056. Only
  // here, so that the passes' meshes stay as they were.
  LocalCycleOptions cycle_options = options.pass_cycle;
  cycle_options.boundary_flatness = std::max(cycle_options.boundary_flatness, 1e-12);
  cycle_options.threads = pass_cycle_threads(options);
  std::vector<int32_t> bad, star, seeds;
  // The node moves (slide_for_quality) come last: once a round changed nothing, or after
  // quality_rounds rounds. Earlier, they lowered tets just below the bound that a later
  // collapse or the final optimizer would have taken further (the uniform 150k case at
  // h = 0.03390001: max WCN 1.844 without them, 1.943 with them from the first round).
  // Then more rounds, up to 3x quality_rounds in all, while a round lowers the worst bad
  // tet's WCN or their count.
  bool slides = false;
  int slide_rounds = 0;
  double last_worst = INFINITY;
  size_t last_count = SIZE_MAX;
  for (int round = 0; round < 3 * options.quality_rounds; ++round) {
    bad_tets(mesh, options.collapse_max_wcn, bad);
    if (bad.empty()) break;
    double worst = 0;
    for (int32_t t : bad) worst = std::max(worst, quality::tet_wcn(mesh, t));
    if (round >= options.quality_rounds) slides = true;
    if (slide_rounds > 0 && !(worst < last_worst - 1e-9) && !(bad.size() < last_count)) break;
    last_worst = worst;
    last_count = bad.size();
    const CollapseReport q = collapse_for_quality(mesh, sizing, collapse, bad);
    report.collapses += q.collapses;
    report.quality_collapses += q.collapses;
    report.boundary_collapses += q.boundary_collapses;
    report.relocated_collapses += q.relocated;
    seeds = q.survivors;
    if (q.collapses > 0) bad_tets(mesh, options.collapse_max_wcn, bad);
    const QualitySplitReport split = split_for_quality(mesh, bad);
    report.splits += split.splits;
    report.boundary_splits += split.splits;
    report.quality_splits += split.splits;
    seeds.insert(seeds.end(), split.new_nodes.begin(), split.new_nodes.end());
    // Then the bad tets' nodes moved, boundary nodes within their facet or along their ridge:
    // the cut points too (a split at the foot of a near-ridge node keeps that node's tets bad).
    QualitySlideReport slide;
    if (slides) {
      if (split.splits > 0) bad_tets(mesh, options.collapse_max_wcn, bad);
      slide = slide_for_quality(mesh, bad, cycle_options.boundary_flatness);
      report.node_moves += slide.moves;
      seeds.insert(seeds.end(), slide.moved.begin(), slide.moved.end());
      ++slide_rounds;
    }
    for (int32_t v : seeds) {
      if (mesh.node_tet(v) < 0) continue;
      mesh.tets_around_node(v, star);
      for (int32_t t : star) costs.refresh(mesh, t);
    }
    for (int32_t t : bad)
      if (mesh.tet_alive(t)) seeds.insert(seeds.end(), mesh.tet(t), mesh.tet(t) + 4);
    const LocalCycleReport cycle = local_cycle(mesh, costs, seeds, cycle_options);
    report.flips += cycle.flips;
    report.node_moves += cycle.node_moves;
    if (q.collapses == 0 && split.splits == 0 && slide.moves == 0 && cycle.flips == 0 &&
        cycle.node_moves == 0) {
      if (slides) break;
      slides = true;
    }
  }
}

}  // namespace

AdaptReport adapt_to_size(TetMesh& mesh, const sizing::SizingField& sizing,
                          const AdaptOptions& options, std::vector<int32_t>* node_origin,
                          const AdaptProgressFn& progress) {
  validate(options);
  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  AdaptReport report;
  report.max_wcn_before = max_wcn(mesh, &report.inverted_after);
  if (report.inverted_after > 0)
    fail(Status::kInvalidMesh, "adapt: the mesh has " + std::to_string(report.inverted_after) +
                                   " inverted or flat tets; untangle it first (optimize)");
  report.before = size_conformity(mesh, sizing);
  report.nodes_before = mesh.node_count();
  report.tets_before = mesh.live_tet_count();
  report.hausd = options.hausd > 0 ? options.hausd : 0.01 * box_extent(mesh);
  mesh.compact();
  mesh.reset_tet_origins();
  const int32_t input_nodes = mesh.node_count();

  RefineOptions refine;
  refine.max_ratio = options.max_ratio;
  refine.split_boundary = options.split_boundary;
  CollapseOptions collapse;
  collapse.min_ratio = options.min_ratio;
  collapse.max_ratio = options.max_ratio;
  collapse.max_wcn = options.collapse_max_wcn;
  collapse.relocate = options.collapse_relocate;
  collapse.collapse_boundary = options.collapse_boundary;
  collapse.hausd = report.hausd;
  collapse.ridge_angle_deg = options.ridge_angle_deg;

  // The cost of every tet, kept current for the local cycle: splits and collapses make new
  // tets only in the stars of their midpoints and survivors, which are refreshed.
  TetCosts costs;
  costs.cost_fn = quality::cost;
  if (options.local_pass_cycle) costs.refresh_all(mesh);
  std::vector<int32_t> seeds, star;

  report.stop = AdaptStop::kPassLimit;
  for (int pass = 0; pass < options.max_passes; ++pass) {
    double t = seconds();
    RefinePass split = refine_pass(mesh, sizing, refine);
    seeds.resize(static_cast<size_t>(split.splits));
    std::iota(seeds.begin(), seeds.end(), split.first_node);
    // More rounds of splits while long edges are left that a round's independent set blocked.
    for (int round = 1; round < options.split_rounds; ++round) {
      if (split.splits == 0 || split.long_edges - split.splits <= split.protected_edges) break;
      const RefinePass more = refine_pass(mesh, sizing, refine);
      for (int64_t i = 0; i < more.splits; ++i)
        seeds.push_back(more.first_node + static_cast<int32_t>(i));
      split.splits += more.splits;
      split.boundary_splits += more.boundary_splits;
      split.long_edges = more.long_edges;
      split.protected_edges = more.protected_edges;
      if (more.splits == 0) break;
    }
    report.seconds_split += seconds() - t;
    t = seconds();
    report.splits += split.splits;
    report.boundary_splits += split.boundary_splits;
    int64_t collapses = 0;
    CollapseReport merged = collapse_pass(mesh, sizing, collapse);
    const int64_t out_of_range = split.long_edges + merged.short_edges;
    for (int round = 0;; ++round) {
      seeds.insert(seeds.end(), merged.survivors.begin(), merged.survivors.end());
      collapses += merged.collapses;
      report.boundary_collapses += merged.boundary_collapses;
      report.relocated_collapses += merged.relocated;
      if (merged.collapses == 0 || round + 1 >= std::max(1, options.collapse_rounds)) break;
      merged = collapse_candidates(mesh, sizing, collapse, merged.left, &merged.left_settled);
    }
    report.collapses += collapses;
    report.seconds_collapse += seconds() - t;
    std::copy(merged.rejected_by, merged.rejected_by + 4, report.collapse_rejected_by);
    const int64_t changes = split.splits + collapses;
    if (changes == 0) {
      const bool left = split.long_edges > split.protected_edges || merged.rejected > 0;
      report.stop = left ? AdaptStop::kStalled : AdaptStop::kConverged;
      break;
    }
    ++report.passes;
    t = seconds();
    LocalCycleReport pass_cycle_report;
    const int64_t long_left = split.long_edges - split.splits - split.protected_edges;
    if (static_cast<double>(changes) >=
        options.pass_optimize_fraction * static_cast<double>(mesh.live_tet_count())) {
      if (options.local_pass_cycle) {
        for (int32_t v : seeds) {
          if (mesh.node_tet(v) < 0) continue;  // removed by a later collapse
          mesh.tets_around_node(v, star);
          for (int32_t t : star) costs.refresh(mesh, t);
        }
        LocalCycleOptions pass_cycle = options.pass_cycle;
        pass_cycle.threads = pass_cycle_threads(options);
        pass_cycle_report = local_cycle(mesh, costs, seeds, pass_cycle);
        report.flips += pass_cycle_report.flips;
        report.node_moves += pass_cycle_report.node_moves;
      } else {
        add_flips(optimize(mesh, options.pass_optimize), report);
      }
    }
    const double cycle_seconds = seconds() - t;
    report.seconds_pass_optimize += cycle_seconds;
    if (progress && progress({pass + 1, options.max_passes, report.splits, report.collapses,
                              mesh.live_tet_count(), seconds(), pass_cycle_report.region_tets,
                              pass_cycle_report.flips, pass_cycle_report.node_moves, cycle_seconds,
                              long_left, out_of_range})) {
      report.stop = AdaptStop::kCancelled;
      break;
    }
    if (static_cast<double>(changes) <
        options.converged_fraction * static_cast<double>(mesh.live_tet_count())) {
      report.stop = AdaptStop::kConverged;
      break;
    }
  }
  const double quality_start = seconds();
  quality_rounds(mesh, sizing, collapse, options, costs, report);
  report.seconds_quality = seconds() - quality_start;
  const double final_start = seconds();
  add_flips(optimize(mesh, options.final_optimize), report);
  // A lexicographic final optimizer (e.g. the C API's, given the caller's optimizer options)
  // has its own whole-mesh distribution stage.
  if (options.final_distribution_rounds > 0 &&
      options.final_optimize.objective == static_cast<int>(OptimizeObjective::kMaxOnly)) {
    // The costs are refreshed there: the optimizer does not keep them.
    LocalCycleOptions whole_mesh = options.pass_cycle;
    whole_mesh.threads = pass_cycle_threads(options);
    const LocalCycleReport cycle =
        whole_mesh_distribution(mesh, costs, options.final_distribution_rounds, whole_mesh);
    report.flips += cycle.flips;
    report.node_moves += cycle.node_moves;
  }
  report.seconds_final_optimize = seconds() - final_start;

  const std::vector<int32_t> old_id = mesh.drop_isolated_nodes();
  mesh.compact_by_origin();
  if (node_origin) {
    node_origin->resize(old_id.size());
    for (size_t v = 0; v < old_id.size(); ++v)
      (*node_origin)[v] = old_id[v] < input_nodes ? old_id[v] : -1;
  }
  report.after = size_conformity(mesh, sizing);
  report.max_wcn_after = max_wcn(mesh, &report.inverted_after);
  report.nodes_after = mesh.node_count();
  report.tets_after = mesh.live_tet_count();
  report.seconds = seconds();
  return report;
}

}  // namespace tetmesh::adapt
