#include "adapt/refine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "adapt/edge_split.hpp"
#include "adapt/local_cycle.hpp"
#include "adapt/long_edges.hpp"
#include "adapt/mesh_edges.hpp"
#include "common/status.hpp"
#include "insertion/insertion.hpp"
#include "optimize/optimize.hpp"
#include "quality/quality.hpp"

namespace tetmesh::adapt {

const char* refine_stop_name(RefineStop stop) {
  switch (stop) {
    case RefineStop::kConverged:
      return "converged";
    case RefineStop::kStalled:
      return "stalled";
    case RefineStop::kPassLimit:
      return "pass limit";
    case RefineStop::kNoProgress:
      return "no progress";
  }
  return "unknown";
}

namespace {

// A pass's plan: the cavities of an independent set of long edges, and their midpoints.
struct SplitPlan {
  std::vector<EdgeCavity> cavities;
  std::vector<double> midpoints;
};

// An edge refinement leaves alone: on the surface when boundary splits are off, or pinched
// (its cavity is not a simple ring). The planner and both end-of-run counts use this rule.
bool edge_is_protected(const RefineOptions& options, const EdgeCavity& cavity) {
  return (cavity.tagged && !options.split_boundary) || cavity.pinched;
}

// Reusable buffers of the passes: the planner's tet marks (all zero between passes).
struct PlanScratch {
  std::vector<uint8_t> mark;
  std::vector<int32_t> marked;
  EdgeCavity cavity;
};

// Plans the splits of one pass from the long edges, longest first; counts them by why they
// are left.
RefinePass plan_pass(const TetMesh& mesh, const std::vector<LongEdge>& long_edges,
                     const RefineOptions& options, SplitPlan& plan, PlanScratch& s) {
  RefinePass counts;
  counts.long_edges = static_cast<int64_t>(long_edges.size());
  if (s.mark.size() < static_cast<size_t>(mesh.tet_slot_count()))
    s.mark.resize(static_cast<size_t>(mesh.tet_slot_count()), 0);
  s.marked.clear();
  EdgeCavity& cavity = s.cavity;
  for (const LongEdge& e : long_edges) {
    const size_t before = s.marked.size();
    if (!gather_edge_cavity(mesh, e.tet, e.a, e.b, cavity, s.mark, s.marked)) continue;
    auto reject = [&] {
      for (size_t k = before; k < s.marked.size(); ++k) s.mark[s.marked[k]] = 0;
      s.marked.resize(before);
    };
    if (edge_is_protected(options, cavity)) {
      ++counts.protected_edges;
      reject();
      continue;
    }
    counts.max_unprotected_ratio = std::max(counts.max_unprotected_ratio, e.ratio);
    double mid[3];
    edge_midpoint(mesh, e.a, e.b, mid);
    if (!split_keeps_validity(mesh, cavity, mid)) {
      ++counts.invalid;
      reject();
      continue;
    }
    if (!split_shape_acceptable(split_shape(mesh, cavity, mid), options.flat_limit)) {
      ++counts.flat;
      reject();
      continue;
    }
    plan.cavities.push_back(cavity);
    plan.midpoints.insert(plan.midpoints.end(), mid, mid + 3);
  }
  for (int32_t t : s.marked) s.mark[t] = 0;
  s.marked.clear();
  return counts;
}

// Applies the plan. With `touched`, appends the nodes of every split cavity and the midpoints:
// every edge the splits made or removed has one of them as an endpoint.
void apply_plan(TetMesh& mesh, const SplitPlan& plan, RefinePass& counts,
                std::vector<int32_t>* touched) {
  const int32_t count = static_cast<int32_t>(plan.cavities.size());
  if (count == 0) return;
  const int32_t first = mesh.add_nodes(plan.midpoints.data(), count);
  counts.first_node = first;
  SplitScratch scratch;
  for (int32_t i = 0; i < count; ++i) {
    if (touched) {
      for (int32_t t : plan.cavities[i].tets)
        touched->insert(touched->end(), mesh.tet(t), mesh.tet(t) + 4);
      touched->push_back(first + i);
    }
    split_edge(mesh, plan.cavities[i], first + i, scratch);
    counts.boundary_splits += plan.cavities[i].tagged;
  }
  counts.splits = count;
}

// final_counts from the current long edges alone, when one of them is unprotected: then the
// longest edge and the longest unprotected one are both among them, and no edge of the mesh
// needs measuring again. False (report untouched) otherwise.
bool final_counts_from_long_edges(const TetMesh& mesh, const RefineOptions& options,
                                  const LongEdgeSet& long_edges, RefineReport& report) {
  const std::vector<LongEdge>& set = long_edges.edges();
  std::vector<uint8_t> mark(static_cast<size_t>(mesh.tet_slot_count()), 0);
  std::vector<int32_t> marked;
  EdgeCavity cavity;
  int64_t protected_left = 0;
  double max_interior = -1;
  for (const LongEdge& e : set) {
    gather_edge_cavity(mesh, e.tet, e.a, e.b, cavity, mark, marked);
    for (int32_t t : marked) mark[t] = 0;
    marked.clear();
    const bool is_protected = edge_is_protected(options, cavity);
    protected_left += is_protected;
    if (!is_protected && max_interior < 0) max_interior = e.ratio;
  }
  if (max_interior < 0) return false;
  report.max_ratio_after = set.front().ratio;
  report.max_interior_ratio_after = max_interior;
  report.long_left = static_cast<int64_t>(set.size());
  report.protected_left = protected_left;
  return true;
}

// Max L over the unprotected edges, and the long edges left by kind. Only the edges down to
// the longest unprotected one (and every long one) need their cavity, so they are visited
// longest first: the long ones sorted, then the others popped from a heap until an
// unprotected one comes (usually the first: a full sort of S09's 2.6M edges was a third of
// this).
void final_counts(const TetMesh& mesh, const sizing::SizingField& sizing,
                  const RefineOptions& options, RefineReport& report) {
  const std::vector<MeshEdge> edges = unique_edges(mesh);
  const std::vector<double> ratios = edge_ratios(mesh, edges, sizing);
  const auto longer = [&](uint32_t x, uint32_t y) {
    return ratios[x] != ratios[y] ? ratios[x] > ratios[y] : x < y;
  };
  std::vector<uint32_t> long_ones, others;
  for (uint32_t i = 0; i < edges.size(); ++i)
    (ratios[i] > options.max_ratio ? long_ones : others).push_back(i);
  std::sort(long_ones.begin(), long_ones.end(), longer);
  std::vector<uint8_t> mark(static_cast<size_t>(mesh.tet_slot_count()), 0);
  std::vector<int32_t> marked;
  EdgeCavity cavity;
  report.max_ratio_after = 0;
  for (double r : ratios) report.max_ratio_after = std::max(report.max_ratio_after, r);
  report.max_interior_ratio_after = 0;
  report.long_left = 0;
  report.protected_left = 0;
  bool interior_found = false;
  const auto visit = [&](uint32_t i) {
    gather_edge_cavity(mesh, edges[i].tet, edges[i].a, edges[i].b, cavity, mark, marked);
    for (int32_t t : marked) mark[t] = 0;
    marked.clear();
    const bool is_protected = edge_is_protected(options, cavity);
    if (!is_protected && !interior_found) {
      report.max_interior_ratio_after = ratios[i];
      interior_found = true;
    }
    return is_protected;
  };
  for (uint32_t i : long_ones) {
    ++report.long_left;
    report.protected_left += visit(i);
  }
  // The heap's top is the longest (its order is `longer`, ties by index, as the sort's).
  const auto after = [&](uint32_t x, uint32_t y) { return longer(y, x); };
  std::make_heap(others.begin(), others.end(), after);
  for (auto end = others.end(); !interior_found && end != others.begin(); --end) {
    std::pop_heap(others.begin(), end, after);
    visit(*(end - 1));
  }
}

// The stall stop: the last pass made at least 1 / stall_fraction splits, yet the unprotected
// long edges changed by less than stall_fraction of them (either way), and their max L reached
// no new low. Near a graded surface the splits and the cycle then re-make about as many long
// edges as they remove: on S09 every pass from the fifth split ~1,250 edges and moved the
// count by a few dozen, with new lows often enough that the no-progress rule took 15 passes
// (21,154 splits, 62 s). A count that grows fast is the halving of a coarse mesh's longest
// edges, not a stall (RefineToSize.GrowingLongEdgeCountIsNotMistakenForNoProgress).
bool stalled(const RefineOptions& options, int64_t last_splits, int64_t last_unprotected,
             const RefinePass& counts, double lowest_max, int64_t tets) {
  if (!(options.stall_fraction > 0) || last_unprotected < 0) return false;
  const double splits = static_cast<double>(last_splits);
  if (splits * options.stall_fraction < 1) return false;  // too few splits to judge
  // A pass that big a share of the mesh is still reshaping it.
  if (splits >= options.stall_max_split_share * static_cast<double>(tets)) return false;
  const int64_t unprotected = counts.long_edges - counts.protected_edges;
  const double change = std::abs(static_cast<double>(unprotected - last_unprotected));
  return change < options.stall_fraction * splits &&
         !(counts.max_unprotected_ratio < lowest_max * (1 - 1e-3));
}

}  // namespace

RefinePass refine_pass(TetMesh& mesh, const sizing::SizingField& sizing,
                       const RefineOptions& options) {
  LongEdgeSet long_edges(options.max_ratio);
  const double max_ratio = long_edges.rebuild(mesh, sizing);
  SplitPlan plan;
  PlanScratch scratch;
  RefinePass counts = plan_pass(mesh, long_edges.edges(), options, plan, scratch);
  counts.max_ratio = max_ratio;
  apply_plan(mesh, plan, counts, nullptr);
  return counts;
}

RefineReport refine_to_size(TetMesh& mesh, const sizing::SizingField& sizing,
                            const RefineOptions& options) {
  if (!(options.max_ratio > 1.0) || !std::isfinite(options.max_ratio))
    fail(Status::kInvalidArgument, "refine: max_ratio must be a finite number above 1, not " +
                                       std::to_string(options.max_ratio));
  if (!(options.flat_limit >= 1.0))
    fail(Status::kInvalidArgument,
         "refine: flat_limit must be >= 1 (a WCN), not " + std::to_string(options.flat_limit));
  if (options.max_passes < 0)
    fail(Status::kInvalidArgument,
         "refine: max_passes must be >= 0, not " + std::to_string(options.max_passes));
  RefineReport report;
  report.stop = RefineStop::kPassLimit;
  // The cost of every tet, kept current across passes: a split's new tets all hold its
  // midpoint, and the local cycle refreshes what it changes.
  TetCosts costs;
  costs.cost_fn = quality::cost;
  if (options.lsoi_cycle && options.local_cycle) costs.refresh_all(mesh);
  std::vector<int32_t> new_nodes, star, touched;
  // The long edges, measured in full once, then again only at the nodes each pass touched.
  LongEdgeSet long_edges(options.max_ratio);
  report.max_ratio_before = long_edges.rebuild(mesh, sizing);
  PlanScratch plan_scratch;
  SplitPlan plan;
  int64_t fewest_long = std::numeric_limits<int64_t>::max();
  double lowest_max = HUGE_VAL;
  int passes_without_progress = 0;
  int64_t last_unprotected = -1, last_splits = 0;
  for (int pass = 0; pass < options.max_passes; ++pass) {
    plan.cavities.clear();
    plan.midpoints.clear();
    RefinePass counts = plan_pass(mesh, long_edges.edges(), options, plan, plan_scratch);
    if (counts.long_edges > counts.protected_edges && !plan.cavities.empty() &&
        stalled(options, last_splits, last_unprotected, counts, lowest_max,
                mesh.live_tet_count())) {
      report.stop = RefineStop::kNoProgress;  // before this pass's splits: it costs nothing
      break;
    }
    last_unprotected = counts.long_edges - counts.protected_edges;
    touched.clear();
    apply_plan(mesh, plan, counts, &touched);
    report.invalid_skipped += counts.invalid;
    report.flat_skipped += counts.flat;
    if (counts.long_edges == counts.protected_edges) {
      report.stop = RefineStop::kConverged;
      break;
    }
    if (counts.splits == 0) {
      report.stop = RefineStop::kStalled;
      break;
    }
    const int64_t unprotected = counts.long_edges - counts.protected_edges;
    const bool progress =
        unprotected < fewest_long || counts.max_unprotected_ratio < lowest_max * (1 - 1e-3);
    fewest_long = std::min(fewest_long, unprotected);
    lowest_max = std::min(lowest_max, counts.max_unprotected_ratio);
    passes_without_progress = progress ? 0 : passes_without_progress + 1;
    // This pass's splits still get their cycle.
    const bool give_up =
        options.no_progress_passes > 0 && passes_without_progress >= options.no_progress_passes;
    last_splits = counts.splits;
    ++report.passes;
    report.splits += counts.splits;
    report.boundary_splits += counts.boundary_splits;
    if (options.lsoi_cycle && !options.local_cycle) {
      optimize(mesh, lsoi_default_options());  // may change any node: measure all again
      long_edges.rebuild(mesh, sizing);
      if (give_up) {
        report.stop = RefineStop::kNoProgress;
        break;
      }
      continue;
    }
    if (options.lsoi_cycle) {
      new_nodes.resize(static_cast<size_t>(counts.splits));
      std::iota(new_nodes.begin(), new_nodes.end(), counts.first_node);
      for (int32_t v : new_nodes) {
        mesh.tets_around_node(v, star);
        for (int32_t t : star) costs.refresh(mesh, t);
      }
      local_cycle(mesh, costs, new_nodes, options.cycle, &touched);
    }
    long_edges.update(mesh, sizing, touched);
    if (give_up) {
      report.stop = RefineStop::kNoProgress;
      break;
    }
  }
  // The long edges are current here: every exit above either measured them after the pass's
  // changes or left the mesh as they measured it (no split, no cycle).
  if (!final_counts_from_long_edges(mesh, options, long_edges, report))
    final_counts(mesh, sizing, options, report);
  if (options.max_passes == 0) report.max_ratio_before = report.max_ratio_after;
  return report;
}

}  // namespace tetmesh::adapt
