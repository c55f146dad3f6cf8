// Boundary recovery by flips that strictly lower a crossing count, then Steiner points.
#include "generation/boundary_recovery.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_set>

#include "geometry/predicates.hpp"
#include "insertion/insertion.hpp"
#include "mesh/mesh_faces.hpp"

namespace tetmesh::generation {

namespace {

constexpr int kInfinity = 1 << 28;

uint64_t edge_key(int32_t a, int32_t b) {
  if (a > b) std::swap(a, b);
  return static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32 | static_cast<uint32_t>(b);
}

// What must become a face (c >= 0) or an edge (c < 0) of the mesh.
struct Target {
  int32_t a, b, c;
  bool face() const { return c >= 0; }
};

// A crossed element: a face (tet, local face) or an edge (tet, two nodes).
struct Crossing {
  int32_t tet;
  int face;  // -1 for an edge
  int32_t u, v;
};

class Recoverer {
 public:
  Recoverer(TetMesh& mesh, const RecoveryOptions& options) : m_(mesh), options_(options) {}

  std::unordered_set<uint64_t> required;
  std::unordered_set<FaceKey, FaceKeyHash> recovered;
  RecoveryStats stats;

  // Flips until the target exists or no flip lowers its crossing count.
  bool recover_by_flips(const Target& t) {
    for (int iteration = 0; iteration < 100000; ++iteration) {
      if (exists(t)) return true;
      collect(t);
      if (crossings_.empty()) return false;
      if (!flip_best(t)) return false;
    }
    return false;
  }

  // A Steiner point at the centroid of a tet the target crosses; false if none.
  bool add_steiner(const Target& t, int attempt) {
    collect(t);
    if (hit_.empty()) return false;
    const int32_t tet = hit_[static_cast<size_t>(attempt) % hit_.size()];
    const int32_t* n = m_.tet(tet);
    double p[3] = {0, 0, 0};
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k) p[k] += 0.25 * m_.node(n[i])[k];
    const int32_t node = m_.add_nodes(p, 1);
    PointInserter inserter(m_);
    inserter.set_hint(tet);
    const InsertResult r = inserter.insert_split(node);
    if (r.status != InsertStatus::kInserted) return false;
    ++stats.steiner_points;
    return true;
  }

  bool exists(const Target& t) {
    return t.face() ? mesh_has_face(m_, t.a, t.b, t.c) : mesh_has_edge(m_, t.a, t.b);
  }

 private:
  const double* p(int32_t v) const { return m_.node(v); }
  int orient(int32_t a, int32_t b, int32_t c, int32_t d) const {
    return geometry::orient3d(p(a), p(b), p(c), p(d));
  }

  // The open segment (a, b) crosses the open triangle (u, v, w) at one point.
  bool segment_crosses_triangle(int32_t a, int32_t b, int32_t u, int32_t v, int32_t w) const {
    const int o1 = orient(u, v, w, a), o2 = orient(u, v, w, b);
    if (o1 == 0 || o2 == 0 || o1 == o2) return false;
    const int s1 = orient(a, b, u, v), s2 = orient(a, b, v, w), s3 = orient(a, b, w, u);
    return s1 != 0 && s1 == s2 && s2 == s3;
  }

  // The open segments (a, b) and (u, v) cross at one point (coplanar, not collinear).
  bool segments_cross(int32_t a, int32_t b, int32_t u, int32_t v) const {
    if (a == u || a == v || b == u || b == v) return false;
    if (orient(a, b, u, v) != 0) return false;
    const double *pa = p(a), *pb = p(b), *pu = p(u), *pv = p(v);
    const double d1[3] = {pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
    double d2[3] = {pu[0] - pa[0], pu[1] - pa[1], pu[2] - pa[2]};
    double nrm[3] = {d1[1] * d2[2] - d1[2] * d2[1], d1[2] * d2[0] - d1[0] * d2[2],
                     d1[0] * d2[1] - d1[1] * d2[0]};
    if (nrm[0] == 0 && nrm[1] == 0 && nrm[2] == 0) {
      for (int k = 0; k < 3; ++k) d2[k] = pv[k] - pa[k];
      nrm[0] = d1[1] * d2[2] - d1[2] * d2[1];
      nrm[1] = d1[2] * d2[0] - d1[0] * d2[2];
      nrm[2] = d1[0] * d2[1] - d1[1] * d2[0];
    }
    int drop = 0;
    for (int k = 1; k < 3; ++k)
      if (std::fabs(nrm[k]) > std::fabs(nrm[drop])) drop = k;
    const int s1 = geometry::orient2d_projected(pa, pb, pu, drop);
    const int s2 = geometry::orient2d_projected(pa, pb, pv, drop);
    if (s1 == 0 || s2 == 0 || s1 == s2) return false;
    const int s3 = geometry::orient2d_projected(pu, pv, pa, drop);
    const int s4 = geometry::orient2d_projected(pu, pv, pb, drop);
    return s3 != 0 && s4 != 0 && s3 != s4;
  }

  // Does this face / edge count against the target?
  int face_cost(const Target& t, int32_t x, int32_t y, int32_t z) const {
    if (t.face()) return 0;
    return segment_crosses_triangle(t.a, t.b, x, y, z) ? 1 : 0;
  }
  int edge_cost(const Target& t, int32_t x, int32_t y) const {
    if (t.face()) return segment_crosses_triangle(x, y, t.a, t.b, t.c) ? 1 : 0;
    return segments_cross(t.a, t.b, x, y) ? 1 : 0;
  }

  // Crossed faces and edges, by a search over tets from the star of t.a that expands only
  // tets holding a crossed element (that set is connected through faces).
  void collect(const Target& t) {
    crossings_.clear();
    hit_.clear();
    if (visited_.size() < static_cast<size_t>(m_.tet_slot_count()))
      visited_.resize(m_.tet_slot_count(), 0);
    m_.tets_around_node(t.a, queue_);
    for (int32_t s : queue_) visited_[s] = 1;
    std::vector<uint64_t> seen_edges;
    std::vector<FaceKey> seen_faces;
    for (size_t q = 0; q < queue_.size(); ++q) {
      const int32_t s = queue_[q];
      const int32_t* n = m_.tet(s);
      bool hit = false;
      for (int f = 0; f < 4; ++f) {
        const int32_t x = n[kLocalFaceNodes[f][0]], y = n[kLocalFaceNodes[f][1]],
                      z = n[kLocalFaceNodes[f][2]];
        if (face_cost(t, x, y, z) == 0) continue;
        hit = true;
        const FaceKey k = sorted_face(x, y, z);
        if (std::find(seen_faces.begin(), seen_faces.end(), k) != seen_faces.end()) continue;
        seen_faces.push_back(k);
        crossings_.push_back({s, f, -1, -1});
      }
      for (const auto& e : kLocalEdgeNodes) {
        const int32_t x = n[e[0]], y = n[e[1]];
        if (edge_cost(t, x, y) == 0) continue;
        hit = true;
        const uint64_t k = edge_key(x, y);
        if (std::find(seen_edges.begin(), seen_edges.end(), k) != seen_edges.end()) continue;
        seen_edges.push_back(k);
        crossings_.push_back({s, -1, x, y});
      }
      if (!hit) continue;
      hit_.push_back(s);
      for (int f = 0; f < 4; ++f) {
        const int32_t nb = m_.neighbor(s, f);
        if (nb < 0 || visited_[nb >> 2]) continue;
        visited_[nb >> 2] = 1;
        queue_.push_back(nb >> 2);
      }
    }
    for (int32_t s : queue_) visited_[s] = 0;
  }

  struct Candidate {
    int delta = 0;
    std::vector<int32_t> old_tets, new_nodes;
    bool edge_removal = false;
  };

  void try_face_flip(const Target& t, const Crossing& c, Candidate& best) {
    const int32_t nb = m_.neighbor(c.tet, c.face);
    if (nb < 0 || m_.face_is_boundary(c.tet, c.face)) return;
    const int32_t* n = m_.tet(c.tet);
    const int32_t x = n[kLocalFaceNodes[c.face][0]], y = n[kLocalFaceNodes[c.face][1]],
                  z = n[kLocalFaceNodes[c.face][2]];
    if (recovered.count(sorted_face(x, y, z))) return;
    const int32_t pa = n[c.face], qa = m_.tet(nb >> 2)[nb & 3];
    const int32_t f[3] = {x, y, z};
    int sign = 0;
    for (int i = 0; i < 3; ++i) {
      const int s = orient(f[i], f[(i + 1) % 3], pa, qa);
      if (s == 0 || (sign != 0 && s != sign)) return;
      sign = s;
    }
    int delta = edge_cost(t, pa, qa) - face_cost(t, x, y, z);
    for (int i = 0; i < 3; ++i) delta += face_cost(t, pa, qa, f[i]);
    if (delta >= best.delta) return;
    best.delta = delta;
    best.edge_removal = false;
    best.old_tets = {c.tet, nb >> 2};
    best.new_nodes.clear();
    for (int i = 0; i < 3; ++i) {
      const int32_t u = f[i], v = f[(i + 1) % 3];
      if (sign > 0)
        best.new_nodes.insert(best.new_nodes.end(), {u, v, pa, qa});
      else
        best.new_nodes.insert(best.new_nodes.end(), {u, v, qa, pa});
    }
  }

  void try_edge_removal(const Target& t, const Crossing& c, Candidate& best) {
    if (required.count(edge_key(c.u, c.v))) return;
    m_.edge_ring(c.tet, c.u, c.v, ring_, true, options_.max_ring);
    if (!ring_.closed) return;
    const int n = static_cast<int>(ring_.ring.size());
    if (n < 3 || n > options_.max_ring) return;
    const int32_t A = ring_.a, B = ring_.b;
    const std::vector<int32_t>& r = ring_.ring;
    int old_cost = edge_cost(t, A, B);
    for (int i = 0; i < n; ++i) old_cost += face_cost(t, A, B, r[i]);
    // Interval DP over the ring polygon: cost[i][k] = cheapest triangulation of r_i..r_k.
    int cost[12][12], split[12][12];
    auto diagonal = [&](int i, int j) {
      if (j - i < 2 || (i == 0 && j == n - 1)) return 0;
      return edge_cost(t, r[i], r[j]) + face_cost(t, A, r[i], r[j]) + face_cost(t, B, r[i], r[j]);
    };
    for (int i = 0; i + 1 < n; ++i) cost[i][i + 1] = 0;
    for (int len = 2; len < n; ++len)
      for (int i = 0; i + len < n; ++i) {
        const int k = i + len;
        cost[i][k] = kInfinity;
        split[i][k] = -1;
        for (int j = i + 1; j < k; ++j) {
          if (cost[i][j] >= kInfinity || cost[j][k] >= kInfinity) continue;
          if (orient(r[i], r[j], r[k], B) <= 0 || orient(r[i], r[k], r[j], A) <= 0) continue;
          const int total = cost[i][j] + cost[j][k] + face_cost(t, r[i], r[j], r[k]) +
                            diagonal(i, j) + diagonal(j, k);
          if (total < cost[i][k]) {
            cost[i][k] = total;
            split[i][k] = j;
          }
        }
      }
    if (cost[0][n - 1] >= kInfinity) return;
    const int delta = cost[0][n - 1] - old_cost;
    if (delta >= best.delta) return;
    best.delta = delta;
    best.edge_removal = true;
    best.old_tets = ring_.tets;
    best.new_nodes.clear();
    std::vector<std::array<int, 2>> stack = {{0, n - 1}};
    while (!stack.empty()) {
      const auto [i, k] = stack.back();
      stack.pop_back();
      if (k - i < 2) continue;
      const int j = split[i][k];
      best.new_nodes.insert(best.new_nodes.end(), {r[i], r[j], r[k], B});
      best.new_nodes.insert(best.new_nodes.end(), {r[i], r[k], r[j], A});
      stack.push_back({i, j});
      stack.push_back({j, k});
    }
  }

  bool flip_best(const Target& t) {
    Candidate best;
    for (const Crossing& c : crossings_) {
      if (c.face >= 0)
        try_face_flip(t, c, best);
      else
        try_edge_removal(t, c, best);
    }
    if (best.delta >= 0) return false;
    const int32_t region = m_.region(best.old_tets[0]);
    m_.replace_tets(best.old_tets.data(), static_cast<int>(best.old_tets.size()),
                    best.new_nodes.data(), static_cast<int>(best.new_nodes.size() / 4), region,
                    kInteriorFace, slots_);
    if (best.edge_removal)
      ++stats.edge_removals;
    else
      ++stats.flips_2_3;
    return true;
  }

  TetMesh& m_;
  RecoveryOptions options_;
  std::vector<Crossing> crossings_;
  std::vector<int32_t> hit_, queue_, slots_;
  std::vector<uint8_t> visited_;
  EdgeRing ring_;
};

}  // namespace

bool mesh_has_edge(const TetMesh& mesh, int32_t a, int32_t b) {
  std::vector<int32_t> star;
  mesh.tets_around_node(a, star);
  for (int32_t t : star)
    if (local_index(mesh.tet(t), b) >= 0) return true;
  return false;
}

bool mesh_has_face(const TetMesh& mesh, int32_t a, int32_t b, int32_t c) {
  std::vector<int32_t> star;
  mesh.tets_around_node(a, star);
  for (int32_t t : star)
    if (local_index(mesh.tet(t), b) >= 0 && local_index(mesh.tet(t), c) >= 0) return true;
  return false;
}

RecoveryStats recover_boundary(TetMesh& mesh, const std::vector<int32_t>& tris,
                               const RecoveryOptions& options) {
  Recoverer rec(mesh, options);
  const size_t count = tris.size() / 3;
  rec.stats.triangles = static_cast<int64_t>(count);
  for (size_t i = 0; i < count; ++i)
    for (int k = 0; k < 3; ++k)
      rec.required.insert(edge_key(tris[3 * i + k], tris[3 * i + (k + 1) % 3]));
  std::vector<int32_t> missing;
  for (size_t i = 0; i < count; ++i) {
    const int32_t* t = &tris[3 * i];
    if (mesh_has_face(mesh, t[0], t[1], t[2]))
      rec.recovered.insert(sorted_face(t[0], t[1], t[2]));
    else
      missing.push_back(static_cast<int32_t>(i));
  }
  rec.stats.missing_after_insertion = static_cast<int64_t>(missing.size());

  // A triangle is recovered when its three edges and then the face itself are.
  auto try_triangle = [&](int32_t i) {
    const int32_t* t = &tris[3 * static_cast<size_t>(i)];
    for (int k = 0; k < 3; ++k)
      if (!rec.recover_by_flips({t[k], t[(k + 1) % 3], -1})) return false;
    if (!rec.recover_by_flips({t[0], t[1], t[2]})) return false;
    rec.recovered.insert(sorted_face(t[0], t[1], t[2]));
    return true;
  };
  // Passes of flips until nothing more comes back: recovering one triangle can unblock
  // another.
  std::vector<int32_t> pending = missing, next;
  for (bool progress = true; progress && !pending.empty();) {
    progress = false;
    next.clear();
    for (int32_t i : pending) {
      if (try_triangle(i)) {
        ++rec.stats.recovered_by_flips;
        progress = true;
      } else {
        next.push_back(i);
      }
    }
    pending.swap(next);
  }
  // Steiner points, item by item.
  for (int32_t i : pending) {
    const int32_t* t = &tris[3 * static_cast<size_t>(i)];
    bool done = false;
    for (int attempt = 0; attempt < options.max_steiner_per_item && !done; ++attempt) {
      if (options.max_steiner_total >= 0 && rec.stats.steiner_points >= options.max_steiner_total)
        break;
      Target stuck = {t[0], t[1], t[2]};
      for (int k = 0; k < 3; ++k)
        if (!rec.exists({t[k], t[(k + 1) % 3], -1})) {
          stuck = {t[k], t[(k + 1) % 3], -1};
          break;
        }
      if (!rec.add_steiner(stuck, attempt)) break;
      done = try_triangle(i);
    }
    if (done)
      ++rec.stats.recovered_with_steiner;
    else
      rec.stats.unrecovered_triangles.push_back(i);
  }
  // A later Steiner point or flip never removes a recovered face, but check the final state.
  std::vector<int32_t> lost;
  for (int32_t i : rec.stats.unrecovered_triangles) {
    const int32_t* t = &tris[3 * static_cast<size_t>(i)];
    if (!mesh_has_face(mesh, t[0], t[1], t[2])) lost.push_back(i);
  }
  rec.stats.unrecovered_triangles = lost;
  rec.stats.unrecovered = static_cast<int64_t>(lost.size());
  return rec.stats;
}

}  // namespace tetmesh::generation
