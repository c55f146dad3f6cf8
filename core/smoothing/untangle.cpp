// Untangling: the seed's smoother, then Knupp's untangling function (see untangle.hpp).
#include "smoothing/untangle.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/geometry.hpp"
#include "quality/quality.hpp"
#include "quality/tet_costs.hpp"
#include "smoothing/smoother.hpp"

namespace tetmesh {
namespace {

bool inverted(const TetMesh& mesh, int32_t t) {
  const int32_t* v = mesh.tet(t);
  return orientation(mesh.node(v[0]), mesh.node(v[1]), mesh.node(v[2]), mesh.node(v[3])) <= 0;
}

// The movable nodes of the inverted tets, and with ring > 0 also those of every tet around
// them (moving a neighbour can make room), each once.
std::vector<int32_t> nodes_to_move(const TetMesh& mesh, bool ring, std::vector<uint8_t>& mark,
                                   std::vector<uint8_t>& visited) {
  mark.assign(static_cast<size_t>(mesh.node_count()), 0);
  std::vector<int32_t> seeds, nodes, star;
  for (int32_t t = 0; t < mesh.tet_slot_count(); ++t) {
    if (!mesh.tet_alive(t) || !inverted(mesh, t)) continue;
    for (int j = 0; j < 4; ++j) {
      const int32_t v = mesh.tet(t)[j];
      if (mark[static_cast<size_t>(v)]) continue;
      mark[static_cast<size_t>(v)] = 1;
      seeds.push_back(v);
    }
  }
  for (const int32_t v : seeds)
    if (mesh.node_movable(v)) nodes.push_back(v);
  if (!ring) return nodes;
  for (const int32_t v : seeds) {
    mesh.tets_around_node(v, star, visited);
    for (const int32_t t : star)
      for (int j = 0; j < 4; ++j) {
        const int32_t w = mesh.tet(t)[j];
        if (mark[static_cast<size_t>(w)]) continue;
        mark[static_cast<size_t>(w)] = 1;
        if (mesh.node_movable(w)) nodes.push_back(w);
      }
  }
  return nodes;
}

// alpha_t(x0 + y) = alpha0 + dot(grad, y) for the tet t of v's star.
struct AffineVolume {
  Vec3 grad;
  double alpha0;
};

double knupp(const std::vector<AffineVolume>& pieces, const Vec3& y, double beta) {
  double f = 0;
  for (const AffineVolume& p : pieces) {
    const double a = p.alpha0 + dot(p.grad, y) - beta;
    f += std::fabs(a) - a;
  }
  return f;
}

// Minimizes Knupp's function over the position of v; true if v moved.
bool knupp_move(TetMesh& mesh, int32_t v, const std::vector<int32_t>& star, double beta_fraction,
                std::vector<AffineVolume>& pieces) {
  pieces.clear();
  double mean_abs = 0;
  for (const int32_t t : star) {
    const int32_t* n = mesh.tet(t);
    const Vec3 p[4] = {load(mesh.node(n[0])), load(mesh.node(n[1])), load(mesh.node(n[2])),
                       load(mesh.node(n[3]))};
    // Gradients of det(p1-p0, p2-p0, p3-p0) with respect to each corner.
    const Vec3 g1 = cross(p[2] - p[0], p[3] - p[0]), g2 = cross(p[3] - p[0], p[1] - p[0]),
               g3 = cross(p[1] - p[0], p[2] - p[0]);
    const Vec3 grads[4] = {-1.0 * (g1 + g2 + g3), g1, g2, g3};
    int j = 0;
    while (n[j] != v) ++j;
    const double alpha = dot(p[1] - p[0], g1);
    pieces.push_back({grads[j], alpha});
    mean_abs += std::fabs(alpha);
  }
  if (pieces.empty() || !(mean_abs > 0)) return false;
  mean_abs /= static_cast<double>(pieces.size());
  const double beta = beta_fraction * mean_abs;
  const Vec3 zero{0, 0, 0};
  const double f0 = knupp(pieces, zero, beta);
  if (f0 == 0) return false;
  const double length = std::cbrt(mean_abs);  // alpha scales as a length cubed
  Vec3 y = zero;
  double f = f0;
  for (int iteration = 0; iteration < 40 && f > 0; ++iteration) {
    // Minus a subgradient: the volume gradients of the tets below the target.
    Vec3 d{0, 0, 0};
    for (const AffineVolume& p : pieces)
      if (p.alpha0 + dot(p.grad, y) < beta) d = d + p.grad;
    const double dn = norm(d);
    if (!(dn > 0)) break;
    d = (1.0 / dn) * d;
    bool improved = false;
    for (double step = length; step > 1e-9 * length; step *= 0.5) {
      const Vec3 trial = y + step * d;
      const double ft = knupp(pieces, trial, beta);
      if (ft < f) {
        y = trial;
        f = ft;
        improved = true;
        break;
      }
    }
    if (!improved) break;
  }
  if (!(f < f0)) return false;
  double* x = mesh.node(v);
  x[0] += y.x;
  x[1] += y.y;
  x[2] += y.z;
  return true;
}

}  // namespace

UntangleStats untangle(TetMesh& mesh, const UntangleOptions& options) {
  UntangleStats stats;
  stats.initial_inverted = stats.final_inverted = mesh.inverted_count();
  if (stats.initial_inverted == 0) return stats;
  std::vector<uint8_t> mark, visited;
  std::vector<int32_t> touched, star;

  // Stage 1: the seed's smoother on every node of an inverted tet, while it helps.
  TetCosts costs;
  costs.cost_fn = quality::cost;
  costs.refresh_all(mesh);
  SmoothingOptions smoothing;
  smoothing.sweeps = 1;
  Smoother smoother(mesh, costs, smoothing);
  int64_t left = stats.initial_inverted;
  for (int sweep = 0; sweep < options.seed_sweeps && left > 0; ++sweep) {
    touched.clear();
    smoother.run(nodes_to_move(mesh, false, mark, visited), touched);
    ++stats.sweeps;
    const int64_t now = mesh.inverted_count();
    const bool stalled = now >= left;
    left = now;
    if (stalled) break;
  }
  stats.seed_moves = smoother.stats().moves;

  // Stage 2: Knupp's untangling function, node by node, with a patience of a few sweeps.
  std::vector<AffineVolume> pieces;
  int stalled = 0;
  for (int sweep = 0; sweep < options.knupp_sweeps && left > 0 && stalled < 5; ++sweep) {
    for (const int32_t v : nodes_to_move(mesh, true, mark, visited)) {
      mesh.tets_around_node(v, star, visited);
      stats.knupp_moves += knupp_move(mesh, v, star, options.beta, pieces);
    }
    ++stats.sweeps;
    const int64_t now = mesh.inverted_count();
    stalled = now < left ? 0 : stalled + 1;
    left = now;
  }
  stats.final_inverted = left;
  return stats;
}

}  // namespace tetmesh
