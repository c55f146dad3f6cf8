// Boundary recovery by flips that strictly lower a crossing count, then Steiner points.
#include "generation/boundary_recovery.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include "common/geometry.hpp"
#include "common/status.hpp"
#include "generation/steiner_suppression.hpp"
#include "geometry/predicates.hpp"
#include "insertion/insertion.hpp"
#include "insertion/point_location.hpp"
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
  bool ring_edge_moves = false;
  std::unordered_set<FaceKey, FaceKeyHash> recovered;
  RecoveryStats stats;

  // Flips until the target exists or no flip lowers its crossing count.
  bool recover_by_flips(const Target& t) {
    removed_.clear();
    neutral_left_ = 0;
    for (int iteration = 0; iteration < 100000; ++iteration) {
      if (exists(t)) return true;
      collect(t);
      if (crossings_.empty()) return false;
      if (!flip_best(t, options_.search_depth, 0)) return false;
    }
    return false;
  }

  // A Steiner point at the centroid of a tet the target crosses; false if none.
  // A Steiner point near the target: its centre (midpoint of the edge, centroid of the
  // triangle) pulled towards the centroid of the tet holding it (first attempt) or of a
  // tet the target crosses (later ones). Only a point strictly inside a tet is used, so the
  // 1-4 split never touches a recovered face.
  bool add_steiner(const Target& t, int attempt) {
    collect(t);
    if (hit_.empty()) return false;
    double c[3];
    for (int k = 0; k < 3; ++k)
      c[k] = t.face() ? (p(t.a)[k] + p(t.b)[k] + p(t.c)[k]) / 3 : 0.5 * (p(t.a)[k] + p(t.b)[k]);
    int32_t tet = hit_[static_cast<size_t>(attempt) % hit_.size()];
    if (attempt == 0) {
      const PointLocation loc = locator_.locate(m_, c, hit_[0]);
      if (loc.where != Location::kOutside) tet = loc.tet;
    }
    const int32_t* n = m_.tet(tet);
    double q[3] = {0, 0, 0};
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k) q[k] += 0.25 * m_.node(n[i])[k];
    const double w = attempt == 0 ? 0.3 : 0.6;
    for (int k = 0; k < 3; ++k) q[k] = c[k] + w * (q[k] - c[k]);
    const PointLocation where = locator_.locate(m_, q, tet);
    if (where.where != Location::kInside) return false;
    const int32_t node = m_.add_nodes(q, 1);
    PointInserter inserter(m_);
    inserter.set_hint(where.tet);
    if (inserter.insert_split(node).status != InsertStatus::kInserted) return false;
    ++stats.steiner_points;
    return true;
  }

  // A mesh edge that crosses the missing edge t in its plane (tet, x, y); false if none.
  bool coplanar_crossing(const Target& t, int32_t& tet, int32_t& x, int32_t& y) {
    collect(t);
    for (const Crossing& c : crossings_)
      if (c.face < 0) {
        tet = c.tet;
        x = c.u;
        y = c.v;
        return true;
      }
    return false;
  }

  // Splits edge (x, y) of tet at the new node `node` (near the edge): every tet around it
  // in two. False, with the mesh unchanged, if the ring is open or a new tet is not
  // positive.
  bool split_edge_at(int32_t tet, int32_t x, int32_t y, int32_t node) {
    m_.edge_ring(tet, x, y, ring_, true);
    if (!ring_.closed) return false;
    std::vector<int32_t> nodes;
    for (int32_t s : ring_.tets) {
      const int32_t* n = m_.tet(s);
      for (int32_t replaced : {x, y}) {
        const size_t at = nodes.size();
        nodes.insert(nodes.end(), n, n + 4);
        for (int i = 0; i < 4; ++i)
          if (nodes[at + i] == replaced) nodes[at + i] = node;
        if (!positive(nodes[at], nodes[at + 1], nodes[at + 2], nodes[at + 3])) return false;
      }
    }
    m_.replace_tets(ring_.tets.data(), static_cast<int>(ring_.tets.size()), nodes.data(),
                    static_cast<int>(nodes.size() / 4), m_.region(ring_.tets[0]), kInteriorFace,
                    slots_);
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
  // A new tet must be positive exactly and in the floating-point sign TetMesh::check uses.
  bool positive(int32_t a, int32_t b, int32_t c, int32_t d) const {
    return orient(a, b, c, d) > 0 && orientation(p(a), p(b), p(c), p(d)) > 0;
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

  // A flip described by nodes, so it stays meaningful after other flips renumber slots:
  // a 2-3 flip of face (x, y, z), or the removal of edge (x, y) by a ring triangulation.
  struct Move {
    int delta = 0;
    bool edge_removal = false;
    int32_t x = -1, y = -1, z = -1;
    std::vector<int32_t> new_nodes;
    std::vector<uint64_t> created;  // keys of the edges it creates
  };

  void face_flip_move(const Target& t, int32_t tet, int face, std::vector<Move>& moves) {
    const int32_t nb = m_.neighbor(tet, face);
    if (nb < 0 || m_.face_is_boundary(tet, face)) return;
    const int32_t* n = m_.tet(tet);
    const int32_t x = n[kLocalFaceNodes[face][0]], y = n[kLocalFaceNodes[face][1]],
                  z = n[kLocalFaceNodes[face][2]];
    if (recovered.count(sorted_face(x, y, z))) return;
    const int32_t pa = n[face], qa = m_.tet(nb >> 2)[nb & 3];
    const int32_t f[3] = {x, y, z};
    int sign = 0;
    for (int i = 0; i < 3; ++i) {
      const int s = orient(f[i], f[(i + 1) % 3], pa, qa);
      if (s == 0 || (sign != 0 && s != sign)) return;
      sign = s;
    }
    for (int i = 0; i < 3; ++i) {
      const int32_t u = f[i], v = f[(i + 1) % 3];
      if (sign > 0 ? !positive(u, v, pa, qa) : !positive(u, v, qa, pa)) return;
    }
    Move m;
    m.delta = edge_cost(t, pa, qa) - face_cost(t, x, y, z);
    for (int i = 0; i < 3; ++i) m.delta += face_cost(t, pa, qa, f[i]);
    m.x = x;
    m.y = y;
    m.z = z;
    m.created.push_back(edge_key(pa, qa));
    for (int i = 0; i < 3; ++i) {
      const int32_t u = f[i], v = f[(i + 1) % 3];
      if (sign > 0)
        m.new_nodes.insert(m.new_nodes.end(), {u, v, pa, qa});
      else
        m.new_nodes.insert(m.new_nodes.end(), {u, v, qa, pa});
    }
    moves.push_back(std::move(m));
  }

  // Fills ring_ for edge (u, v) of tet; false if the edge may not or cannot be removed.
  bool removable_ring(int32_t tet, int32_t u, int32_t v) {
    if (required.count(edge_key(u, v))) return false;
    m_.edge_ring(tet, u, v, ring_, true, options_.max_ring);
    const int n = static_cast<int>(ring_.ring.size());
    return ring_.closed && n >= 3 && n <= options_.max_ring;
  }

  void edge_removal_move(const Target& t, int32_t tet, int32_t u, int32_t v,
                         std::vector<Move>& moves) {
    if (!removable_ring(tet, u, v)) return;
    const int n = static_cast<int>(ring_.ring.size());
    const int32_t A = ring_.a, B = ring_.b;
    const std::vector<int32_t>& r = ring_.ring;
    int old_cost = edge_cost(t, A, B);
    for (int i = 0; i < n; ++i) old_cost += face_cost(t, A, B, r[i]);
    // Interval DP over the ring polygon: cost(i, k) = cheapest triangulation of r_i..r_k.
    dp_cost_.assign(static_cast<size_t>(n) * n, kInfinity);
    dp_split_.assign(static_cast<size_t>(n) * n, -1);
    auto cost = [&](int i, int k) -> int& { return dp_cost_[static_cast<size_t>(i) * n + k]; };
    auto split = [&](int i, int k) -> int& { return dp_split_[static_cast<size_t>(i) * n + k]; };
    auto diagonal = [&](int i, int j) {
      if (j - i < 2 || (i == 0 && j == n - 1)) return 0;
      return edge_cost(t, r[i], r[j]) + face_cost(t, A, r[i], r[j]) + face_cost(t, B, r[i], r[j]);
    };
    for (int i = 0; i + 1 < n; ++i) cost(i, i + 1) = 0;
    for (int len = 2; len < n; ++len)
      for (int i = 0; i + len < n; ++i) {
        const int k = i + len;
        cost(i, k) = kInfinity;
        split(i, k) = -1;
        for (int j = i + 1; j < k; ++j) {
          if (cost(i, j) >= kInfinity || cost(j, k) >= kInfinity) continue;
          if (!positive(r[i], r[j], r[k], B) || !positive(r[i], r[k], r[j], A)) continue;
          const int total = cost(i, j) + cost(j, k) + face_cost(t, r[i], r[j], r[k]) +
                            diagonal(i, j) + diagonal(j, k);
          if (total < cost(i, k)) {
            cost(i, k) = total;
            split(i, k) = j;
          }
        }
      }
    if (cost(0, n - 1) >= kInfinity) return;
    Move m;
    m.delta = cost(0, n - 1) - old_cost;
    m.edge_removal = true;
    m.x = A;
    m.y = B;
    std::vector<std::array<int, 2>> stack = {{0, n - 1}};
    while (!stack.empty()) {
      const auto [i, k] = stack.back();
      stack.pop_back();
      if (k - i < 2) continue;
      const int j = split(i, k);
      if (j - i >= 2) m.created.push_back(edge_key(r[i], r[j]));
      if (k - j >= 2) m.created.push_back(edge_key(r[j], r[k]));
      m.new_nodes.insert(m.new_nodes.end(), {r[i], r[j], r[k], B});
      m.new_nodes.insert(m.new_nodes.end(), {r[i], r[k], r[j], A});
      stack.push_back({i, j});
      stack.push_back({j, k});
    }
    moves.push_back(std::move(m));
  }

  // Every flip of a crossed element; with `around`, also the 2-3 flips of the faces around
  // crossed edges (they shrink the edge's ring, so that its removal may become possible).
  void gather_moves(const Target& t, bool around, std::vector<Move>& moves) {
    moves.clear();
    for (const Crossing& c : crossings_) {
      if (c.face >= 0) {
        face_flip_move(t, c.tet, c.face, moves);
        if (!around) continue;
        // A crossed face whose 2-3 flip is not convex: removing one of its edges (the
        // reflex one) changes the tets on both sides.
        const int32_t* n = m_.tet(c.tet);
        for (int i = 0; i < 3; ++i) {
          const int32_t u = n[kLocalFaceNodes[c.face][i]],
                        v = n[kLocalFaceNodes[c.face][(i + 1) % 3]];
          edge_removal_move(t, c.tet, u, v, moves);
        }
        continue;
      }
      edge_removal_move(t, c.tet, c.u, c.v, moves);
      if (!around || !removable_ring(c.tet, c.u, c.v)) continue;
      const std::vector<int32_t> ring_tets = ring_.tets, ring_nodes = ring_.ring;
      for (int32_t rt : ring_tets) {
        const int32_t* n = m_.tet(rt);
        // The faces of rt holding the edge are opposite its two other nodes.
        for (int f = 0; f < 4; ++f)
          if (n[f] != c.u && n[f] != c.v) face_flip_move(t, rt, f, moves);
      }
      // Edges from the crossed edge's ends to its ring (TetGen's flipnm recursion): where a
      // face of the ring cannot be flipped, one of these is what makes it non-convex.
      for (size_t i = 0; ring_edge_moves && i < ring_nodes.size(); ++i) {
        const int32_t rt = ring_tets[i % ring_tets.size()];
        if (local_index(m_.tet(rt), ring_nodes[i]) < 0) continue;
        edge_removal_move(t, rt, c.u, ring_nodes[i], moves);
        edge_removal_move(t, rt, c.v, ring_nodes[i], moves);
      }
    }
  }

  // The tets a move replaces, found from its nodes in the current mesh; false if gone.
  bool old_tets_of(const Move& m, std::vector<int32_t>& old) {
    old.clear();
    m_.tets_around_node(m.x, star_);
    for (int32_t s : star_) {
      const int32_t* n = m_.tet(s);
      if (local_index(n, m.y) < 0) continue;
      if (m.edge_removal) {
        m_.edge_ring(s, m.x, m.y, ring_, true, options_.max_ring);
        if (!ring_.closed || 2 * (ring_.tets.size() - 2) != m.new_nodes.size() / 4) return false;
        old = ring_.tets;
        return true;
      }
      const int lz = local_index(n, m.z);
      if (lz < 0) continue;
      int f = 0;
      while (n[f] == m.x || n[f] == m.y || n[f] == m.z) ++f;
      const int32_t nb = m_.neighbor(s, f);
      if (nb < 0) return false;
      old = {s, nb >> 2};
      return true;
    }
    return false;
  }

  // Faces that appear once among the tets (4 node ids each), sorted.
  static std::vector<FaceKey> hull_faces(const std::vector<int32_t>& nodes) {
    std::vector<FaceKey> all;
    for (size_t i = 0; i < nodes.size(); i += 4)
      for (int f = 0; f < 4; ++f) all.push_back(face_key(&nodes[i], f));
    std::sort(all.begin(), all.end());
    std::vector<FaceKey> once;
    for (size_t i = 0; i < all.size();) {
      size_t j = i;
      while (j < all.size() && all[j] == all[i]) ++j;
      if (j - i == 1) once.push_back(all[i]);
      i = j;
    }
    return once;
  }
  // The move still fits the mesh: its new tets fill exactly the old tets' cavity.
  bool same_hull(const std::vector<int32_t>& old, const std::vector<int32_t>& new_nodes) const {
    std::vector<int32_t> old_nodes;
    for (int32_t s : old) old_nodes.insert(old_nodes.end(), m_.tet(s), m_.tet(s) + 4);
    return hull_faces(old_nodes) == hull_faces(new_nodes);
  }

  // Applies the move; the replaced tets' nodes go to undo_nodes, the new slots to slots_.
  bool apply(const Move& m, std::vector<int32_t>& undo_nodes) {
    if (!old_tets_of(m, old_) || !same_hull(old_, m.new_nodes)) return false;
    undo_nodes.clear();
    for (int32_t s : old_) undo_nodes.insert(undo_nodes.end(), m_.tet(s), m_.tet(s) + 4);
    m_.replace_tets(old_.data(), static_cast<int>(old_.size()), m.new_nodes.data(),
                    static_cast<int>(m.new_nodes.size() / 4), m_.region(old_[0]), kInteriorFace,
                    slots_);
    if (m.edge_removal)
      ++stats.edge_removals;
    else
      ++stats.flips_2_3;
    return true;
  }

  // Puts back the tets a move replaced. Its new tets are found by their nodes: a nested
  // move that was undone in between may have put them in other slots.
  void undo(const Move& m, const std::vector<int32_t>& undo_nodes) {
    std::vector<int32_t> made;
    for (size_t i = 0; i < m.new_nodes.size(); i += 4) {
      m_.tets_around_node(m.new_nodes[i], star_);
      for (int32_t s : star_)
        if (same_nodes(m_.tet(s), &m.new_nodes[i])) {
          made.push_back(s);
          break;
        }
    }
    if (made.size() != m.new_nodes.size() / 4)
      fail(Status::kInternal, "boundary recovery: a flip to undo is no longer in the mesh");
    m_.replace_tets(made.data(), static_cast<int>(made.size()), undo_nodes.data(),
                    static_cast<int>(undo_nodes.size() / 4), m_.region(made[0]), kInteriorFace,
                    slots_);
    if (m.edge_removal)
      --stats.edge_removals;
    else
      --stats.flips_2_3;
  }

  static const Move* best_of(const std::vector<Move>& moves) {
    const Move* best = nullptr;
    for (const Move& m : moves)
      if (!best || m.delta < best->delta) best = &m;
    return best;
  }

  // One step: the best flip that lowers the crossing count, else a sequence of up to
  // `depth` flips that lowers it in sum (the first ones may raise it), else false. A failed
  // sequence is undone.
  bool flip_best(const Target& t, int depth, int raised) {
    std::vector<Move> moves;
    gather_moves(t, false, moves);
    const Move* best = best_of(moves);
    std::vector<int32_t> undo_nodes;
    if (best && raised + best->delta < 0) return apply(*best, undo_nodes);
    if (depth <= 1) return false;
    // A flip that keeps the count (Sloan's rule in 2D: a crossed edge flipped to one that
    // still crosses), never re-creating an edge this target's flips removed, so no cycle.
    if (raised == 0 && neutral_left_ > 0)
      for (const Move& m : moves) {
        if (m.delta != 0 || !m.edge_removal) continue;
        bool tabu = false;
        for (uint64_t e : m.created) tabu = tabu || removed_.count(e) > 0;
        if (tabu || !apply(m, undo_nodes)) continue;
        --neutral_left_;
        removed_.insert(edge_key(m.x, m.y));
        return true;
      }
    gather_moves(t, true, moves);
    std::sort(moves.begin(), moves.end(),
              [](const Move& a, const Move& b) { return a.delta < b.delta; });
    const size_t tries = std::min<size_t>(moves.size(), depth > 2 ? 24 : 48);
    for (size_t i = 0; i < tries; ++i) {
      const Move first = moves[i];
      if (raised + first.delta > 2 || !apply(first, undo_nodes)) continue;
      collect(t);
      if (flip_best(t, depth - 1, raised + first.delta)) return true;
      undo(first, undo_nodes);
    }
    return false;
  }

  TetMesh& m_;
  RecoveryOptions options_;
  std::vector<Crossing> crossings_;
  std::vector<int32_t> hit_, queue_, slots_, star_, old_;
  std::vector<uint8_t> visited_;
  PointLocator locator_;
  std::unordered_set<uint64_t> removed_;  // edges removed by neutral flips of this target
  int neutral_left_ = 0;
  EdgeRing ring_;
  std::vector<int> dp_cost_, dp_split_;  // the ring triangulation's interval tables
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

namespace {

// The pieces of the input triangles while surface edges are split; piece i < count is
// triangle i until split.
class SurfaceSplitter {
 public:
  SurfaceSplitter(Recoverer& rec, TetMesh& mesh, const std::vector<int32_t>& tris)
      : rec_(rec), m_(mesh) {
    for (size_t i = 0; i < tris.size() / 3; ++i)
      add_piece({{tris[3 * i], tris[3 * i + 1], tris[3 * i + 2]}, static_cast<int32_t>(i)});
    for (size_t i = 0; i < pieces_.size(); ++i) set_tag(pieces_[i].nodes, kProtected);
  }

  // Recovered pieces carry a boundary tag while points are inserted, so that Bowyer-Watson
  // cavities stop at them; interior again at the end (the caller tags the boundary).
  void untag_all() {
    for (size_t i = 0; i < pieces_.size(); ++i)
      if (alive_[i]) set_tag(pieces_[i].nodes, kInteriorFace);
  }

  bool alive(int32_t id) const { return alive_[id] != 0; }

  // Flips for the piece's edges and face; true if it is a face now.
  bool recover(int32_t id) {
    const std::array<int32_t, 3>& t = pieces_[id].nodes;
    for (int k = 0; k < 3; ++k)
      if (!rec_.recover_by_flips({t[k], t[(k + 1) % 3], -1})) return false;
    if (!rec_.recover_by_flips({t[0], t[1], t[2]})) return false;
    rec_.recovered.insert(sorted_face(t[0], t[1], t[2]));
    set_tag(t, kProtected);
    return true;
  }

  // The edge to split for a piece that flips do not recover: its longest missing edge, or
  // its longest edge if all three exist.
  std::array<int32_t, 2> edge_to_split(int32_t id) const {
    const std::array<int32_t, 3>& t = pieces_[id].nodes;
    int best = -1;
    double best_length = -1;
    for (int pass = 0; pass < 2 && best < 0; ++pass)
      for (int k = 0; k < 3; ++k) {
        const int32_t u = t[k], w = t[(k + 1) % 3];
        if (pass == 0 && mesh_has_edge(m_, u, w)) continue;
        const double length = distance2(u, w);
        if (length > best_length) {
          best_length = length;
          best = k;
        }
      }
    return {t[best], t[(best + 1) % 3]};
  }

  // Splits surface edge (u, w) at its midpoint; the new pieces that are not faces yet go
  // to `queue`. False if the point could not be inserted.
  bool split(int32_t u, int32_t w, std::vector<int32_t>& queue) {
    const int32_t node = insert_on_edge(u, w);
    if (node < 0) return false;
    ++rec_.stats.surface_steiner_points;
    steiner_.push_back(node);
    rec_.required.erase(edge_key(u, w));
    const std::vector<int32_t> holders = pieces_of_edge_[edge_key(u, w)];
    for (int32_t id : holders) {
      if (!alive_[id]) continue;
      const SurfacePiece old = pieces_[id];
      kill(id);
      int k = 0;
      while (!((old.nodes[k] == u && old.nodes[(k + 1) % 3] == w) ||
               (old.nodes[k] == w && old.nodes[(k + 1) % 3] == u)))
        ++k;
      const int32_t x = old.nodes[k], y = old.nodes[(k + 1) % 3], z = old.nodes[(k + 2) % 3];
      for (const std::array<int32_t, 3>& nodes :
           {std::array<int32_t, 3>{x, node, z}, std::array<int32_t, 3>{node, y, z}}) {
        const int32_t child = add_piece({nodes, old.parent});
        if (mesh_has_face(m_, nodes[0], nodes[1], nodes[2])) {
          rec_.recovered.insert(sorted_face(nodes[0], nodes[1], nodes[2]));
          set_tag(nodes, kProtected);
        } else
          queue.push_back(child);
      }
    }
    return true;
  }

  // Moves every surface Steiner point off the surface; returns how many.
  int64_t suppress_all() {
    int64_t done = 0;
    for (bool progress = true; progress;) {
      progress = false;
      for (size_t i = steiner_.size(); i-- > 0;) {
        const int32_t v = steiner_[i];
        if (v < 0) continue;
        std::vector<SurfacePiece> around;
        std::vector<int32_t> ids;
        for (int32_t id : pieces_of_node_[v])
          if (alive_[id]) {
            around.push_back(pieces_[id]);
            ids.push_back(id);
          }
        const SuppressionResult r = suppress_surface_steiner(m_, v, around);
        if (!r.ok) continue;
        rec_.stats.steiner_points += static_cast<int64_t>(r.moved_nodes.size()) - 1;
        for (int32_t id : ids) kill(id);
        for (const SurfacePiece& piece : r.merged) {
          add_piece(piece);
          rec_.recovered.insert(sorted_face(piece.nodes[0], piece.nodes[1], piece.nodes[2]));
          set_tag(piece.nodes, kProtected);
        }
        steiner_[i] = -1;
        ++done;
        progress = true;
      }
    }
    return done;
  }

 private:
  double distance2(int32_t u, int32_t w) const {
    double d = 0;
    for (int k = 0; k < 3; ++k)
      d += (m_.node(u)[k] - m_.node(w)[k]) * (m_.node(u)[k] - m_.node(w)[k]);
    return d;
  }

  static constexpr int32_t kProtected = 1;

  // The point that splits missing edge (u, w): where a mesh edge crosses it in its plane
  // (that edge is split there, so the crossing is gone: Shewchuk's and Si's segment
  // splitting), else its midpoint by Bowyer-Watson. The new node, or -1.
  int32_t insert_on_edge(int32_t u, int32_t w) {
    int32_t tet = -1, x = -1, y = -1;
    if (!mesh_has_edge(m_, u, w) && rec_.coplanar_crossing({u, w, -1}, tet, x, y)) {
      const Vec3 a = load(m_.node(u)), d1 = load(m_.node(w)) - a;
      const Vec3 b = load(m_.node(x)), d2 = load(m_.node(y)) - b;
      // a + s d1 = b + t d2, least squares in 3D (the lines meet in exact arithmetic).
      const double a11 = dot(d1, d1), a12 = -dot(d1, d2), a22 = dot(d2, d2);
      const double r1 = dot(d1, b - a), r2 = -dot(d2, b - a);
      const double det = a11 * a22 - a12 * a12;
      if (det > 0) {
        const double s = (r1 * a22 - a12 * r2) / det;
        if (s > 0.01 && s < 0.99) {
          const Vec3 q = a + s * d1;
          const double point[3] = {q.x, q.y, q.z};
          const int32_t node = m_.add_nodes(point, 1);
          if (rec_.split_edge_at(tet, x, y, node)) return node;
          isolated_.push_back(node);
        }
      }
    }
    double mid[3];
    for (int k = 0; k < 3; ++k) mid[k] = 0.5 * (m_.node(u)[k] + m_.node(w)[k]);
    const int32_t node = m_.add_nodes(mid, 1);
    PointInserter inserter(m_);
    inserter.set_hint(m_.node_tet(u));
    if (inserter.insert_bowyer_watson(node).status != InsertStatus::kInserted) return -1;
    return node;
  }

  // Tags face (a, b, c) if it is a face of the mesh.
  void set_tag(const std::array<int32_t, 3>& t, int32_t tag) {
    m_.tets_around_node(t[0], star_);
    for (int32_t s : star_) {
      const int32_t* n = m_.tet(s);
      if (local_index(n, t[1]) < 0 || local_index(n, t[2]) < 0) continue;
      int f = 0;
      while (n[f] == t[0] || n[f] == t[1] || n[f] == t[2]) ++f;
      m_.set_face_tag(4 * s + f, tag);
      return;
    }
  }

  int32_t add_piece(const SurfacePiece& piece) {
    const int32_t id = static_cast<int32_t>(pieces_.size());
    pieces_.push_back(piece);
    alive_.push_back(1);
    for (int k = 0; k < 3; ++k) {
      const int32_t a = piece.nodes[k], b = piece.nodes[(k + 1) % 3];
      pieces_of_edge_[edge_key(a, b)].push_back(id);
      pieces_of_node_[a].push_back(id);
      rec_.required.insert(edge_key(a, b));
    }
    return id;
  }

  void kill(int32_t id) {
    alive_[id] = 0;
    const std::array<int32_t, 3>& t = pieces_[id].nodes;
    rec_.recovered.erase(sorted_face(t[0], t[1], t[2]));
  }

  Recoverer& rec_;
  TetMesh& m_;
  std::vector<SurfacePiece> pieces_;
  std::vector<uint8_t> alive_;
  std::unordered_map<uint64_t, std::vector<int32_t>> pieces_of_edge_;
  std::unordered_map<int32_t, std::vector<int32_t>> pieces_of_node_;
  std::vector<int32_t> steiner_, star_, isolated_;
};

// The last resort for the triangles flips and interior points left: surface edge splits,
// then the suppression of every point they put on the surface.
void recover_by_surface_splits(Recoverer& rec, TetMesh& mesh, const std::vector<int32_t>& tris,
                               const std::vector<int32_t>& pending,
                               const RecoveryOptions& options) {
  SurfaceSplitter splitter(rec, mesh, tris);
  const int64_t limit = options.max_surface_splits > 0
                            ? options.max_surface_splits
                            : 64 + 4 * static_cast<int64_t>(pending.size());
  std::vector<int32_t> queue(pending.rbegin(), pending.rend());
  int64_t splits = 0;
  while (!queue.empty()) {
    const int32_t id = queue.back();
    queue.pop_back();
    if (!splitter.alive(id) || splitter.recover(id)) continue;
    if (splits >= limit) break;
    const std::array<int32_t, 2> e = splitter.edge_to_split(id);
    if (!splitter.split(e[0], e[1], queue)) continue;
    ++splits;
  }
  rec.stats.suppressed_steiner_points = splitter.suppress_all();
  splitter.untag_all();
}

}  // namespace

RecoveryStats recover_boundary(TetMesh& mesh, const std::vector<int32_t>& tris,
                               const RecoveryOptions& options) {
  Recoverer rec(mesh, options);
  const int32_t first_steiner = mesh.node_count();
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
  // Phases: flips, then Steiner points. The wider flipnm-style neighbourhood
  // (ring_edge_moves) is off: measured, it recovers more on S00 but fewer on S04, and
  // mixing both in phases was worse on both.
  std::vector<int32_t> pending = missing, next;
  for (int phase = 0; phase < 2 && !pending.empty(); ++phase) {
    const bool steiner = phase == 1;  // flips first for every triangle, then Steiner points
    for (bool progress = true; progress && !pending.empty();) {
      progress = false;
      next.clear();
      for (int32_t i : pending) {
        const int32_t* t = &tris[3 * static_cast<size_t>(i)];
        bool done = try_triangle(i), used_steiner = false;
        for (int attempt = 0; steiner && attempt < options.max_steiner_per_item && !done;
             ++attempt) {
          if (options.max_steiner_total >= 0 &&
              rec.stats.steiner_points >= options.max_steiner_total)
            break;
          Target stuck = {t[0], t[1], t[2]};
          for (int k = 0; k < 3; ++k)
            if (!rec.exists({t[k], t[(k + 1) % 3], -1})) {
              stuck = {t[k], t[(k + 1) % 3], -1};
              break;
            }
          if (!rec.add_steiner(stuck, attempt)) continue;
          used_steiner = true;
          done = try_triangle(i);
        }
        if (done) {
          ++(used_steiner ? rec.stats.recovered_with_steiner : rec.stats.recovered_by_flips);
          progress = true;
        } else {
          next.push_back(i);
        }
      }
      pending.swap(next);
    }
  }
  if (!pending.empty() && options.max_surface_splits != 0) {
    recover_by_surface_splits(rec, mesh, tris, pending, options);
    for (int32_t i : pending) {
      const int32_t* t = &tris[3 * static_cast<size_t>(i)];
      if (mesh_has_face(mesh, t[0], t[1], t[2])) ++rec.stats.recovered_with_steiner;
    }
  }
  // A later Steiner point or flip never removes a recovered face, but check the final state.
  std::vector<int32_t> lost;
  for (size_t i = 0; i < count; ++i) {
    const int32_t* t = &tris[3 * i];
    if (!mesh_has_face(mesh, t[0], t[1], t[2])) lost.push_back(static_cast<int32_t>(i));
  }
  // Every Steiner point is inside the volume now; open the flat tets they sit in.
  if (lost.empty()) {
    std::vector<int32_t> steiner;
    for (int32_t v = first_steiner; v < mesh.node_count(); ++v)
      if (mesh.node_tet(v) >= 0) steiner.push_back(v);
    rec.stats.steiner_moves = spread_steiner_points(mesh, steiner);
  }
  rec.stats.unrecovered_triangles = lost;
  rec.stats.unrecovered = static_cast<int64_t>(lost.size());
  return rec.stats;
}

}  // namespace tetmesh::generation
