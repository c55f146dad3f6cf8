#include "optimize/lookahead.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/geometry.hpp"
#include "topology/ring_triangulation.hpp"

namespace tetmesh {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

bool contains(const int32_t* n, int32_t v) {
  return n[0] == v || n[1] == v || n[2] == v || n[3] == v;
}

// The other two nodes (x, y) of tet n (positively oriented) that holds a and b, ordered so
// that (a, b, x, y) is an even permutation of n, i.e. positively oriented too.
void ring_pair(const int32_t* n, int32_t a, int32_t b, int32_t& x, int32_t& y) {
  int pos[4], k = 2;
  for (int i = 0; i < 4; ++i) {
    if (n[i] == a)
      pos[0] = i;
    else if (n[i] == b)
      pos[1] = i;
    else
      pos[k++] = i;
  }
  int inversions = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) inversions += pos[i] > pos[j];
  x = n[pos[2]];
  y = n[pos[3]];
  if (inversions % 2) std::swap(x, y);
}

}  // namespace

Lookahead::Lookahead(TetMesh& mesh, TetCosts& costs, const LookaheadOptions& options)
    : mesh_(mesh), costs_(costs), options_(options) {}

int64_t Lookahead::run(const std::vector<int32_t>& stuck, std::vector<int32_t>& touched_nodes,
                       const std::function<void(LookaheadMove)>& on_move) {
  if (costs_.cost.size() < static_cast<size_t>(mesh_.tet_slot_count()))
    costs_.cost.resize(mesh_.tet_slot_count(), -1);
  std::vector<int32_t> order;
  for (int32_t t : stuck)
    if (t >= 0 && t < mesh_.tet_slot_count() && mesh_.tet_alive(t)) order.push_back(t);
  std::sort(order.begin(), order.end(), [this](int32_t a, int32_t b) {
    return costs_.cost[a] != costs_.cost[b] ? costs_.cost[a] > costs_.cost[b] : a < b;
  });
  // Remember the stuck tets by their nodes: slots are reused by the moves below.
  std::vector<int32_t> stuck_nodes;
  for (int32_t t : order) stuck_nodes.insert(stuck_nodes.end(), mesh_.tet(t), mesh_.tet(t) + 4);
  int64_t taken = 0;
  for (size_t i = 0; i < order.size(); ++i) {
    const int32_t t = order[i];
    if (!mesh_.tet_alive(t) || !std::equal(mesh_.tet(t), mesh_.tet(t) + 4, &stuck_nodes[4 * i]))
      continue;  // replaced by an earlier move
    const double target = costs_.cost[t] - options_.tolerance;
    if (!(target > 0) || !(costs_.cost[t] < 1)) continue;
    Flip single;
    if (best_flip_of(t, target, single)) continue;  // the topology pass's business
    ++stats_.tets_tried;
    if (flip_then_flip(t, touched_nodes)) {
      ++stats_.flip_flips;
      ++taken;
      if (on_move) on_move(LookaheadMove::kFlipFlip);
    } else if (smooth_then_flip(t, touched_nodes)) {
      ++stats_.smooth_flips;
      ++taken;
      if (on_move) on_move(LookaheadMove::kSmoothFlip);
    } else if (options_.stop_at_first_failure) {
      break;
    }
  }
  return taken;
}

bool Lookahead::face_flip(int32_t t, int f, double bound, Flip& out) const {
  if (mesh_.face_is_boundary(t, f)) return false;
  const int32_t nb = mesh_.neighbor(t, f);
  if (nb < 0) return false;
  double worst = 0;
  int32_t nodes[12];
  if (!face_flip_tets(mesh_, costs_.cost_fn, t, f, nb, bound, nodes, worst)) return false;
  out.max_cost = worst;
  out.old_tets.assign({t, nb >> 2});
  out.new_nodes.assign(nodes, nodes + 12);
  return true;
}

bool Lookahead::edge_removal(int32_t t, int32_t a, int32_t b, int32_t avoid, double bound,
                             Flip& out) {
  mesh_.edge_ring(t, a, b, ring_, true, options_.max_ring);
  const int n = static_cast<int>(ring_.ring.size());
  if (!ring_.closed || n < 3 || n > options_.max_ring) return false;
  if (std::find(ring_.tets.begin(), ring_.tets.end(), avoid) != ring_.tets.end()) return false;
  RingTriangulator triangulator(mesh_.coordinates().data(), a, b, ring_.ring, costs_.cost_fn);
  RingTriangulation result;
  if (!triangulator.optimal(bound, result)) return false;
  out.max_cost = result.max_cost;
  out.old_tets = ring_.tets;
  triangulator.tets_of(result, out.new_nodes);
  return true;
}

void Lookahead::flips_of(int32_t u, int32_t avoid, double bound, std::vector<Flip>& out) {
  Flip flip;
  for (int f = 0; f < 4; ++f) {
    const int32_t nb = mesh_.neighbor(u, f);
    if (nb < 0 || (nb >> 2) == avoid) continue;
    if (face_flip(u, f, bound, flip)) out.push_back(flip);
  }
  const int32_t n[4] = {mesh_.tet(u)[0], mesh_.tet(u)[1], mesh_.tet(u)[2], mesh_.tet(u)[3]};
  for (const auto& e : kLocalEdgeNodes)
    if (edge_removal(u, n[e[0]], n[e[1]], avoid, bound, flip)) out.push_back(flip);
}

bool Lookahead::best_flip_of(int32_t t, double bound, Flip& best) {
  best.max_cost = kInfinity;
  Flip flip;
  for (int f = 0; f < 4; ++f)
    if (face_flip(t, f, std::min(bound, best.max_cost), flip)) best = flip;
  const int32_t n[4] = {mesh_.tet(t)[0], mesh_.tet(t)[1], mesh_.tet(t)[2], mesh_.tet(t)[3]};
  for (const auto& e : kLocalEdgeNodes)
    if (edge_removal(t, n[e[0]], n[e[1]], -1, std::min(bound, best.max_cost), flip)) best = flip;
  return best.max_cost < bound;
}

double Lookahead::best_second_flip(int32_t t, const Flip& first, double bound, Flip* second) {
  auto in_first = [&first](int32_t u) {
    return std::find(first.old_tets.begin(), first.old_tets.end(), u) != first.old_tets.end();
  };
  const int first_count = static_cast<int>(first.new_nodes.size() / 4);
  const int32_t* tn = mesh_.tet(t);
  double best = kInfinity;
  // 2-3 flips of t across a face whose neighbour the first flip replaced. New tets of the
  // first flip are named -1 - i.
  for (int f = 0; f < 4; ++f) {
    const int32_t nb = mesh_.neighbor(t, f);
    if (nb < 0 || mesh_.face_is_boundary(t, f) || !in_first(nb >> 2)) continue;
    const int32_t face[3] = {tn[kLocalFaceNodes[f][0]], tn[kLocalFaceNodes[f][1]],
                             tn[kLocalFaceNodes[f][2]]};
    int across = -1;
    for (int i = 0; i < first_count && across < 0; ++i) {
      const int32_t* n = &first.new_nodes[4 * i];
      if (contains(n, face[0]) && contains(n, face[1]) && contains(n, face[2]) &&
          !contains(n, tn[f]))
        across = i;
    }
    if (across < 0) continue;
    const int32_t* an = &first.new_nodes[4 * across];
    int32_t q = -1;
    for (int k = 0; k < 4; ++k)
      if (an[k] != face[0] && an[k] != face[1] && an[k] != face[2]) q = an[k];
    int32_t nodes[12];
    double worst = 0;
    for (int i = 0; i < 3 && worst < std::min(bound, best); ++i) {
      int32_t* n = nodes + 4 * i;
      n[0] = face[i];
      n[1] = face[(i + 1) % 3];
      n[2] = tn[f];
      n[3] = q;
      const double c =
          costs_.cost_fn(mesh_.node(n[0]), mesh_.node(n[1]), mesh_.node(n[2]), mesh_.node(n[3]));
      worst = std::max(worst, c < 1 ? c : kInfinity);
    }
    if (!(worst < std::min(bound, best))) continue;
    best = worst;
    if (second) {
      second->max_cost = worst;
      second->old_tets.assign({t, -1 - across});
      second->new_nodes.assign(nodes, nodes + 12);
    }
  }
  // Removal of an interior edge of t whose ring the first flip changed: the ring after it
  // is chained from the tets around the edge.
  std::vector<int32_t> around, ring, next_of, node_of;
  for (const auto& e : kLocalEdgeNodes) {
    const int32_t a = tn[e[0]], b = tn[e[1]];
    mesh_.edge_ring(t, a, b, ring_, true, options_.max_ring + first_count);
    if (!ring_.closed) continue;
    bool changed = false;
    around.clear();
    for (int32_t u : ring_.tets) {
      if (in_first(u))
        changed = true;
      else
        around.push_back(u);
    }
    if (!changed) continue;
    for (int i = 0; i < first_count; ++i) {
      const int32_t* n = &first.new_nodes[4 * i];
      if (contains(n, a) && contains(n, b)) around.push_back(-1 - i);
    }
    const int m = static_cast<int>(around.size());
    if (m < 3 || m > options_.max_ring) continue;
    // next_of[k]: the ring node after node_of[k] in the rotation around (a, b).
    node_of.assign(m, -1);
    next_of.assign(m, -1);
    for (int k = 0; k < m; ++k) {
      const int32_t u = around[k];
      const int32_t* n = u >= 0 ? mesh_.tet(u) : &first.new_nodes[4 * (-1 - u)];
      ring_pair(n, a, b, node_of[k], next_of[k]);
    }
    ring.clear();
    std::vector<int32_t> ring_tets;
    int32_t current = node_of[0];
    bool ok = true;
    for (int step = 0; step < m && ok; ++step) {
      int found = -1, matches = 0;
      for (int k = 0; k < m; ++k)
        if (node_of[k] == current) {
          found = k;
          ++matches;
        }
      if (matches != 1) {
        ok = false;
        break;
      }
      ring.push_back(current);
      ring_tets.push_back(around[found]);
      current = next_of[found];
    }
    if (!ok || current != node_of[0]) continue;
    RingTriangulator triangulator(mesh_.coordinates().data(), a, b, ring, costs_.cost_fn);
    RingTriangulation result;
    if (!triangulator.optimal(std::min(bound, best), result)) continue;
    best = result.max_cost;
    if (second) {
      second->max_cost = best;
      second->old_tets = ring_tets;
      triangulator.tets_of(result, second->new_nodes);
    }
  }
  return best;
}

void Lookahead::apply(const Flip& flip, std::vector<int32_t>& touched_nodes,
                      std::vector<int32_t>& slots) {
  for (int32_t u : flip.old_tets) {
    const int32_t* n = mesh_.tet(u);
    touched_nodes.insert(touched_nodes.end(), n, n + 4);
    costs_.cost[u] = -1;
  }
  mesh_.replace_tets(flip.old_tets.data(), static_cast<int>(flip.old_tets.size()),
                     flip.new_nodes.data(), static_cast<int>(flip.new_nodes.size() / 4),
                     mesh_.region(flip.old_tets[0]), kInteriorFace, slots);
  for (int32_t u : slots) costs_.refresh(mesh_, u);
  if (visited_.size() < static_cast<size_t>(mesh_.tet_slot_count()))
    visited_.resize(mesh_.tet_slot_count(), 0);
}

bool Lookahead::flip_then_flip(int32_t t, std::vector<int32_t>& touched_nodes) {
  const double target = costs_.cost[t] - options_.tolerance;
  if (visited_.size() < static_cast<size_t>(mesh_.tet_slot_count()))
    visited_.resize(mesh_.tet_slot_count(), 0);
  // The tets whose flips can change a flip of t: the neighbours across its interior faces
  // and the rings of its interior edges.
  std::vector<int32_t> near;
  const int32_t* tn = mesh_.tet(t);
  for (int f = 0; f < 4; ++f) {
    const int32_t nb = mesh_.neighbor(t, f);
    if (nb >= 0 && !mesh_.face_is_boundary(t, f)) near.push_back(nb >> 2);
  }
  for (const auto& e : kLocalEdgeNodes) {
    mesh_.edge_ring(t, tn[e[0]], tn[e[1]], ring_, true, options_.max_ring);
    if (ring_.closed) near.insert(near.end(), ring_.tets.begin(), ring_.tets.end());
  }
  std::sort(near.begin(), near.end());
  near.erase(std::unique(near.begin(), near.end()), near.end());
  std::vector<Flip> firsts;
  for (int32_t u : near)
    if (u != t) flips_of(u, t, target, firsts);
  // The same cavity reached from two of its tets: keep the first.
  std::vector<std::vector<int32_t>> seen;
  double best_score = target;
  int best = -1;
  for (size_t i = 0; i < firsts.size(); ++i) {
    std::vector<int32_t> key = firsts[i].old_tets;
    std::sort(key.begin(), key.end());
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
    seen.push_back(std::move(key));
    const double second = best_second_flip(t, firsts[i], best_score, nullptr);
    const double score = std::max(firsts[i].max_cost, second);
    if (score < best_score) {
      best_score = score;
      best = static_cast<int>(i);
    }
  }
  if (best < 0) return false;
  Flip second;
  if (!(best_second_flip(t, firsts[best], target, &second) < target)) return false;
  apply(firsts[best], touched_nodes, slots_);
  for (int32_t& u : second.old_tets)
    if (u < 0) u = slots_[-1 - u];
  std::vector<int32_t> slots;
  apply(second, touched_nodes, slots);
  for (int32_t u : slots) touched_nodes.insert(touched_nodes.end(), mesh_.tet(u), mesh_.tet(u) + 4);
  return true;
}

namespace {

// The compass search of one node for the 2-ring smoothing: its tets outside the cavity
// (`mesh_tets`, the ones counted in the objective flagged), the prospective tets that hold it
// (`flip_tets`, 4 nodes each) and its tets inside the cavity (kept valid only).
struct NodeProblem {
  std::vector<int32_t> mesh_tets, cavity_tets;
  std::vector<uint8_t> counted;
  std::vector<const int32_t*> flip_tets;
};

// The objective at the node's current position: the max of the counted tets and the
// prospective ones, or infinity when a tet outside the cavity reaches `target` or a cavity
// tet is no longer valid.
double node_objective(const TetMesh& mesh, const TetCosts& costs, const NodeProblem& p,
                      double target) {
  double worst = 0;
  for (size_t i = 0; i < p.mesh_tets.size(); ++i) {
    const double c = costs.compute(mesh, p.mesh_tets[i]);
    if (!(c < target)) return kInfinity;
    if (p.counted[i]) worst = std::max(worst, c);
  }
  for (int32_t u : p.cavity_tets)
    if (!(costs.compute(mesh, u) < 1)) return kInfinity;
  for (const int32_t* n : p.flip_tets)
    worst = std::max(
        worst, costs.cost_fn(mesh.node(n[0]), mesh.node(n[1]), mesh.node(n[2]), mesh.node(n[3])));
  return worst;
}

}  // namespace

bool Lookahead::smooth_then_flip(int32_t t, std::vector<int32_t>& touched_nodes) {
  const double target = costs_.cost[t] - options_.tolerance;
  if (visited_.size() < static_cast<size_t>(mesh_.tet_slot_count()))
    visited_.resize(mesh_.tet_slot_count(), 0);
  // The flips t could make, whatever their cost now: 2-3 across each interior face, the
  // best triangulation of each interior edge's ring.
  std::vector<Flip> prospects;
  const int32_t tn[4] = {mesh_.tet(t)[0], mesh_.tet(t)[1], mesh_.tet(t)[2], mesh_.tet(t)[3]};
  for (int f = 0; f < 4; ++f) {
    const int32_t nb = mesh_.neighbor(t, f);
    if (nb < 0 || mesh_.face_is_boundary(t, f)) continue;
    Flip p;
    p.old_tets.assign({t, nb >> 2});
    const int32_t q = mesh_.tet(nb >> 2)[nb & 3];
    for (int i = 0; i < 3; ++i)
      p.new_nodes.insert(p.new_nodes.end(), {tn[kLocalFaceNodes[f][i]],
                                             tn[kLocalFaceNodes[f][(i + 1) % 3]], tn[f], q});
    prospects.push_back(std::move(p));
  }
  for (const auto& e : kLocalEdgeNodes) {
    Flip p;
    if (edge_removal(t, tn[e[0]], tn[e[1]], -1, kInfinity, p)) prospects.push_back(std::move(p));
  }
  static const double kDirections[14][3] = {
      {1, 0, 0},  {-1, 0, 0}, {0, 1, 0},   {0, -1, 0}, {0, 0, 1},   {0, 0, -1},  {1, 1, 1},
      {1, 1, -1}, {1, -1, 1}, {1, -1, -1}, {-1, 1, 1}, {-1, 1, -1}, {-1, -1, 1}, {-1, -1, -1}};
  std::vector<int32_t> flip_nodes, ring2, star;
  std::vector<double> saved;
  for (const Flip& p : prospects) {
    flip_nodes.clear();
    for (int32_t v : p.new_nodes)
      if (mesh_.node_movable(v)) flip_nodes.push_back(v);
    std::sort(flip_nodes.begin(), flip_nodes.end());
    flip_nodes.erase(std::unique(flip_nodes.begin(), flip_nodes.end()), flip_nodes.end());
    if (flip_nodes.empty()) continue;
    std::vector<int32_t> cavity = p.old_tets;
    std::sort(cavity.begin(), cavity.end());
    auto in_cavity = [&cavity](int32_t u) {
      return std::binary_search(cavity.begin(), cavity.end(), u);
    };
    auto holds_flip_node = [&flip_nodes](const int32_t* n) {
      for (int k = 0; k < 4; ++k)
        if (std::binary_search(flip_nodes.begin(), flip_nodes.end(), n[k])) return true;
      return false;
    };
    // The 2-ring: free nodes of the tets around the flip's free nodes.
    ring2.clear();
    for (int32_t v : flip_nodes) {
      mesh_.tets_around_node(v, star, visited_);
      for (int32_t u : star)
        for (int k = 0; k < 4; ++k) {
          const int32_t w = mesh_.tet(u)[k];
          if (mesh_.node_movable(w) && !std::binary_search(flip_nodes.begin(), flip_nodes.end(), w))
            ring2.push_back(w);
        }
    }
    std::sort(ring2.begin(), ring2.end());
    ring2.erase(std::unique(ring2.begin(), ring2.end()), ring2.end());
    std::vector<int32_t> movers = flip_nodes;
    movers.insert(movers.end(), ring2.begin(), ring2.end());
    saved.resize(3 * movers.size());
    for (size_t i = 0; i < movers.size(); ++i)
      std::copy(mesh_.node(movers[i]), mesh_.node(movers[i]) + 3, &saved[3 * i]);
    auto prospect_max = [&] {
      double worst = 0;
      for (size_t i = 0; i < p.new_nodes.size(); i += 4) {
        const int32_t* n = &p.new_nodes[i];
        worst = std::max(worst, costs_.cost_fn(mesh_.node(n[0]), mesh_.node(n[1]), mesh_.node(n[2]),
                                               mesh_.node(n[3])));
      }
      return worst;
    };
    std::vector<uint8_t> moved(movers.size(), 0);
    NodeProblem problem;
    for (int round = 0; round < options_.smoothing_rounds && !(prospect_max() < target); ++round) {
      for (size_t i = 0; i < movers.size(); ++i) {
        const int32_t v = movers[i];
        problem.mesh_tets.clear();
        problem.cavity_tets.clear();
        problem.counted.clear();
        problem.flip_tets.clear();
        mesh_.tets_around_node(v, star, visited_);
        double mean_edge = 0;
        for (int32_t u : star) {
          const int32_t* n = mesh_.tet(u);
          for (const auto& e : kLocalEdgeNodes)
            mean_edge += norm(load(mesh_.node(n[e[1]])) - load(mesh_.node(n[e[0]])));
          if (in_cavity(u)) {
            problem.cavity_tets.push_back(u);
          } else {
            problem.mesh_tets.push_back(u);
            problem.counted.push_back(holds_flip_node(n) ? 1 : 0);
          }
        }
        mean_edge /= 6.0 * static_cast<double>(star.size());
        for (size_t k = 0; k < p.new_nodes.size(); k += 4)
          if (contains(&p.new_nodes[k], v)) problem.flip_tets.push_back(&p.new_nodes[k]);
        double* x = mesh_.node(v);
        double current = node_objective(mesh_, costs_, problem, target);
        if (!(current < kInfinity)) continue;
        double h = 0.3 * mean_edge;
        for (int iteration = 0; iteration < 24 && h > 0.02 * mean_edge; ++iteration) {
          const double start[3] = {x[0], x[1], x[2]};
          double best = current, best_x[3] = {start[0], start[1], start[2]};
          for (const auto& d : kDirections) {
            const double step = h / std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            for (int k = 0; k < 3; ++k) x[k] = start[k] + step * d[k];
            const double value = node_objective(mesh_, costs_, problem, target);
            if (value < best) {
              best = value;
              for (int k = 0; k < 3; ++k) best_x[k] = x[k];
            }
          }
          for (int k = 0; k < 3; ++k) x[k] = best_x[k];
          if (best < current) {
            current = best;
            moved[i] = 1;
          } else {
            h *= 0.5;
          }
        }
      }
    }
    bool taken = false;
    if (prospect_max() < target) {
      // Every tet around a moved node is below target (each was checked at its last change).
      for (size_t i = 0; i < movers.size(); ++i)
        if (moved[i]) {
          mesh_.tets_around_node(movers[i], star, visited_);
          for (int32_t u : star) costs_.refresh(mesh_, u);
        }
      Flip flip;
      if (best_flip_of(t, target, flip)) {
        for (size_t i = 0; i < movers.size(); ++i)
          if (moved[i]) {
            ++stats_.nodes_moved;
            mesh_.tets_around_node(movers[i], star, visited_);
            for (int32_t u : star)
              touched_nodes.insert(touched_nodes.end(), mesh_.tet(u), mesh_.tet(u) + 4);
          }
        std::vector<int32_t> slots;
        apply(flip, touched_nodes, slots);
        taken = true;
      }
    }
    if (taken) return true;
    for (size_t i = 0; i < movers.size(); ++i)
      if (moved[i]) {
        std::copy(&saved[3 * i], &saved[3 * i] + 3, mesh_.node(movers[i]));
        mesh_.tets_around_node(movers[i], star, visited_);
        for (int32_t u : star) costs_.refresh(mesh_, u);
      }
  }
  return false;
}

}  // namespace tetmesh
