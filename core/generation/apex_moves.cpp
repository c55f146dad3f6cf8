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

bool star_positive(const TetMesh& mesh, const std::vector<int32_t>& star) {
  for (int32_t s : star) {
    const int32_t* n = mesh.tet(s);
    if (geometry::orient3d(mesh.node(n[0]), mesh.node(n[1]), mesh.node(n[2]), mesh.node(n[3])) <= 0)
      return false;
  }
  return true;
}

// Moves `node` along the segment to `apex` (the whole way, then halves) to the first position
// where its star's max cost is below `now`; true if it moved.
bool line_search(TetMesh& mesh, TetCosts& costs, int32_t node, const double apex[3],
                 const std::vector<int32_t>& star, double now, int halvings) {
  double* p = mesh.node(node);
  const double start[3] = {p[0], p[1], p[2]};
  double step = 1.0;
  for (int h = 0; h <= halvings; ++h, step *= 0.5) {
    for (int k = 0; k < 3; ++k) p[k] = start[k] + step * (apex[k] - start[k]);
    if (star_max(mesh, costs, star) < now && star_positive(mesh, star)) {
      for (int32_t s : star) costs.refresh(mesh, s);
      return true;
    }
  }
  std::copy(start, start + 3, p);
  return false;
}

}  // namespace

ApexMoveReport move_apexes_to_best(TetMesh& mesh, TetCosts& costs, const ApexMoveOptions& options) {
  if (!(options.target_wcn >= 1.0) || options.rounds < 0 || options.halvings < 0)
    fail(Status::kInvalidArgument, "apex moves: target_wcn must be >= 1, rounds and halvings >= 0");
  ApexMoveReport report;
  report.max_wcn_before = quality::wcn_of_cost(costs.max_cost(mesh));
  const double target_cost = 1.0 - 1.0 / options.target_wcn;
  std::vector<std::pair<double, int32_t>> order;
  std::vector<int32_t> star;
  for (int round = 0; round < options.rounds; ++round) {
    order.clear();
    for (int32_t t = 0; t < mesh.tet_slot_count(); ++t)
      if (mesh.tet_alive(t) && costs.cost[t] > target_cost) order.push_back({costs.cost[t], t});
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
      moved += line_search(mesh, costs, node, apex, star, now, options.halvings);
    }
    if (round == 0) report.candidates = tried;
    report.moves += moved;
    report.rounds = round + 1;
    if (moved == 0) break;
  }
  report.max_wcn_after = quality::wcn_of_cost(costs.max_cost(mesh));
  return report;
}

}  // namespace tetmesh::generation
