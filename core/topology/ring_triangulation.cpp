#include "topology/ring_triangulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "quality/kernels.hpp"  // cost_inline: quality::cost without a call
#include "quality/quality.hpp"

namespace tetmesh {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
}  // namespace

[[gnu::always_inline]] inline double RingTriangulator::tet_cost(const double* p0, const double* p1,
                                                                const double* p2,
                                                                const double* p3) const {
  return quality::detail::cost_through(cost_, inline_cost_, p0, p1, p2, p3);
}

RingTriangulator::RingTriangulator(const double* xyz, int32_t a, int32_t b,
                                   const std::vector<int32_t>& ring, TetCostFn cost,
                                   RingWorkspace* workspace)
    : n_(static_cast<int>(ring.size())),
      xyz_(xyz),
      a_(a),
      b_(b),
      ring_(ring),
      cost_(cost),
      inline_cost_(cost == &quality::cost),
      ws_(workspace ? *workspace : own_),
      tri_cache_(ws_.tri_cache) {}

void RingTriangulator::start_cache() {
  // Only triangle_cost() reads the cache: optimal() evaluates each triangle once per call and
  // keeps nothing, so most triangulators (one per tried edge removal) never pay for this.
  cache_started_ = true;
  const size_t entries = static_cast<size_t>(n_) * n_ * n_;
  if (tri_cache_.size() < entries) tri_cache_.resize(entries);
  if (ws_.tri_stamp.size() < entries) ws_.tri_stamp.resize(entries, 0);
  if (++ws_.generation == 0) {  // wrapped: every stamp could look current
    std::fill(ws_.tri_stamp.begin(), ws_.tri_stamp.end(), 0);
    ws_.generation = 1;
  }
}

double& RingTriangulator::cache_entry(int i, int j, int k) {
  if (!cache_started_) start_cache();
  const size_t index = (static_cast<size_t>(i) * n_ + j) * n_ + k;
  double& cached = tri_cache_[index];
  if (ws_.tri_stamp[index] != ws_.generation) {
    ws_.tri_stamp[index] = ws_.generation;
    cached = std::numeric_limits<double>::quiet_NaN();
  }
  return cached;
}

double RingTriangulator::triangle_cost(int i, int j, int k) {
  double& cached = cache_entry(i, j, k);
  if (!std::isnan(cached)) return cached;
  const double* pi = point(ring_[i]);
  const double* pj = point(ring_[j]);
  const double* pk = point(ring_[k]);
  const double below = tet_cost(pi, pj, pk, point(b_));
  const double above = below >= 1 ? below : tet_cost(pi, pk, pj, point(a_));
  cached = std::max(below, above);
  return cached;
}

bool RingTriangulator::optimal(double bound, RingTriangulation& out) {
  // best[i][j]: min-max cost of triangulating the sub-polygon i..j (j - i >= 2) with the
  // chord (i, j); split[i][j] the apex k that achieves it.
  const int n = n_;
  std::vector<double>& best = ws_.best;
  std::vector<int>& split = ws_.split;
  // Only the sides (i, i + 1) need a value first: every longer chord is written before it is
  // read (shorter chords first), and split is read only for chords the loop wrote. Filling
  // both n^2 arrays was 6% of this function on a 150k-tet optimize.
  const size_t entries = static_cast<size_t>(n) * n;
  if (best.size() < entries) best.resize(entries);
  if (split.size() < entries) split.resize(entries);
  for (int i = 0; i + 1 < n; ++i) best[i * n + i + 1] = 0.0;
  if (n == 1) best[0] = 0.0;
  std::vector<const double*>& points = ws_.points;
  points.resize(n);
  for (int i = 0; i < n; ++i) points[i] = point(ring_[i]);
  const double* pa = point(a_);
  const double* pb = point(b_);
  // The chords (i, j) with best[i][j] < bound, as bits: bit j of reach_from[i] and bit i of
  // reach_to[j]. A split k is tried only if both (i, k) and (k, j) are below the bound, so
  // the candidates of chord (i, j) are the bits of reach_from[i] & reach_to[j], visited in
  // increasing k as the plain loop over k visits them: the same tries in the same order,
  // without the O(n^3) loop over the splits that fail at once (most, in a failing search).
  // Rings of more than 64 nodes take that plain loop.
  const bool masks = n <= 64;
  uint64_t* reach_from = ws_.reach_from;
  uint64_t* reach_to = ws_.reach_to;
  if (masks) {
    // The sides (best 0) are below a positive bound.
    const bool sides = 0.0 < bound;
    for (int i = 0; i < n; ++i) {
      reach_from[i] = sides && i + 1 < n ? uint64_t{1} << (i + 1) : 0;
      reach_to[i] = sides && i > 0 ? uint64_t{1} << (i - 1) : 0;
    }
  }
  bool any_short = false;  // some chord (i, i + 2) below the bound
  for (int len = 2; len < n; ++len) {
    // Every chord longer than 2 splits into two parts of which one is a chord longer than 1,
    // so none is below the bound unless some chord (i, i + 2) is: the rest would only fill
    // in infinities.
    if (len == 3 && !any_short) return false;
    for (int i = 0; i + len < n; ++i) {
      const int j = i + len;
      double value = kInfinity;
      int arg = -1;
      const double* pi = points[i];
      const double* pj = points[j];
      auto try_split = [&](int k) {
        const double sub = std::max(best[i * n + k], best[k * n + j]);
        if (sub >= value || sub >= bound) return;
        // Triangle (i, k, j) is taken only if its cost is below both value and bound. Its
        // first tet alone at or above the lower of the two puts it out, whatever the other
        // tet costs (most triangles of a failing search end here), so that one is not
        // computed. Otherwise the same expressions as triangle_cost(): the same values and
        // the same choices (a NaN cost passes the test as before).
        const double limit = std::min(value, bound);
        const double* pk = points[k];
        const double below = tet_cost(pi, pk, pj, pb);
        if (below >= limit) return;
        const double above = below >= 1 ? below : tet_cost(pi, pj, pk, pa);
        const double c = std::max(sub, std::max(below, above));
        if (c < value && c < bound && c < 1) {
          value = c;
          arg = k;
        }
      };
      if (masks) {
        for (uint64_t splits = reach_from[i] & reach_to[j]; splits != 0; splits &= splits - 1)
          try_split(__builtin_ctzll(splits));
        if (arg >= 0) {  // value < bound
          reach_from[i] |= uint64_t{1} << j;
          reach_to[j] |= uint64_t{1} << i;
        }
      } else {
        for (int k = i + 1; k < j; ++k) try_split(k);
      }
      best[i * n + j] = value;
      split[i * n + j] = arg;
      any_short |= arg >= 0;
    }
  }
  if (!(best[n - 1] < bound)) return false;
  out.max_cost = best[n - 1];
  out.triangles.clear();
  std::vector<std::pair<int, int>> stack = {{0, n - 1}};
  while (!stack.empty()) {
    auto [i, j] = stack.back();
    stack.pop_back();
    if (j - i < 2) continue;
    const int k = split[i * n + j];
    out.triangles.push_back({i, k, j});
    stack.push_back({i, k});
    stack.push_back({k, j});
  }
  return true;
}

bool RingTriangulator::ear_clip_then_swap(double tolerance, RingTriangulation& out) {
  out.triangles.clear();
  std::vector<int> polygon(n_);
  for (int i = 0; i < n_; ++i) polygon[i] = i;
  auto sorted_triangle = [](int x, int y, int z) {
    std::array<int, 3> t = {x, y, z};
    std::sort(t.begin(), t.end());
    return t;
  };
  while (polygon.size() > 3) {
    bool clipped = false;
    const int m = static_cast<int>(polygon.size());
    for (int p = 0; p < m; ++p) {
      const auto t = sorted_triangle(polygon[(p + m - 1) % m], polygon[p], polygon[(p + 1) % m]);
      if (triangle_cost(t[0], t[1], t[2]) < 1) {
        out.triangles.push_back(t);
        polygon.erase(polygon.begin() + p);
        clipped = true;
        break;
      }
    }
    if (!clipped) return false;
  }
  const auto last = sorted_triangle(polygon[0], polygon[1], polygon[2]);
  if (triangle_cost(last[0], last[1], last[2]) >= 1) return false;
  out.triangles.push_back(last);

  // Lawson-style swaps on the ring triangulation with the tet cost as the criterion.
  for (bool swapped = true; swapped;) {
    swapped = false;
    for (size_t s = 0; s < out.triangles.size() && !swapped; ++s)
      for (size_t u = s + 1; u < out.triangles.size() && !swapped; ++u) {
        const auto& t1 = out.triangles[s];
        const auto& t2 = out.triangles[u];
        int shared[3], nshared = 0, only1 = -1, only2 = -1;
        for (int x : t1) {
          if (std::find(t2.begin(), t2.end(), x) != t2.end())
            shared[nshared++] = x;
          else
            only1 = x;
        }
        if (nshared != 2) continue;
        for (int x : t2)
          if (x != shared[0] && x != shared[1]) only2 = x;
        const double before =
            std::max(triangle_cost(t1[0], t1[1], t1[2]), triangle_cost(t2[0], t2[1], t2[2]));
        const auto n1 = sorted_triangle(only1, only2, shared[0]);
        const auto n2 = sorted_triangle(only1, only2, shared[1]);
        const double after =
            std::max(triangle_cost(n1[0], n1[1], n1[2]), triangle_cost(n2[0], n2[1], n2[2]));
        if (after < 1 && after < before - tolerance) {
          out.triangles[s] = n1;
          out.triangles[u] = n2;
          swapped = true;
        }
      }
  }
  out.max_cost = 0;
  for (const auto& t : out.triangles)
    out.max_cost = std::max(out.max_cost, triangle_cost(t[0], t[1], t[2]));
  return true;
}

void RingTriangulator::tets_of(const RingTriangulation& t, std::vector<int32_t>& tet_nodes) const {
  tet_nodes.clear();
  for (const auto& tri : t.triangles) {
    const int32_t ri = ring_[tri[0]], rj = ring_[tri[1]], rk = ring_[tri[2]];
    tet_nodes.insert(tet_nodes.end(), {ri, rj, rk, b_});
    tet_nodes.insert(tet_nodes.end(), {ri, rk, rj, a_});
  }
}

bool face_flip_tets(const TetMesh& mesh, TetCostFn cost, int32_t t, int f, int32_t nb, double bound,
                    int32_t nodes[12], double& worst, double* costs) {
  const int32_t* tn = mesh.tet(t);
  const int32_t p = tn[f], q = mesh.tet(nb >> 2)[nb & 3];
  const int32_t face[3] = {tn[kLocalFaceNodes[f][0]], tn[kLocalFaceNodes[f][1]],
                           tn[kLocalFaceNodes[f][2]]};
  worst = 0;
  const bool inline_cost = cost == &quality::cost;
  for (int i = 0; i < 3; ++i) {
    int32_t* n = nodes + 4 * i;
    n[0] = face[i];
    n[1] = face[(i + 1) % 3];
    n[2] = p;
    n[3] = q;
    const double c = quality::detail::cost_through(
        cost, inline_cost, std::as_const(mesh).node(n[0]), std::as_const(mesh).node(n[1]),
        std::as_const(mesh).node(n[2]), std::as_const(mesh).node(n[3]));
    if (costs) costs[i] = c;
    worst = std::max(worst, c);
    if (!(worst < bound) || !(c < 1)) return false;
  }
  return true;
}

}  // namespace tetmesh
