#include "generation/apex_moves.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "common/geometry.hpp"
#include "common/status.hpp"
#include "geometry/predicates.hpp"
#include "quality/quality.hpp"
#include "quality/surface_bound.hpp"

namespace tetmesh::generation {
namespace {

// Tet t's one boundary face and its movable opposite node: the node, and the face's best
// apex on the tet's side. False when t has no boundary face, more than one, or a fixed or
// boundary apex.
bool movable_apex(const TetMesh& mesh, int32_t t, int32_t& node, double apex[3]) {
  const int32_t* n = mesh.tet(t);
  int f = -1;
  for (int i = 0; i < 4; ++i)
    if (mesh.face_is_boundary(t, i)) {
      if (f >= 0) return false;
      f = i;
    }
  if (f < 0 || !mesh.node_movable(n[f])) return false;
  node = n[f];
  int32_t face[3], k = 0;
  for (int c = 0; c < 4; ++c)
    if (c != f) face[k++] = n[c];
  // best_apex_wcn looks on the side where (a, b, c, apex) is positive: the tet's side.
  if (orient3d(mesh.node(face[0]), mesh.node(face[1]), mesh.node(face[2]), mesh.node(node)) < 0)
    std::swap(face[1], face[2]);
  const double w =
      quality::best_apex_wcn(mesh.node(face[0]), mesh.node(face[1]), mesh.node(face[2]), apex);
  return std::isfinite(w);
}

double star_max(const TetMesh& mesh, const TetCosts& costs, const std::vector<int32_t>& star) {
  double worst = -HUGE_VAL;
  for (int32_t s : star) worst = std::max(worst, costs.compute(mesh, s));
  return worst;
}

// The cost drop that lowers a star's max WCN by `relative` of it (dw / w = dc / (1 - c)).
double min_gain_cost(double cost, double relative) { return relative * (1 - cost); }

double min_dihedral(const TetMesh& mesh, int32_t t) {
  const int32_t* n = mesh.tet(t);
  double angles[6];
  quality::dihedral_angles(mesh.node(n[0]), mesh.node(n[1]), mesh.node(n[2]), mesh.node(n[3]),
                           angles);
  return *std::min_element(angles, angles + 6);
}

// Every star tet positive in exact arithmetic, and none with a dihedral angle under
// `floor_deg` (the mesh's smallest when the stage began: a move must not lower it).
bool star_acceptable(const TetMesh& mesh, const std::vector<int32_t>& star, double floor_deg) {
  for (int32_t s : star) {
    const int32_t* n = mesh.tet(s);
    if (geometry::orient3d(mesh.node(n[0]), mesh.node(n[1]), mesh.node(n[2]), mesh.node(n[3])) <= 0)
      return false;
    if (min_dihedral(mesh, s) < floor_deg) return false;
  }
  return true;
}

// Moves `node` along the segment to `apex` (the whole way, then halves) to the first position
// where its star's max cost is below `now`; true if it moved.
bool line_search(TetMesh& mesh, TetCosts& costs, int32_t node, const double apex[3],
                 const std::vector<int32_t>& star, double now, int halvings, double floor_deg,
                 double relative_gain) {
  const double min_gain = min_gain_cost(now, relative_gain);
  double* p = mesh.node(node);
  const double start[3] = {p[0], p[1], p[2]};
  double step = 1.0;
  for (int h = 0; h <= halvings; ++h, step *= 0.5) {
    for (int k = 0; k < 3; ++k) p[k] = start[k] + step * (apex[k] - start[k]);
    if (star_max(mesh, costs, star) < now - min_gain && star_acceptable(mesh, star, floor_deg)) {
      for (int32_t s : star) costs.refresh(mesh, s);
      return true;
    }
  }
  std::copy(start, start + 3, p);
  return false;
}

// The tets with any of `nodes`, each once.
void union_star(const TetMesh& mesh, const std::vector<int32_t>& nodes, std::vector<int32_t>& out,
                std::vector<int32_t>& scratch) {
  out.clear();
  for (int32_t v : nodes) {
    mesh.tets_around_node(v, scratch);
    out.insert(out.end(), scratch.begin(), scratch.end());
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

// Nelder-Mead over the coordinates of `nodes` (x: 3 a node), minimizing f; restarted with
// smaller simplices so that a collapsed one cannot stop it early. Returns the best point.
template <typename F>
std::vector<double> nelder_mead(const F& f, std::vector<double> x, double step, int restarts,
                                int iterations) {
  const size_t dim = x.size();
  std::vector<std::vector<double>> simplex(dim + 1, x);
  std::vector<double> value(dim + 1), centre(dim), trial(dim), trial2(dim);
  auto along = [&](size_t worst, double t, std::vector<double>& out) {
    for (size_t k = 0; k < dim; ++k) out[k] = centre[k] + t * (simplex[worst][k] - centre[k]);
  };
  for (int r = 0; r < restarts; ++r, step *= 0.3) {
    simplex[0] = x;
    for (size_t i = 0; i < dim; ++i) {
      simplex[i + 1] = x;
      simplex[i + 1][i] += step;
    }
    for (size_t i = 0; i <= dim; ++i) value[i] = f(simplex[i]);
    for (int it = 0; it < iterations; ++it) {
      size_t best = 0, worst = 0;
      for (size_t i = 1; i <= dim; ++i) {
        if (value[i] < value[best]) best = i;
        if (value[i] > value[worst]) worst = i;
      }
      double second = -HUGE_VAL;
      for (size_t i = 0; i <= dim; ++i)
        if (i != worst) second = std::max(second, value[i]);
      std::fill(centre.begin(), centre.end(), 0.0);
      for (size_t i = 0; i <= dim; ++i)
        if (i != worst)
          for (size_t k = 0; k < dim; ++k) centre[k] += simplex[i][k] / dim;
      along(worst, -1, trial);
      const double fr = f(trial);
      if (fr < value[best]) {
        along(worst, -2, trial2);
        const double fe = f(trial2);
        simplex[worst] = fe < fr ? trial2 : trial;
        value[worst] = std::min(fe, fr);
        continue;
      }
      if (fr < second) {
        simplex[worst] = trial;
        value[worst] = fr;
        continue;
      }
      const bool outside = fr < value[worst];
      along(worst, outside ? -0.5 : 0.5, trial2);
      const double fc = f(trial2);
      if (fc < (outside ? fr : value[worst])) {
        simplex[worst] = trial2;
        value[worst] = fc;
        continue;
      }
      for (size_t i = 0; i <= dim; ++i) {
        if (i == best) continue;
        for (size_t k = 0; k < dim; ++k)
          simplex[i][k] = simplex[best][k] + 0.5 * (simplex[i][k] - simplex[best][k]);
        value[i] = f(simplex[i]);
      }
    }
    size_t best = 0;
    for (size_t i = 1; i <= dim; ++i)
      if (value[i] < value[best]) best = i;
    x = simplex[best];
  }
  return x;
}

// The worst tet's movable nodes and those of the tets within `tie` of its cost that share a
// node with it: where single moves stall because two tets share the max (S01: the needle
// tet over face 968 and the tet between its apex and face 969's, both at WCN 67.0258).
std::vector<int32_t> plateau_nodes(const TetMesh& mesh, const TetCosts& costs, int32_t worst,
                                   double tie, std::vector<int32_t>& scratch) {
  std::vector<int32_t> nodes;
  const int32_t* w = mesh.tet(worst);
  for (int i = 0; i < 4; ++i) {
    mesh.tets_around_node(w[i], scratch);
    for (int32_t s : scratch) {
      if (s != worst && !(costs.cost[s] >= costs.cost[worst] - tie)) continue;
      for (int c = 0; c < 4; ++c)
        if (mesh.node_movable(mesh.tet(s)[c])) nodes.push_back(mesh.tet(s)[c]);
    }
  }
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  return nodes;
}

// Moves the plateau's nodes together (Nelder-Mead on their union star's max cost); true if
// that max fell, with every star tet exactly positive.
bool joint_move(TetMesh& mesh, TetCosts& costs, const std::vector<int32_t>& nodes, double floor_deg,
                double min_gain, std::vector<int32_t>& star, std::vector<int32_t>& scratch) {
  union_star(mesh, nodes, star, scratch);
  const double now = star_max(mesh, costs, star);
  std::vector<double> x;
  double shortest = HUGE_VAL;
  for (int32_t v : nodes) x.insert(x.end(), mesh.node(v), mesh.node(v) + 3);
  for (int32_t s : star)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        shortest = std::min(
            shortest, norm(load(mesh.node(mesh.tet(s)[i])) - load(mesh.node(mesh.tet(s)[j]))));
  const std::vector<double> start = x;
  auto place = [&](const std::vector<double>& at) {
    for (size_t i = 0; i < nodes.size(); ++i)
      std::copy(&at[3 * i], &at[3 * i] + 3, mesh.node(nodes[i]));
  };
  auto f = [&](const std::vector<double>& at) {
    place(at);
    return star_max(mesh, costs, star);
  };
  x = nelder_mead(f, x, shortest, 3, 150 * static_cast<int>(x.size()));
  if (f(x) < now - min_gain_cost(now, min_gain) && star_acceptable(mesh, star, floor_deg)) {
    for (int32_t s : star) costs.refresh(mesh, s);
    return true;
  }
  place(start);
  return false;
}

}  // namespace

ApexMoveReport move_apexes_to_best(TetMesh& mesh, TetCosts& costs, const ApexMoveOptions& options) {
  if (!(options.target_wcn >= 1.0) || options.rounds < 0 || options.halvings < 0)
    fail(Status::kInvalidArgument, "apex moves: target_wcn must be >= 1, rounds and halvings >= 0");
  ApexMoveReport report;
  report.max_wcn_before = quality::wcn_of_cost(costs.max_cost(mesh));
  const double target_cost = 1.0 - 1.0 / options.target_wcn;
  double floor_deg = -HUGE_VAL;
  if (options.keep_min_dihedral) {
    floor_deg = HUGE_VAL;
    for (int32_t t = 0; t < mesh.tet_slot_count(); ++t)
      if (mesh.tet_alive(t)) floor_deg = std::min(floor_deg, min_dihedral(mesh, t));
  }
  std::vector<std::pair<double, int32_t>> order;
  std::vector<int32_t> star;
  for (int round = 0; round < options.rounds; ++round) {
    order.clear();
    const double max_wcn = quality::wcn_of_cost(costs.max_cost(mesh));
    const double from_cost = std::max(target_cost, 1 - 1 / ((1 - options.band) * max_wcn));
    for (int32_t t = 0; t < mesh.tet_slot_count(); ++t)
      if (mesh.tet_alive(t) && costs.cost[t] > from_cost) order.push_back({costs.cost[t], t});
    std::sort(order.begin(), order.end(), std::greater<>());
    int64_t moved = 0, tried = 0;
    for (const auto& [cost, t] : order) {
      int32_t node;
      double apex[3];
      // Moves in this round change costs: a tet no longer above its old cost is skipped.
      if (!(costs.cost[t] >= cost) || !movable_apex(mesh, t, node, apex)) continue;
      ++tried;
      mesh.tets_around_node(node, star);
      const double now = star_max(mesh, costs, star);
      moved += line_search(mesh, costs, node, apex, star, now, options.halvings, floor_deg,
                           options.min_gain);
    }
    if (round == 0) report.candidates = tried;
    report.moves += moved;
    report.rounds = round + 1;
    if (moved == 0) break;
  }
  // Then the worst tet's plateau: each of its nodes alone (the optimizer raises interior
  // tets to the max it holds, and such a tet pins the apex: S01 from hinge.stl, two interior
  // tets at the needle tet's 67.0563), then all of them together.
  std::vector<int32_t> scratch;
  for (int j = 0; j < options.joint_moves; ++j) {
    int32_t worst = -1;
    for (int32_t t = 0; t < mesh.tet_slot_count(); ++t)
      if (mesh.tet_alive(t) && (worst < 0 || costs.cost[t] > costs.cost[worst])) worst = t;
    if (worst < 0 || !(costs.cost[worst] > target_cost)) break;
    const std::vector<int32_t> nodes =
        plateau_nodes(mesh, costs, worst, options.plateau_tie * (1 - costs.cost[worst]), scratch);
    bool moved = false;
    if (nodes.size() > 1)
      for (int32_t v : nodes)
        if (joint_move(mesh, costs, {v}, floor_deg, options.min_gain, star, scratch)) {
          moved = true;
          ++report.joint_moves;
        }
    if (!nodes.empty() && nodes.size() <= static_cast<size_t>(options.max_joint_nodes) &&
        joint_move(mesh, costs, nodes, floor_deg, options.min_gain, star, scratch)) {
      moved = true;
      ++report.joint_moves;
    }
    if (!moved) break;
  }
  report.max_wcn_after = quality::wcn_of_cost(costs.max_cost(mesh));
  return report;
}

}  // namespace tetmesh::generation
