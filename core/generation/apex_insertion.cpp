#include "generation/apex_insertion.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "common/status.hpp"
#include "generation/interior_apex_points.hpp"
#include "insertion/insertion.hpp"
#include "quality/quality.hpp"
#include "quality/surface_bound.hpp"
#include "quality/tet_costs.hpp"

namespace tetmesh::generation {
namespace {

// The costs above the target, worst first. A mesh is better than another when this list is
// no longer and lexicographically smaller: a lower worst tet, or as bad a worst tet and a
// lower second, and so on; a list that is a prefix of the other (fewer tets above) too.
std::vector<double> worst_costs(const TetMesh& mesh, const TetCosts& costs, double target_cost) {
  std::vector<double> out;
  for (int32_t t = 0; t < mesh.tet_slot_count(); ++t)
    if (mesh.tet_alive(t) && costs.cost[t] > target_cost) out.push_back(costs.cost[t]);
  std::sort(out.begin(), out.end(), std::greater<double>());
  return out;
}

bool better(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() <= b.size() &&
         std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end());
}

// The rule for a try that leaves more tets above the target: what it changed (`removed` and
// `added`, worst first, no value in both) must include a worst tet of the mesh (`worst`), and
// its worst new tet must be below that one's WCN by `min_drop` of it (0: never). Ties count:
// of two mirror-image worst tets (S07's poles) each try fixes one, and the max falls with
// the second.
bool much_lower_worst(const std::vector<double>& removed, const std::vector<double>& added,
                      double worst, double min_drop) {
  if (!(min_drop > 0) || removed.empty() || removed.front() < worst) return false;
  const double worst_added = added.empty() ? 0.0 : added.front();
  return quality::wcn_of_cost(worst_added) <=
         (1.0 - min_drop) * quality::wcn_of_cost(removed.front());
}

// The same verdict from what a try changed: the list after it is the list before it without
// `removed` and with `added` (both worst first, no value in both). The lists agree above the
// worst value of either; if that value is a removed one, the list after is smaller there (or
// ends there), if an added one, larger.
bool better_by_change(const std::vector<double>& removed, const std::vector<double>& added) {
  return !removed.empty() && (added.empty() || removed.front() > added.front()) &&
         added.size() <= removed.size();
}

// Drops the values the two lists (worst first) have in common, each as often as both hold it.
void cancel_common(std::vector<double>& a, std::vector<double>& b) {
  size_t i = 0, j = 0, ka = 0, kb = 0;
  while (i < a.size() && j < b.size()) {
    if (a[i] == b[j]) {
      ++i;
      ++j;
    } else if (a[i] > b[j]) {
      a[ka++] = a[i++];
    } else {
      b[kb++] = b[j++];
    }
  }
  while (i < a.size()) a[ka++] = a[i++];
  while (j < b.size()) b[kb++] = b[j++];
  a.resize(ka);
  b.resize(kb);
}

// `list` without `removed` (values it holds) and with `added`, all worst first.
std::vector<double> changed_list(const std::vector<double>& list,
                                 const std::vector<double>& removed,
                                 const std::vector<double>& added) {
  std::vector<double> out;
  out.reserve(list.size() + added.size() - std::min(list.size(), removed.size()));
  size_t r = 0, a = 0;
  for (double c : list) {
    if (r < removed.size() && removed[r] == c) {
      ++r;
      continue;
    }
    while (a < added.size() && added[a] > c) out.push_back(added[a++]);
    out.push_back(c);
  }
  out.insert(out.end(), added.begin() + a, added.end());
  return out;
}

// Keeps or takes back a try at the cost of what it changed. Holds, as of the last kept state,
// the costs and whether each slot was alive, and the list of costs above the target. A try
// runs with the mesh's undo log on; its written slots, its appended slots and the stars of the
// nodes it wrote are all the tets whose cost or life it can have changed (a tet's cost is a
// function of its four nodes), so the list and the costs are brought up to date, or back,
// over those alone.
class TryLedger {
 public:
  // worst: the costs above the target now, worst first (worst_costs).
  TryLedger(const TetMesh& mesh, const TetCosts& costs, double target_cost,
            std::vector<double> worst, double min_drop)
      : target_cost_(target_cost),
        min_drop_(min_drop),
        saved_cost_(costs.cost),
        now_(std::move(worst)) {
    saved_alive_.resize(static_cast<size_t>(mesh.tet_slot_count()));
    for (int32_t t = 0; t < mesh.tet_slot_count(); ++t) saved_alive_[t] = mesh.tet_alive(t);
  }
  const std::vector<double>& worst() const { return now_; }

  // After a try logged in `log` (still logging): keeps it if `changed` and the list got
  // better, else rolls the mesh back and puts the costs back. Returns whether it kept it.
  bool settle(TetMesh& mesh, TetCosts& costs, const TetMeshUndoLog& log, bool changed) {
    collect_touched(mesh, log);
    bool keep = false;
    if (changed) {
      removed_.clear();
      added_.clear();
      for (int32_t t : touched_) {
        if (t < static_cast<int32_t>(saved_alive_.size()) && saved_alive_[t] &&
            saved_cost_[t] > target_cost_)
          removed_.push_back(saved_cost_[t]);
        if (mesh.tet_alive(t) && costs.cost[t] > target_cost_) added_.push_back(costs.cost[t]);
      }
      std::sort(removed_.begin(), removed_.end(), std::greater<double>());
      std::sort(added_.begin(), added_.end(), std::greater<double>());
      cancel_common(removed_, added_);
      keep = better_by_change(removed_, added_);
      if (keep) {
        now_ = changed_list(now_, removed_, added_);
      } else if (!now_.empty() && much_lower_worst(removed_, added_, now_.front(), min_drop_)) {
        keep = true;
        now_ = changed_list(now_, removed_, added_);
      }
    }
    if (keep) {
      mesh.stop_undo_log();
      saved_cost_.resize(costs.cost.size(), -1);
      saved_alive_.resize(static_cast<size_t>(mesh.tet_slot_count()), 0);
      for (int32_t t : touched_) {
        if (t < static_cast<int32_t>(costs.cost.size())) saved_cost_[t] = costs.cost[t];
        saved_alive_[t] = mesh.tet_alive(t);
      }
    } else {
      mesh.rollback_undo_log();
      // Entries past the saved size go with the slots the try appended.
      costs.cost.resize(saved_cost_.size());
      for (int32_t t : touched_)
        if (t < static_cast<int32_t>(saved_cost_.size())) costs.cost[t] = saved_cost_[t];
    }
    return keep;
  }

 private:
  void collect_touched(const TetMesh& mesh, const TetMeshUndoLog& log) {
    touched_.clear();
    if (mark_.size() < static_cast<size_t>(mesh.tet_slot_count()))
      mark_.resize(static_cast<size_t>(mesh.tet_slot_count()), 0);
    auto add = [&](int32_t t) {
      if (!mark_[t]) {
        mark_[t] = 1;
        touched_.push_back(t);
      }
    };
    for (int32_t t : log.written_tet_slots()) add(t);
    for (int32_t t = log.start_tet_slot_count(); t < mesh.tet_slot_count(); ++t) add(t);
    auto add_star = [&](int32_t v) {
      if (mesh.node_tet(v) < 0) return;
      mesh.tets_around_node(v, star_, visited_);
      for (int32_t t : star_) add(t);
    };
    for (int32_t v : log.written_nodes()) add_star(v);
    for (int32_t v = log.start_node_count(); v < mesh.node_count(); ++v) add_star(v);
    for (int32_t t : touched_) mark_[t] = 0;
  }

  double target_cost_;
  double min_drop_;
  std::vector<double> saved_cost_;
  std::vector<uint8_t> saved_alive_;
  std::vector<double> now_, removed_, added_;
  std::vector<int32_t> touched_, star_;
  std::vector<uint8_t> mark_, visited_;
};

// The best apex over tet t's boundary faces: the lowest face bound, and where it is. The
// face's nodes are ordered so that the apex side (best_apex_wcn's positive side) is the tet's.
bool best_boundary_apex(const TetMesh& mesh, int32_t t, double& bound, double apex[3]) {
  bound = HUGE_VAL;
  const int32_t* n = mesh.tet(t);
  for (int f = 0; f < 4; ++f) {
    if (!mesh.face_is_boundary(t, f)) continue;
    int32_t face[3], k = 0;
    for (int c = 0; c < 4; ++c)
      if (c != f) face[k++] = n[c];
    const double *a = mesh.node(face[0]), *b = mesh.node(face[1]), *c = mesh.node(face[2]);
    const double* d = mesh.node(n[f]);
    const double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double ac[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double ad[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
    const double side = ad[0] * (ab[1] * ac[2] - ab[2] * ac[1]) -
                        ad[1] * (ab[0] * ac[2] - ab[2] * ac[0]) +
                        ad[2] * (ab[0] * ac[1] - ab[1] * ac[0]);
    if (side < 0) std::swap(b, c);
    double p[3];
    const double w = quality::best_apex_wcn(a, b, c, p);
    if (w < bound) {
      bound = w;
      std::copy(p, p + 3, apex);
    }
  }
  return std::isfinite(bound);
}

bool has_boundary_face(const TetMesh& mesh, int32_t t) {
  for (int f = 0; f < 4; ++f)
    if (mesh.face_is_boundary(t, f)) return true;
  return false;
}

// The live tet with these four nodes, or -1.
int32_t tet_with_nodes(const TetMesh& mesh, const int32_t nodes[4], std::vector<int32_t>& star) {
  if (mesh.node_tet(nodes[0]) < 0) return -1;
  mesh.tets_around_node(nodes[0], star);
  for (int32_t s : star)
    if (std::is_permutation(mesh.tet(s), mesh.tet(s) + 4, nodes)) return s;
  return -1;
}

}  // namespace

ApexInsertionReport insert_boundary_apexes(TetMesh& mesh, const ApexInsertionOptions& options) {
  if (!(options.target_wcn >= 1.0) || !(options.bound_fraction > 0.0) || options.max_tries < 0 ||
      options.max_failures_in_a_row < 1 ||
      !(options.count_rise_min_drop >= 0 && options.count_rise_min_drop < 1) ||
      options.max_points_per_tet < 1 || options.max_rounds < 1)
    fail(Status::kInvalidArgument,
         "apex insertion: target_wcn must be >= 1, bound_fraction > 0, max_tries >= 0, "
         "max_failures_in_a_row >= 1, count_rise_min_drop in [0, 1), max_points_per_tet >= 1 "
         "and max_rounds >= 1");
  ApexInsertionReport report;
  const double target_cost = 1.0 - 1.0 / options.target_wcn;
  TetCosts costs;
  costs.cost_fn = quality::cost;
  costs.refresh_all(mesh);
  report.max_wcn_before = quality::wcn_of_cost(costs.max_cost(mesh));
  std::vector<double> now = worst_costs(mesh, costs, target_cost);
  report.above_before = static_cast<int64_t>(now.size());

  // Runs change() (false: it did nothing) and keeps its result if better, else puts the mesh
  // back: by the undo log, or (undo_by_copy) from copies of the mesh and the costs.
  TetMesh saved;
  TetCosts saved_costs;
  TetMeshUndoLog log;
  std::optional<TryLedger> ledger;
  if (!options.undo_by_copy)
    ledger.emplace(mesh, costs, target_cost, now, options.count_rise_min_drop);
  // A logging mesh is written by one thread; the cycle's result is the same for any count.
  adapt::LocalCycleOptions cycle = options.cycle;
  if (!options.undo_by_copy) cycle.threads = 1;
  auto attempt = [&](auto&& change) {
    if (ledger) {
      mesh.start_undo_log(log);
      bool changed;
      try {
        changed = change();
      } catch (...) {
        mesh.rollback_undo_log();
        throw;
      }
      return ledger->settle(mesh, costs, log, changed);
    }
    saved = mesh;
    saved_costs = costs;
    bool keep = false;
    if (change()) {
      std::vector<double> after = worst_costs(mesh, costs, target_cost);
      keep = better(after, now);
      if (!keep && !now.empty()) {
        std::vector<double> removed = now, added = after;
        cancel_common(removed, added);
        keep = much_lower_worst(removed, added, now.front(), options.count_rise_min_drop);
      }
      if (keep) now = std::move(after);
    }
    if (!keep) {
      std::swap(mesh, saved);
      std::swap(costs, saved_costs);
    }
    return keep;
  };

  // The tets above the target (in the first pass only those with a boundary face), worst
  // first, by their nodes: a kept try renumbers slots, so a candidate is found again by its
  // nodes.
  struct Candidate {
    double cost;
    int32_t nodes[4];
  };
  std::vector<Candidate> candidates;
  auto gather = [&](bool first_pass) {
    candidates.clear();
    for (int32_t t = 0; t < mesh.tet_slot_count(); ++t) {
      if (!mesh.tet_alive(t) || !(costs.cost[t] > target_cost)) continue;
      if (first_pass && !has_boundary_face(mesh, t)) continue;
      Candidate c{costs.cost[t], {}};
      std::copy(mesh.tet(t), mesh.tet(t) + 4, c.nodes);
      candidates.push_back(c);
    }
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.cost > b.cost; });
  };

  // The cost of the surface's bound on the max (quality::surface_wcn_bound): no tet can do
  // better than its boundary face's best apex.
  std::vector<int32_t> boundary_tris, boundary_tags;
  mesh.boundary_faces(boundary_tris, boundary_tags);
  const std::vector<double>& xyz = mesh.coordinates();
  // Within 1e-6 of it is at it (S03's max 2.578498 is its bound).
  const double bound_wcn =
      quality::surface_wcn_bound(xyz.data(), boundary_tris.data(), boundary_tags.size()).bound;
  // The worst cost above the target now (0: none).
  auto worst_cost = [&] {
    const std::vector<double>& list = ledger ? ledger->worst() : now;
    return list.empty() ? 0.0 : list.front();
  };
  std::vector<int32_t> star;
  std::vector<std::array<double, 3>> points;
  // One workspace for every try's cycle: each would otherwise fill arrays of the whole mesh.
  adapt::LocalCycleWorkspace cycle_workspace;
  ConeScratch cone_scratch;
  // The cycle at a new node, its star's costs refreshed first.
  auto cycle_at = [&](int32_t node) {
    mesh.tets_around_node(node, star);
    for (int32_t s : star) costs.refresh(mesh, s);
    adapt::local_cycle(mesh, costs, {node}, cycle, nullptr, &cycle_workspace);
  };
  // One pass over the candidates: each one's tries in turn until one is kept. The first pass
  // tries each tet's best boundary apex by Bowyer-Watson; the second, at the worst tets while
  // the max is above the surface's bound, the points of interior_candidate_points, each inserted by
  // a cone over a cavity around the tet (insert_by_cone: S07's worst tets at the poles are out of
  // reach of Bowyer-Watson). Returns the tries kept.
  auto pass = [&](bool first_pass) {
    gather(first_pass);
    (first_pass ? report.candidates : report.interior_candidates) +=
        static_cast<int64_t>(candidates.size());
    int64_t tried = 0, kept = 0;
    int failures_in_a_row = 0;
    auto out_of_budget = [&] {
      return tried >= options.max_tries || failures_in_a_row >= options.max_failures_in_a_row;
    };
    for (const Candidate& c : candidates) {
      if (out_of_budget()) break;
      // Still there, and still above the target?
      const int32_t t = tet_with_nodes(mesh, c.nodes, star);
      if (t < 0 || !(costs.cost[t] > target_cost)) continue;
      // The second pass is for a max above the surface's bound only: its tries at tets below
      // the worst, or at a max already at the bound, kept points that pushed the bulk up (S03,
      // at its bound: 69 points, median 1.1468 -> 1.1506, p80 1.2851 -> 1.2959; 4 points at
      // the max, 1.1486 and 1.2887).
      if (!first_pass && (costs.cost[t] < worst_cost() ||
                          !(quality::wcn_of_cost(costs.cost[t]) > bound_wcn * (1 + 1e-6))))
        break;
      const double below = options.bound_fraction * quality::wcn_of_cost(costs.cost[t]);
      points.clear();
      const int64_t kept_before = kept;
      if (first_pass) {
        double bound, apex[3] = {0, 0, 0};
        if (!best_boundary_apex(mesh, t, bound, apex) || !(bound < below)) continue;
        points.push_back({apex[0], apex[1], apex[2]});
      } else {
        interior_candidate_points(mesh, t, below, options.max_points_per_tet, points);
      }
      for (const auto& point : points) {
        if (out_of_budget()) break;
        const bool keep = attempt([&] {
          const int32_t node = mesh.add_nodes(point.data(), 1);
          auto bowyer_watson = [&] {
            PointInserter inserter(mesh);
            inserter.require_float_positive = true;
            inserter.set_hint(t);
            return inserter.insert_bowyer_watson(node).status == InsertStatus::kInserted;
          };
          const bool inserted =
              first_pass ? bowyer_watson()
                         : insert_by_cone(mesh, t, node, options.max_cavity_tets, cone_scratch);
          if (!inserted) {
            ++report.not_inserted;
            return false;
          }
          ++tried;
          cycle_at(node);
          return true;
        });
        kept += keep;
        if (first_pass) failures_in_a_row = keep ? 0 : failures_in_a_row + 1;
        if (keep) break;  // t is gone
      }
      // In the second pass a tet fails once, when all its tries failed.
      if (!first_pass && !points.empty())
        failures_in_a_row = kept > kept_before ? 0 : failures_in_a_row + 1;
    }
    report.tried += tried;
    report.kept += kept;
    if (!first_pass) {
      report.interior_tried += tried;
      report.interior_kept += kept;
    }
    return kept;
  };
  for (int round = 0; round < options.max_rounds; ++round) {
    ++report.rounds;
    pass(true);
    if (!options.interior_points || pass(false) == 0) break;
  }
  // Then, if points were kept, the local cycle at every tet still above the target, boundary
  // or not: the optimizer before this stopped when the plateau held its max, so tets below it
  // were left (S04: 33 interior tets between WCN 2.0 and 2.138). Without a kept point there
  // is no new plateau to get past (and on S07's 26,106 tets above 2 it cost 17 s for nothing).
  // Kept only if better by the same rule (its flips and moves only promise not to raise the
  // max: on S00 it left 2,303 tets above WCN 2 where there were 1,895).
  if (report.kept > 0) {
    std::vector<int32_t> seeds;
    for (int32_t t = 0; t < mesh.tet_slot_count(); ++t)
      if (mesh.tet_alive(t) && costs.cost[t] > target_cost)
        seeds.insert(seeds.end(), mesh.tet(t), mesh.tet(t) + 4);
    std::sort(seeds.begin(), seeds.end());
    seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
    if (!seeds.empty())
      report.cleanup_kept = attempt([&] {
        adapt::local_cycle(mesh, costs, seeds, cycle, nullptr, &cycle_workspace);
        return true;
      });
  }
  report.max_wcn_after = quality::wcn_of_cost(costs.max_cost(mesh));
  report.above_after = static_cast<int64_t>(ledger ? ledger->worst().size() : now.size());
  return report;
}

}  // namespace tetmesh::generation
