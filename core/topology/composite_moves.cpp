// TopologyPass's composite moves (topology_pass.hpp): at the worst tets no single flip
// improves, a trial move of one of their free nodes followed by a flip search, kept only when
// the pair lowers the local max. Split from topology_pass.cpp, which holds the flips.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "common/geometry.hpp"
#include "mesh/mesh_faces.hpp"
#include "quality/kernels.hpp"  // cost_inline: the trials' costs without a call
#include "quality/quality.hpp"
#include "topology/topology_pass.hpp"

namespace tetmesh {

int64_t TopologyPass::run_composite(const std::vector<int32_t>& stuck, int budget,
                                    std::vector<int32_t>& touched_nodes) {
  grow_slot_arrays();
  touched_ = &touched_nodes;
  std::vector<int32_t> order;
  for (int32_t t : stuck)
    if (t >= 0 && t < mesh_.tet_slot_count() && mesh_.tet_alive(t)) order.push_back(t);
  // Worst first, ties by slot: a fixed order, so the result is deterministic.
  std::sort(order.begin(), order.end(), [this](int32_t a, int32_t b) {
    return costs_.cost[a] != costs_.cost[b] ? costs_.cost[a] > costs_.cost[b] : a < b;
  });
  const int64_t before = stats_.node_move_flips;
  int tried = 0;
  for (int32_t t : order) {
    if (tried >= budget) break;
    if (!mesh_.tet_alive(t)) continue;  // replaced by an earlier composite move
    ++tried;
    if (improve(t)) continue;  // a plain flip opened up since the tet was listed
    // The worst tet also tries the farther nodes of its nodes' stars (rarely the one that
    // works, but the max is decided there); the others only the nodes that reshape a flip.
    improve_with_node_move(t, tried == 1);
  }
  count_edge_failures_reused();
  return stats_.node_move_flips - before;
}

uint64_t TopologyPass::neighbourhood_signature(int32_t t) {
  // The tets around t's nodes, their nodes and those nodes' positions, and t's cost (FNV-1a
  // over 64-bit words): what a composite search at t reads, but for the far side of the stars
  // of the free nodes it moves, so a repeat is recognized nearly always.
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](uint64_t word) {
    h ^= word;
    h *= 1099511628211ull;
  };
  auto mix_double = [&mix](double x) {
    uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    mix(bits);
  };
  mix_double(costs_.cost[t]);
  for (int k = 0; k < 4; ++k) {
    mesh_.tets_around_node(mesh_.tet(t)[k], star_, visited_);
    for (int32_t u : star_) {
      mix(static_cast<uint64_t>(u));
      for (int j = 0; j < 4; ++j) {
        const int32_t v = mesh_.tet(u)[j];
        mix(static_cast<uint64_t>(v));
        for (int c = 0; c < 3; ++c) mix_double(std::as_const(mesh_).node(v)[c]);
      }
    }
  }
  return h == 0 ? 1 : h;
}

bool TopologyPass::improve_with_node_move(int32_t t, bool far_nodes) {
  const double target = costs_.cost[t];
  if (!(target > options_.tolerance) || !(target < 1)) return false;
  const uint64_t signature = neighbourhood_signature(t) + (far_nodes ? 1 : 0);
  const auto failed = composite_failed_.find(t);
  if (failed != composite_failed_.end() && failed->second == signature)
    return false;  // failed here before, nothing changed
  // Free nodes of the tets sharing an edge with t: the ones whose move reshapes the cavity of
  // a flip of t (a face flip's or an edge removal's tets all share an edge with t). Moving a
  // node further away changes none of those flips, and they were most of the search.
  std::vector<int32_t> free_nodes;
  const int32_t* tn = mesh_.tet(t);
  for (int k = 0; k < 4; ++k) {
    mesh_.tets_around_node(tn[k], star_, visited_);
    for (int32_t u : star_) {
      const int32_t* un = mesh_.tet(u);
      int shared = 0;
      for (int j = 0; j < 4; ++j) shared += local_index(tn, un[j]) >= 0;
      if (shared < 2 && !far_nodes) continue;
      for (int j = 0; j < 4; ++j)
        if (mesh_.node_movable(un[j])) free_nodes.push_back(un[j]);
    }
  }
  std::sort(free_nodes.begin(), free_nodes.end());
  free_nodes.erase(std::unique(free_nodes.begin(), free_nodes.end()), free_nodes.end());
  if (free_nodes.empty()) return false;
  // The flips' "already useless" flags and the cached failures are about the current
  // geometry, not the trial one.
  const bool skip_checked = options_.skip_checked;
  options_.skip_checked = false;
  cache_paused_ = true;
  // A trial moves one node q: a search of t that fails at the current positions and reads no
  // tet holding q fails at every trial position too, and is not repeated. Which searches
  // read such a tet: a face flip t and the tet across the face; an edge removal the tets
  // holding both ends (q near both); a multi-face removal tets holding t's apex or the apex
  // across the face (q near either). `around`: the nodes sharing a tet with each of t's
  // nodes (0-3) and with each apex across t's faces (4-7), the node included.
  uint32_t settled = 0;
  std::array<std::vector<int32_t>, 8> around;
  int32_t apex[4] = {-1, -1, -1, -1};
  if (options_.cache_failed_searches) {
    Candidate unmoved;
    search_flips(t, unmoved, scratch_[0], 0, settled);
    auto nodes_around = [this](int32_t v, std::vector<int32_t>& out) {
      mesh_.tets_around_node(v, star_, visited_);
      out.clear();
      for (int32_t u : star_) out.insert(out.end(), mesh_.tet(u), mesh_.tet(u) + 4);
      std::sort(out.begin(), out.end());
      out.erase(std::unique(out.begin(), out.end()), out.end());
    };
    for (int k = 0; k < 4; ++k) {
      nodes_around(tn[k], around[k]);
      const int32_t nb = mesh_.neighbor(t, k);
      if (nb >= 0) {
        apex[k] = mesh_.tet(nb >> 2)[nb & 3];
        nodes_around(apex[k], around[4 + k]);
      }
    }
  }
  auto unread_by_trials_of = [&](int32_t q) {
    auto near = [&](int i) { return std::binary_search(around[i].begin(), around[i].end(), q); };
    const bool in_t = local_index(tn, q) >= 0;
    uint32_t reading = 0;
    for (int f = 0; f < 4; ++f) {
      if (in_t || apex[f] == q) reading |= 1u << f;
      if (near(f) || (apex[f] >= 0 && near(4 + f))) reading |= 1u << (10 + f);
    }
    for (int e = 0; e < 6; ++e)
      if (near(kLocalEdgeNodes[e][0]) && near(kLocalEdgeNodes[e][1])) reading |= 1u << (4 + e);
    return settled & ~reading;
  };
  static const double kDirections[14][3] = {
      {1, 0, 0},  {-1, 0, 0}, {0, 1, 0},   {0, -1, 0}, {0, 0, 1},   {0, 0, -1},  {1, 1, 1},
      {1, 1, -1}, {1, -1, 1}, {1, -1, -1}, {-1, 1, 1}, {-1, 1, -1}, {-1, -1, 1}, {-1, -1, -1}};
  std::vector<int32_t> node_star;
  std::vector<double> saved_costs, trial_costs;
  std::vector<size_t> check_order;
  const bool inline_cost = costs_.cost_fn == &quality::cost;
  auto trial_cost = [this, inline_cost](int32_t u) {
    const int32_t* n = mesh_.tet(u);
    const TetMesh& mesh = mesh_;
    return quality::detail::cost_through(costs_.cost_fn, inline_cost, mesh.node(n[0]),
                                         mesh.node(n[1]), mesh.node(n[2]), mesh.node(n[3]));
  };
  Candidate flip;
  bool done = false;
  for (int32_t q : free_nodes) {
    mesh_.tets_around_node(q, node_star, visited_);
    double mean_edge = 0;
    for (int32_t u : node_star) {
      const int32_t* n = mesh_.tet(u);
      for (const auto& e : kLocalEdgeNodes)
        mean_edge += norm(load(std::as_const(mesh_).node(n[e[1]])) -
                          load(std::as_const(mesh_).node(n[e[0]])));
    }
    mean_edge /= 6.0 * static_cast<double>(node_star.size());
    saved_costs.resize(node_star.size());
    trial_costs.resize(node_star.size());
    for (size_t i = 0; i < node_star.size(); ++i) saved_costs[i] = costs_.cost[node_star[i]];
    // The order in which a trial checks the star, costliest first: those are the tets a
    // move puts above the target most often.
    check_order.resize(node_star.size());
    for (size_t i = 0; i < node_star.size(); ++i) check_order[i] = i;
    std::stable_sort(check_order.begin(), check_order.end(),
                     [&](size_t l, size_t r) { return saved_costs[l] > saved_costs[r]; });
    double* x = mesh_.node(q);
    const double old[3] = {x[0], x[1], x[2]};
    double best_cost = target - options_.tolerance, best_x[3] = {0, 0, 0};
    bool found = false;
    const uint32_t unchanged_failures = unread_by_trials_of(q);
    uint32_t ignored = 0;
    // Per direction, the star tet that put its last trial out (at a larger step); before
    // the first, the one that put out the last trial in any direction.
    constexpr size_t kNone = SIZE_MAX;
    size_t first_out[14], last_out = 0;
    std::fill(first_out, first_out + 14, kNone);
    for (double scale : {0.3, 0.15, 0.07, 0.03}) {
      for (int direction = 0; direction < 14; ++direction) {
        const double* d = kDirections[direction];
        const double length = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        const double h = scale * mean_edge / length;
        for (int k = 0; k < 3; ++k) x[k] = old[k] + h * d[k];
        // The trial goes on only if every tet of the star stays below the target; most
        // trials do not (those were a tenth of an optimize run). The tet that put out the
        // larger step in the same direction (before any, the last trial's) is checked first,
        // then the rest costliest first: the same test in another order, with 0.69M star
        // costs instead of 1.07M on a 10k-tet optimize (148k trials, 127k of them out).
        bool within = true;
        auto check = [&](size_t i) {
          trial_costs[i] = trial_cost(node_star[i]);
          within = trial_costs[i] < target;
          if (!within) first_out[direction] = last_out = i;
        };
        const size_t out = first_out[direction] != kNone ? first_out[direction] : last_out;
        check(out);
        for (size_t c = 0; c < check_order.size() && within; ++c)
          if (check_order[c] != out) check(check_order[c]);
        if (!within) continue;
        for (size_t i = 0; i < node_star.size(); ++i) costs_.cost[node_star[i]] = trial_costs[i];
        if (search_flips(t, flip, scratch_[0], unchanged_failures, ignored) &&
            flip.max_cost < best_cost) {
          best_cost = flip.max_cost;
          for (int k = 0; k < 3; ++k) best_x[k] = x[k];
          found = true;
        }
        for (size_t i = 0; i < node_star.size(); ++i) costs_.cost[node_star[i]] = saved_costs[i];
      }
      if (found) break;  // the largest step that works: the smaller ones move less
    }
    for (int k = 0; k < 3; ++k) x[k] = found ? best_x[k] : old[k];
    if (!found) continue;
    begin_change();
    for (int32_t u : node_star) {
      costs_.refresh(mesh_, u);
      ++stamp_[u];
      const int32_t* n = mesh_.tet(u);
      touched_->insert(touched_->end(), n, n + 4);
      mark_changed(n, 4);
    }
    if (options_.keep_verdicts) drop_verdicts_near(node_star);
    if (find_flip(t, flip)) {
      apply(flip, *touched_);
      ++stats_.node_move_flips;
      done = true;
    }
    break;
  }
  options_.skip_checked = skip_checked;
  cache_paused_ = false;
  if (!done && mesh_.tet_alive(t))
    composite_failed_[t] = neighbourhood_signature(t) + (far_nodes ? 1 : 0);
  return done;
}

}  // namespace tetmesh
