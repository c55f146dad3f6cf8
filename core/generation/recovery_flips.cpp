// Boundary recovery by flips that strictly lower a crossing count, then interior Steiner
// points (recovery_flips.hpp).
#include "generation/recovery_flips.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "common/geometry.hpp"
#include "common/status.hpp"
#include "geometry/predicates.hpp"
#include "insertion/insertion.hpp"

namespace tetmesh::generation::recovery {

namespace {

constexpr int kInfinity = 1 << 28;

// Moves q, a point pulled from c (on the triangle) towards a crossed tet's centroid, so that
// its height over the triangle's plane is at least 1/20 of its distance from c. The
// crossed tets of a flat part of the surface are flat along it, and so is their centroid:
// each Steiner point went nearer the plane than the last (S01: 6e-4, 1e-4, 7e-6, 5e-7 under
// z = 5), and the surface Steiner points suppressed among them could only be moved 2e-7 off
// it, leaving tets of WCN 2e7 that no later move or flip mends. A quarter was too far from
// the crossings: S01 then kept 20 triangles unrecovered.
void keep_off_plane(const TetMesh& mesh, const int32_t* triangle, const double c[3], double q[3]) {
  const Vec3 a = load(mesh.node(triangle[0]));
  const Vec3 normal = cross(load(mesh.node(triangle[1])) - a, load(mesh.node(triangle[2])) - a);
  const double length = norm(normal);
  const Vec3 offset = load(q) - load(c);
  const double reach = norm(offset);
  if (!(length > 0) || !(reach > 0)) return;
  const Vec3 n = (1 / length) * normal;
  const double height = dot(offset, n), least = 0.05 * reach;
  if (std::fabs(height) >= least) return;
  const Vec3 moved = load(c) + offset + ((height < 0 ? -least : least) - height) * n;
  q[0] = moved.x;
  q[1] = moved.y;
  q[2] = moved.z;
}

}  // namespace

bool Recoverer::recover_by_flips(const Target& t) {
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

bool Recoverer::add_steiner(const Target& t, int attempt, const int32_t* triangle) {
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
  if (triangle) keep_off_plane(m_, triangle, c, q);
  const PointLocation where = locator_.locate(m_, q, tet);
  if (where.where != Location::kInside) return false;
  // A 1-4 split checked in floating point too: insert_split checks exactly only, and a
  // point this near a face gave a tet of negative floating-point volume on S12.
  const int32_t node = new_node(q);
  const int32_t* h = m_.tet(where.tet);
  if (!split_at({where.tet}, {h[0], h[1], h[2], h[3]}, node)) {
    unplaced.push_back(node);
    return false;
  }
  ++stats.steiner_points;
  return true;
}

int32_t Recoverer::new_node(const double q[3]) {
  if (unplaced.empty()) return m_.add_nodes(q, 1);
  const int32_t node = unplaced.back();
  unplaced.pop_back();
  std::copy(q, q + 3, m_.node(node));
  memo_.forget_all();  // the refused split's tests saw this node elsewhere
  return node;
}

bool Recoverer::coplanar_crossing(const Target& t, int32_t& tet, int32_t& x, int32_t& y) {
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

bool Recoverer::split_at(const std::vector<int32_t>& old, const std::vector<int32_t>& replaced,
                         int32_t node) {
  std::vector<int32_t> nodes;
  for (int32_t s : old) {
    const int32_t* n = m_.tet(s);
    for (int32_t r : replaced) {
      if (local_index(n, r) < 0) continue;
      const size_t at = nodes.size();
      nodes.insert(nodes.end(), n, n + 4);
      for (int i = 0; i < 4; ++i)
        if (nodes[at + i] == r) nodes[at + i] = node;
      if (!positive(nodes[at], nodes[at + 1], nodes[at + 2], nodes[at + 3])) return false;
    }
  }
  m_.replace_tets(old.data(), static_cast<int>(old.size()), nodes.data(),
                  static_cast<int>(nodes.size() / 4), m_.region(old[0]), kInteriorFace, slots_);
  return true;
}

bool Recoverer::split_edge_at(int32_t tet, int32_t x, int32_t y, int32_t node) {
  m_.edge_ring(tet, x, y, ring_, true);
  if (!ring_.closed) return false;
  const std::vector<int32_t> old = ring_.tets;
  return split_at(old, {x, y}, node);
}

bool Recoverer::split_face_at(int32_t tet, int face, int32_t node) {
  const int32_t nb = m_.neighbor(tet, face);
  if (nb < 0) return false;
  const int32_t* n = m_.tet(tet);
  return split_at(
      {tet, nb >> 2},
      {n[kLocalFaceNodes[face][0]], n[kLocalFaceNodes[face][1]], n[kLocalFaceNodes[face][2]]},
      node);
}

bool Recoverer::insert_checked(int32_t node, int32_t hint) {
  const PointLocation loc = locator_.locate(m_, p(node), hint);
  switch (loc.where) {
    case Location::kInside: {
      const int32_t* n = m_.tet(loc.tet);
      return split_at({loc.tet}, {n[0], n[1], n[2], n[3]}, node);
    }
    case Location::kOnFace:
      return split_face_at(loc.tet, loc.face, node);
    case Location::kOnEdge:
      return split_edge_at(loc.tet, loc.edge_a, loc.edge_b, node);
    default:
      return false;
  }
}

bool Recoverer::exists(const Target& t) {
  return t.face() ? has_face(t.a, t.b, t.c) : has_edge(t.a, t.b);
}

bool Recoverer::positive(int32_t a, int32_t b, int32_t c, int32_t d) const {
  return orient(a, b, c, d) > 0 && orientation(p(a), p(b), p(c), p(d)) > 0;
}

bool Recoverer::segment_crosses_triangle(int32_t a, int32_t b, int32_t u, int32_t v,
                                         int32_t w) const {
  const int o1 = orient(u, v, w, a), o2 = orient(u, v, w, b);
  if (o1 == 0 || o2 == 0 || o1 == o2) return false;
  const int s1 = orient(a, b, u, v), s2 = orient(a, b, v, w), s3 = orient(a, b, w, u);
  return s1 != 0 && s1 == s2 && s2 == s3;
}

bool Recoverer::segments_cross(int32_t a, int32_t b, int32_t u, int32_t v) const {
  if (a == u || a == v || b == u || b == v) return false;
  if (orient(a, b, u, v) != 0) return false;
  return coplanar_segments_cross(a, b, u, v);
}

bool Recoverer::coplanar_segments_cross(int32_t a, int32_t b, int32_t u, int32_t v) const {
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

int Recoverer::face_cost(const Target& t, int32_t x, int32_t y, int32_t z) const {
  if (t.face()) return 0;
  return segment_crosses_triangle(t.a, t.b, x, y, z) ? 1 : 0;
}

int Recoverer::edge_cost(const Target& t, int32_t x, int32_t y) const {
  if (t.face()) return segment_crosses_triangle(x, y, t.a, t.b, t.c) ? 1 : 0;
  return segments_cross(t.a, t.b, x, y) ? 1 : 0;
}

Recoverer::EdgeEntry& Recoverer::edge_entry(int32_t x, int32_t y) {
  const uint64_t key = edge_key(x, y);
  if (2 * (edge_table_used_ + 1) > edge_table_.size()) {
    // Doubles the table, keeping this epoch's entries.
    std::vector<EdgeEntry> old(std::max<size_t>(1024, 2 * edge_table_.size()),
                               EdgeEntry{0, 0, kUnknownSign});
    old.swap(edge_table_);
    edge_table_used_ = 0;
    for (const EdgeEntry& e : old)
      if (e.epoch == cache_epoch_) {
        const int32_t lo = static_cast<int32_t>(e.key >> 32);
        const int32_t hi = static_cast<int32_t>(e.key & 0xffffffffu);
        edge_entry(lo, hi) = e;
      }
  }
  const size_t mask = edge_table_.size() - 1;
  size_t h = static_cast<size_t>((key * 0x9E3779B97F4A7C15ull) >> 20) & mask;
  while (edge_table_[h].epoch == cache_epoch_ && edge_table_[h].key != key) h = (h + 1) & mask;
  EdgeEntry& e = edge_table_[h];
  if (e.epoch != cache_epoch_) {
    e = EdgeEntry{key, cache_epoch_, kUnknownSign};
    ++edge_table_used_;
  }
  return e;
}

int Recoverer::target_edge_orient(const Target& t, int32_t x, int32_t y) {
  EdgeEntry& e = edge_entry(x, y);
  if (e.orient == kUnknownSign) {
    const int32_t lo = std::min(x, y), hi = std::max(x, y);
    // A shared node makes the four points coplanar: exactly 0, no test needed.
    e.orient = lo == t.a || lo == t.b || hi == t.a || hi == t.b
                   ? 0
                   : static_cast<int8_t>(orient(t.a, t.b, lo, hi));
  }
  return x < y ? e.orient : -e.orient;
}

int Recoverer::target_plane_side(const Target& t, int32_t x) {
  if (side_epoch_[x] != cache_epoch_) {
    side_epoch_[x] = cache_epoch_;
    side_[x] = static_cast<int8_t>(orient(t.a, t.b, t.c, x));
  }
  return side_[x];
}

// segment_crosses_triangle(t.a, t.b, u, v, w), with the triangle edges' tests cached (and
// every test after the first that decides the answer skipped).
int Recoverer::cached_face_cost(const Target& t, int32_t u, int32_t v, int32_t w) {
  if (t.face()) return 0;
  const int o1 = orient(u, v, w, t.a);
  if (o1 == 0) return 0;
  const int o2 = orient(u, v, w, t.b);
  if (o2 == 0 || o1 == o2) return 0;
  const int s1 = target_edge_orient(t, u, v);
  if (s1 == 0 || target_edge_orient(t, v, w) != s1) return 0;
  return target_edge_orient(t, w, u) == s1 ? 1 : 0;
}

// edge_cost without a table: an edge is in several visited tets, but its test is about as
// cheap as a probe (the sides are cached by node), and only crossed edges are remembered.
int Recoverer::cached_edge_cost(const Target& t, int32_t x, int32_t y) {
  if (t.face()) {
    // segment_crosses_triangle(x, y, t.a, t.b, t.c) with the nodes' sides cached.
    const int o1 = target_plane_side(t, x);
    if (o1 == 0) return 0;
    const int o2 = target_plane_side(t, y);
    if (o2 == 0 || o1 == o2) return 0;
    const int s1 = orient(x, y, t.a, t.b);
    return s1 != 0 && orient(x, y, t.b, t.c) == s1 && orient(x, y, t.c, t.a) == s1;
  }
  return segments_cross(t.a, t.b, x, y) ? 1 : 0;
}

void Recoverer::collect(const Target& t) {
  crossings_.clear();
  hit_.clear();
  const size_t slots = static_cast<size_t>(m_.tet_slot_count());
  if (visited_.size() < slots) visited_.resize(slots, 0);
  if (face_cost_of_.size() < 4 * slots) face_cost_of_.resize(4 * slots, 0);
  if (side_epoch_.size() < static_cast<size_t>(m_.node_count())) {
    side_epoch_.resize(m_.node_count(), 0);
    side_.resize(m_.node_count(), 0);
  }
  ++cache_epoch_;
  edge_table_used_ = 0;
  star_of(t.a, queue_);
  for (int32_t s : queue_) visited_[s] = 1;
  std::vector<uint64_t> seen_edges;  // crossed edges (few)
  std::vector<FaceKey> seen_faces;   // crossed faces, without the cache
  const bool cached = options_.cache_crossing_tests;
  for (size_t q = 0; q < queue_.size(); ++q) {
    const int32_t s = queue_[q];
    const int32_t* n = m_.tet(s);
    bool hit = false;
    for (int f = 0; f < 4 && !t.face(); ++f) {
      // A face whose other tet was processed was evaluated (and, if crossed, listed) there.
      const int32_t nb = m_.neighbor(s, f);
      int cost;
      if (!cached) {
        const int32_t x = n[kLocalFaceNodes[f][0]], y = n[kLocalFaceNodes[f][1]],
                      z = n[kLocalFaceNodes[f][2]];
        cost = face_cost(t, x, y, z);
        const FaceKey k = sorted_face(x, y, z);
        if (cost != 0 && std::find(seen_faces.begin(), seen_faces.end(), k) == seen_faces.end()) {
          seen_faces.push_back(k);
          crossings_.push_back({s, f, -1, -1});
        }
      } else if (nb >= 0 && visited_[nb >> 2] == 2) {
        cost = face_cost_of_[nb];
      } else {
        cost = cached_face_cost(t, n[kLocalFaceNodes[f][0]], n[kLocalFaceNodes[f][1]],
                                n[kLocalFaceNodes[f][2]]);
        if (cost != 0) crossings_.push_back({s, f, -1, -1});
      }
      face_cost_of_[4 * static_cast<size_t>(s) + f] = static_cast<int8_t>(cost);
      hit = hit || cost != 0;
    }
    for (const auto& e : kLocalEdgeNodes) {
      const int32_t x = n[e[0]], y = n[e[1]];
      if ((cached ? cached_edge_cost(t, x, y) : edge_cost(t, x, y)) == 0) continue;
      hit = true;
      const uint64_t k = edge_key(x, y);
      if (std::find(seen_edges.begin(), seen_edges.end(), k) != seen_edges.end()) continue;
      seen_edges.push_back(k);
      crossings_.push_back({s, -1, x, y});
    }
    visited_[s] = 2;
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

void Recoverer::face_flip_move(const Target& t, int32_t tet, int face, std::vector<Move>& moves) {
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

bool Recoverer::removable_ring(int32_t tet, int32_t u, int32_t v) {
  if (required.count(edge_key(u, v))) return false;
  m_.edge_ring(tet, u, v, ring_, true, options_.max_ring);
  const int n = static_cast<int>(ring_.ring.size());
  return ring_.closed && n >= 3 && n <= options_.max_ring;
}

void Recoverer::edge_removal_move(const Target& t, int32_t tet, int32_t u, int32_t v,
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
  // A diagonal's cost is asked for by every split that uses it: memoized, computed on first
  // use (so only the diagonals the DP reaches are tested, as before).
  dp_diagonal_.assign(static_cast<size_t>(n) * n, -1);
  auto diagonal = [&](int i, int j) {
    if (j - i < 2 || (i == 0 && j == n - 1)) return 0;
    int& memo = dp_diagonal_[static_cast<size_t>(i) * n + j];
    if (memo < 0)
      memo = edge_cost(t, r[i], r[j]) + face_cost(t, A, r[i], r[j]) + face_cost(t, B, r[i], r[j]);
    return memo;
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

void Recoverer::gather_moves(const Target& t, bool around, std::vector<Move>& moves) {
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

bool Recoverer::old_tets_of(const Move& m, std::vector<int32_t>& old) {
  old.clear();
  star_of(m.x, star_);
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

std::vector<FaceKey> Recoverer::hull_faces(const std::vector<int32_t>& nodes) {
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

bool Recoverer::same_hull(const std::vector<int32_t>& old,
                          const std::vector<int32_t>& new_nodes) const {
  std::vector<int32_t> old_nodes;
  for (int32_t s : old) old_nodes.insert(old_nodes.end(), m_.tet(s), m_.tet(s) + 4);
  return hull_faces(old_nodes) == hull_faces(new_nodes);
}

bool Recoverer::apply(const Move& m, std::vector<int32_t>& undo_nodes) {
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

void Recoverer::undo(const Move& m, const std::vector<int32_t>& undo_nodes) {
  std::vector<int32_t> made;
  for (size_t i = 0; i < m.new_nodes.size(); i += 4) {
    star_of(m.new_nodes[i], star_);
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

const Recoverer::Move* Recoverer::best_of(const std::vector<Move>& moves) {
  const Move* best = nullptr;
  for (const Move& m : moves)
    if (!best || m.delta < best->delta) best = &m;
  return best;
}

bool Recoverer::flip_best(const Target& t, int depth, int raised) {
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
    // A move of the wider neighbourhood that lowers the count in sum is a step already.
    if (raised + first.delta < 0) return true;
    collect(t);
    if (flip_best(t, depth - 1, raised + first.delta)) return true;
    undo(first, undo_nodes);
  }
  return false;
}

}  // namespace tetmesh::generation::recovery
