#include "topology/multi_face_removal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "common/geometry.hpp"
#include "quality/kernels.hpp"  // cost_inline
#include "quality/quality.hpp"

namespace tetmesh {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

int local_index(const TetMesh& mesh, int32_t t, int32_t v) {
  const int32_t* n = mesh.tet(t);
  for (int k = 0; k < 4; ++k)
    if (n[k] == v) return k;
  return -1;
}

// The dynamic program over the triangles sandwiched between p and q. A triangle of G is
// held by its two tets tp = {p, u, v, w} and tq = {q, u, v, w}; its edges are visited in the
// orientation whose normal points to q, so that the closing tet of edge (u, v) is
// (u, v, p, q), positively oriented when valid.
class Search {
 public:
  Search(const TetMesh& mesh, const TetCosts& costs, int32_t p, int32_t q, int max_depth,
         double bound, std::vector<int32_t>& path)
      : mesh_(mesh),
        costs_(costs),
        p_(p),
        q_(q),
        max_depth_(max_depth),
        bound_(bound),
        inline_cost_(costs.cost_fn == &quality::cost),
        path_(path) {}

  // The best cost of what lies across edge (u, v) of the triangle (u, v, w) held by tp, tq:
  // the closing tet, or G grown by the triangle beyond. `depth` bounds the recursion (and so
  // the size of G, with the final count check). Exact where it is below the bound; at or
  // above it, only some value at or above it: such a branch is in no removal below the
  // bound, and neither the result nor the replay's choices along the taken branches change.
  double best_across(int32_t u, int32_t v, int32_t w, int32_t tp, int32_t tq, int depth) {
    return best_across_closing(u, v, w, tp, tq, depth, closing_cost(u, v));
  }
  // best_across() with the closing tet's cost already known (closing_cost(u, v)).
  double best_across_closing(int32_t u, int32_t v, int32_t w, int32_t tp, int32_t tq, int depth,
                             double close) {
    int32_t next_p, next_q, x;
    if (depth >= max_depth_ || !grow(w, tp, tq, next_p, next_q, x)) return close;
    if (seen(next_p)) return close;  // the sandwiched triangles close a cycle: stop here
    path_.push_back(next_p);
    const double first = best_across(u, x, v, next_p, next_q, depth + 1);
    // Growing costs at least `first`: no better than closing, or out anyway (the second
    // half of the branch was most of a failing search).
    if (first >= std::min(close, bound_)) {
      path_.pop_back();
      return close;
    }
    const double grown = std::max(first, best_across(x, v, u, next_p, next_q, depth + 1));
    path_.pop_back();
    return std::min(close, grown);
  }

  // Replays the choices of best_across, collecting G's tets and the closing tets.
  void collect(int32_t u, int32_t v, int32_t w, int32_t tp, int32_t tq, int depth,
               MultiFaceRemoval& out) {
    const double close = closing_cost(u, v);
    int32_t next_p, next_q, x;
    bool take_grown = false;
    if (depth < max_depth_ && grow(w, tp, tq, next_p, next_q, x) && !seen(next_p)) {
      path_.push_back(next_p);
      const double grown = std::max(best_across(u, x, v, next_p, next_q, depth + 1),
                                    best_across(x, v, u, next_p, next_q, depth + 1));
      take_grown = grown < close;
      if (take_grown) {
        out.old_tets.push_back(next_p);
        out.old_tets.push_back(next_q);
        collect(u, x, v, next_p, next_q, depth + 1, out);
        collect(x, v, u, next_p, next_q, depth + 1, out);
      }
      path_.pop_back();
    }
    if (!take_grown) out.new_nodes.insert(out.new_nodes.end(), {u, v, p_, q_});
  }

  void start(int32_t tp) { path_.assign(1, tp); }

  // The closing tet's cost as best_across() uses it: its cost, infinite if not valid.
  static double closing_value(double c) { return c < 1 ? c : kInfinity; }

 private:
  double closing_cost(int32_t u, int32_t v) const {
    const double* pu = std::as_const(mesh_).node(u);
    const double* pv = std::as_const(mesh_).node(v);
    const double* pp = std::as_const(mesh_).node(p_);
    const double* pq = std::as_const(mesh_).node(q_);
    // quality::cost inline (the same bits): a call per closing tet was most of this search.
    const double c = quality::detail::cost_through(costs_.cost_fn, inline_cost_, pu, pv, pp, pq);
    return closing_value(c);
  }

  // The triangle across the edge opposite w: tp's neighbour {p, u, v, x} across face
  // {p, u, v} and tq's neighbour across {q, u, v} must share x, through interior faces of
  // the region, and the triangle {u, v, x} between them must be interior too.
  bool grow(int32_t w, int32_t tp, int32_t tq, int32_t& next_p, int32_t& next_q, int32_t& x) const {
    const int wp = local_index(mesh_, tp, w), wq = local_index(mesh_, tq, w);
    if (wp < 0 || wq < 0 || mesh_.face_is_boundary(tp, wp) || mesh_.face_is_boundary(tq, wq))
      return false;
    const int32_t code_p = mesh_.neighbor(tp, wp), code_q = mesh_.neighbor(tq, wq);
    if (code_p < 0 || code_q < 0) return false;
    next_p = code_p >> 2;
    next_q = code_q >> 2;
    x = mesh_.tet(next_p)[code_p & 3];
    if (mesh_.tet(next_q)[code_q & 3] != x || x == p_ || x == q_) return false;
    if (mesh_.region(next_p) != mesh_.region(tp) || mesh_.region(next_q) != mesh_.region(tp))
      return false;
    const int pp = local_index(mesh_, next_p, p_);
    if (pp < 0 || mesh_.face_is_boundary(next_p, pp)) return false;
    return mesh_.neighbor(next_p, pp) >> 2 == next_q;
  }

  bool seen(int32_t tp) const { return std::find(path_.begin(), path_.end(), tp) != path_.end(); }

  const TetMesh& mesh_;
  const TetCosts& costs_;
  int32_t p_, q_;
  int max_depth_;
  double bound_;
  bool inline_cost_;
  std::vector<int32_t>& path_;  // G's p-side tets on the way from the start: a cycle guard
};

}  // namespace

bool find_multi_face_removal(const TetMesh& mesh, const TetCosts& costs, int32_t t, int f,
                             double bound, int max_depth, MultiFaceRemoval& out,
                             const double* face_flip_costs) {
  if (max_depth < 1 || mesh.face_is_boundary(t, f)) return false;
  const int32_t code = mesh.neighbor(t, f);
  if (code < 0) return false;
  const int32_t tq = code >> 2;
  if (mesh.region(tq) != mesh.region(t)) return false;
  const int32_t* tn = mesh.tet(t);
  const int32_t p = tn[f], q = mesh.tet(tq)[code & 3];
  // Face f's nodes with its normal out of t, that is towards q.
  const int32_t a = tn[kLocalFaceNodes[f][0]], b = tn[kLocalFaceNodes[f][1]],
                c = tn[kLocalFaceNodes[f][2]];
  Search search(mesh, costs, p, q, max_depth, bound, out.search_path);
  search.start(t);
  double worst = 0;
  const std::array<std::array<int32_t, 3>, 3> edges = {{{a, b, c}, {b, c, a}, {c, a, b}}};
  for (int i = 0; i < 3; ++i) {
    const auto& e = edges[i];
    // Edge i's closing tet is face_flip_tets' tet i: (e0, e1, p, q), the same cost bits.
    const double known =
        face_flip_costs ? face_flip_costs[i] : std::numeric_limits<double>::quiet_NaN();
    const double across =
        std::isnan(known)
            ? search.best_across(e[0], e[1], e[2], t, tq, 1)
            : search.best_across_closing(e[0], e[1], e[2], t, tq, 1, Search::closing_value(known));
    worst = std::max(worst, across);
    if (!(worst < bound)) return false;
  }
  MultiFaceRemoval found;
  found.max_cost = worst;
  found.old_tets = {t, tq};
  for (const auto& e : edges) {
    search.start(t);
    search.collect(e[0], e[1], e[2], t, tq, 1, found);
  }
  const size_t faces = found.old_tets.size() / 2, new_tets = found.new_nodes.size() / 4;
  // A disk of `faces` triangles with every vertex on its boundary has faces + 2 boundary
  // edges, all distinct; anything else (a cycle of triangles around a vertex) is refused.
  if (new_tets != faces + 2) return false;
  std::vector<std::pair<int32_t, int32_t>> boundary_edges;
  for (size_t i = 0; i < new_tets; ++i) {
    const int32_t u = found.new_nodes[4 * i], v = found.new_nodes[4 * i + 1];
    boundary_edges.emplace_back(std::min(u, v), std::max(u, v));
  }
  std::sort(boundary_edges.begin(), boundary_edges.end());
  if (std::adjacent_find(boundary_edges.begin(), boundary_edges.end()) != boundary_edges.end())
    return false;
  std::vector<int32_t> old_sorted = found.old_tets;
  std::sort(old_sorted.begin(), old_sorted.end());
  if (std::adjacent_find(old_sorted.begin(), old_sorted.end()) != old_sorted.end()) return false;
  // pq must not be an edge already (elsewhere than in the cavity it cannot be inside it).
  std::vector<int32_t> star;
  mesh.tets_around_node(p, star);
  for (int32_t u : star)
    if (local_index(mesh, u, q) >= 0) return false;
  // The new tets must fill the cavity exactly once: equal volumes rule out a polygon that
  // winds twice around pq. Computed on vectors from p scaled by one power of two, so that
  // the check means the same at any coordinate scale (tets near 1e150 or 1e-120 included).
  double extent = 0;
  for (int32_t u : found.old_tets)
    for (int k = 0; k < 4; ++k) {
      const Vec3 d =
          load(std::as_const(mesh).node(mesh.tet(u)[k])) - load(std::as_const(mesh).node(p));
      extent =
          std::fmax(extent, std::fmax(std::fabs(d.x), std::fmax(std::fabs(d.y), std::fabs(d.z))));
    }
  const int exponent = safe_scale_exponent(extent);
  const auto volume = [&](const int32_t* n) {
    Vec3 e[3];
    for (int k = 0; k < 3; ++k) {
      const Vec3 d =
          load(std::as_const(mesh).node(n[k + 1])) - load(std::as_const(mesh).node(n[0]));
      e[k] = {std::ldexp(d.x, -exponent), std::ldexp(d.y, -exponent), std::ldexp(d.z, -exponent)};
    }
    return dot(e[0], cross(e[1], e[2]));
  };
  double old_volume = 0, new_volume = 0;
  for (int32_t u : found.old_tets) old_volume += volume(mesh.tet(u));
  for (size_t i = 0; i < new_tets; ++i) new_volume += volume(&found.new_nodes[4 * i]);
  if (!(std::abs(new_volume - old_volume) <= 1e-9 * old_volume)) return false;
  out.max_cost = found.max_cost;
  out.old_tets = std::move(found.old_tets);
  out.new_nodes = std::move(found.new_nodes);
  return true;
}

}  // namespace tetmesh
