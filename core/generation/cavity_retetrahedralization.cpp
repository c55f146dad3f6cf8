// Boundary recovery by cavity re-tetrahedralization (recovery_flips.hpp): the tets a missing
// edge or triangle crosses are removed and their union is re-coned from a node of the target.
//
// Why: on near-cospherical surfaces (S07's sphere, S01's cylinders with cospherical end
// circles) a missing edge passes beside a fan of slivers, and every single flip of the fan
// raises the crossing count, so the greedy flips and the short depth search stop. A cone from
// a node that sees every face of the cavity is a valid filling of it (all its tets strictly
// positive, and the boundary of a union of tets is closed, so each point is covered once),
// and it holds every edge from the apex to the cavity's boundary: the target's other nodes
// are there. Where the apex does not see a face, the tet behind it joins the cavity (TetGen's
// cavity expansion, here without Steiner points).
#include <algorithm>
#include <unordered_set>

#include "generation/recovery_flips.hpp"

namespace tetmesh::generation::recovery {

bool Recoverer::recover_by_cavity(const Target& t) {
  if (exists(t)) return true;
  collect(t);
  if (hit_.empty()) return false;
  const std::vector<int32_t> crossed = hit_;
  const int32_t apexes[3] = {t.a, t.b, t.c};
  for (int i = 0; i < (t.face() ? 3 : 2); ++i) {
    cavity_ = crossed;
    if (cone_cavity(t, apexes[i])) return true;
  }
  return false;
}

bool Recoverer::cone_cavity(const Target& t, int32_t apex) {
  if (in_cavity_.size() < static_cast<size_t>(m_.tet_slot_count()))
    in_cavity_.resize(m_.tet_slot_count(), 0);
  for (int32_t s : cavity_) in_cavity_[s] = 1;
  const auto clear_marks = [&] {
    for (int32_t s : cavity_) in_cavity_[s] = 0;
  };
  std::vector<int32_t> cone, grow;
  for (;;) {
    cone.clear();
    grow.clear();
    for (int32_t s : cavity_) {
      const int32_t* n = m_.tet(s);
      if (m_.region(s) != m_.region(cavity_[0])) {
        clear_marks();
        return false;
      }
      for (int f = 0; f < 4; ++f) {
        const int32_t nb = m_.neighbor(s, f);
        const bool locked = m_.face_is_boundary(s, f) || recovered.count(face_key(n, f)) > 0;
        if (nb >= 0 && in_cavity_[nb >> 2]) {
          if (locked) {  // a recovered face inside the cavity would be lost
            clear_marks();
            return false;
          }
          continue;
        }
        const int at = local_index(n, apex);
        if (at >= 0 && at != f) continue;  // a face holding the apex gets no tet
        const int32_t tet[4] = {f == 0 ? apex : n[0], f == 1 ? apex : n[1], f == 2 ? apex : n[2],
                                f == 3 ? apex : n[3]};
        if (positive(tet[0], tet[1], tet[2], tet[3])) {
          cone.insert(cone.end(), tet, tet + 4);
          continue;
        }
        if (nb < 0 || locked) {
          clear_marks();
          return false;
        }
        grow.push_back(nb >> 2);
      }
    }
    if (grow.empty()) break;
    for (int32_t s : grow)
      if (!in_cavity_[s]) {
        in_cavity_[s] = 1;
        cavity_.push_back(s);
      }
    if (static_cast<int>(cavity_.size()) > options_.max_cavity_tets) {
      clear_marks();
      return false;
    }
  }
  clear_marks();
  // The cone keeps the cavity's boundary; a required edge inside the cavity must come back,
  // and the target must be there.
  std::unordered_set<uint64_t> made;
  for (size_t i = 0; i < cone.size(); i += 4)
    for (const auto& e : kLocalEdgeNodes) made.insert(edge_key(cone[i + e[0]], cone[i + e[1]]));
  for (int32_t s : cavity_) {
    const int32_t* n = m_.tet(s);
    for (const auto& e : kLocalEdgeNodes) {
      const uint64_t k = edge_key(n[e[0]], n[e[1]]);
      if (required.count(k) && !made.count(k)) return false;
    }
  }
  bool target = false;
  for (size_t i = 0; i < cone.size() && !target; i += 4) {
    const int32_t* n = &cone[i];
    target = local_index(n, t.a) >= 0 && local_index(n, t.b) >= 0 &&
             (!t.face() || local_index(n, t.c) >= 0);
  }
  if (!target) return false;
  m_.replace_tets(cavity_.data(), static_cast<int>(cavity_.size()), cone.data(),
                  static_cast<int>(cone.size() / 4), m_.region(cavity_[0]), kInteriorFace, slots_);
  ++stats.cavity_retetrahedralizations;
  return true;
}

void Recoverer::collect_face_cavity(const Target& t) {
  cavity_.clear();
  if (visited_.size() < static_cast<size_t>(m_.tet_slot_count()))
    visited_.resize(m_.tet_slot_count(), 0);
  const int32_t tri[3] = {t.a, t.b, t.c};
  // The tet's interior meets the open triangle: a tet edge pierces it, a triangle edge
  // pierces a tet face, or a triangle edge crosses a tet edge in their common plane.
  const auto crossed = [&](const int32_t* n) {
    for (const auto& e : kLocalEdgeNodes) {
      if (segment_crosses_triangle(n[e[0]], n[e[1]], t.a, t.b, t.c)) return true;
      for (int k = 0; k < 3; ++k)
        if (segments_cross(tri[k], tri[(k + 1) % 3], n[e[0]], n[e[1]])) return true;
    }
    for (int f = 0; f < 4; ++f)
      for (int k = 0; k < 3; ++k)
        if (segment_crosses_triangle(tri[k], tri[(k + 1) % 3], n[kLocalFaceNodes[f][0]],
                                     n[kLocalFaceNodes[f][1]], n[kLocalFaceNodes[f][2]]))
          return true;
    return false;
  };
  star_of(t.a, queue_);
  for (int32_t s : queue_) visited_[s] = 1;
  for (size_t q = 0; q < queue_.size(); ++q) {
    const int32_t s = queue_[q];
    if (!crossed(m_.tet(s))) continue;
    cavity_.push_back(s);
    if (static_cast<int>(cavity_.size()) > options_.max_cavity_tets) break;
    for (int f = 0; f < 4; ++f) {
      const int32_t nb = m_.neighbor(s, f);
      if (nb < 0 || visited_[nb >> 2]) continue;
      visited_[nb >> 2] = 1;
      queue_.push_back(nb >> 2);
    }
  }
  for (int32_t s : queue_) visited_[s] = 0;
}

bool Recoverer::cone_half(const Target& t, int side, const std::vector<int32_t>& faces,
                          std::vector<int32_t>& cone) {
  // The half's boundary and the triangle, facing out of the half, must be a closed surface:
  // every directed edge once, and its reverse once.
  const int32_t out[3] = {t.a, side > 0 ? t.c : t.b, side > 0 ? t.b : t.c};
  std::vector<uint64_t> directed;
  const auto add_face = [&](int32_t x, int32_t y, int32_t z) {
    for (const auto& [u, v] : {std::pair{x, y}, std::pair{y, z}, std::pair{z, x}})
      directed.push_back(static_cast<uint64_t>(static_cast<uint32_t>(u)) << 32 |
                         static_cast<uint32_t>(v));
  };
  add_face(out[0], out[1], out[2]);
  std::vector<int32_t> apexes;
  for (int32_t code : faces) {
    const int32_t* n = m_.tet(code >> 2);
    const int* l = kLocalFaceNodes[code & 3];
    add_face(n[l[0]], n[l[1]], n[l[2]]);
    for (int i = 0; i < 3; ++i)
      if (orient(t.a, t.b, t.c, n[l[i]]) == side) apexes.push_back(n[l[i]]);
  }
  std::sort(directed.begin(), directed.end());
  if (std::adjacent_find(directed.begin(), directed.end()) != directed.end()) return false;
  for (uint64_t e : directed)
    if (!std::binary_search(directed.begin(), directed.end(), e << 32 | e >> 32)) return false;
  std::sort(apexes.begin(), apexes.end());
  apexes.erase(std::unique(apexes.begin(), apexes.end()), apexes.end());
  const size_t start = cone.size();
  for (int32_t apex : apexes) {
    cone.resize(start);
    bool ok = side > 0 ? positive(t.a, t.b, t.c, apex) : positive(t.a, t.c, t.b, apex);
    if (ok) cone.insert(cone.end(), {t.a, side > 0 ? t.b : t.c, side > 0 ? t.c : t.b, apex});
    for (size_t i = 0; ok && i < faces.size(); ++i) {
      const int32_t* n = m_.tet(faces[i] >> 2);
      const int f = faces[i] & 3, at = local_index(n, apex);
      if (at >= 0 && at != f) continue;
      int32_t tet[4] = {n[0], n[1], n[2], n[3]};
      tet[f] = apex;
      ok = positive(tet[0], tet[1], tet[2], tet[3]);
      if (ok) cone.insert(cone.end(), tet, tet + 4);
    }
    if (ok) return true;
  }
  cone.resize(start);
  return false;
}

bool Recoverer::recover_face_by_half_cavities(const Target& t) {
  if (exists(t)) return true;
  collect_face_cavity(t);
  if (cavity_.empty() || static_cast<int>(cavity_.size()) > options_.max_cavity_tets) return false;
  if (in_cavity_.size() < static_cast<size_t>(m_.tet_slot_count()))
    in_cavity_.resize(m_.tet_slot_count(), 0);
  for (int32_t s : cavity_) in_cavity_[s] = 1;
  const auto give_up = [&] {
    for (int32_t s : cavity_) in_cavity_[s] = 0;
    return false;
  };
  std::vector<int32_t> up, down, grow;
  for (;;) {
    up.clear();
    down.clear();
    grow.clear();
    for (int32_t s : cavity_) {
      const int32_t* n = m_.tet(s);
      if (m_.region(s) != m_.region(cavity_[0])) return give_up();
      for (int f = 0; f < 4; ++f) {
        const int32_t nb = m_.neighbor(s, f);
        const bool locked = m_.face_is_boundary(s, f) || recovered.count(face_key(n, f)) > 0;
        if (nb >= 0 && in_cavity_[nb >> 2]) {
          if (locked) return give_up();
          continue;
        }
        bool above = false, below = false;
        for (int i = 0; i < 3; ++i) {
          const int o = orient(t.a, t.b, t.c, n[kLocalFaceNodes[f][i]]);
          above = above || o > 0;
          below = below || o < 0;
        }
        if (above && below) {  // the cavity's boundary crosses the plane: take the tet behind
          if (nb < 0 || locked) return give_up();
          grow.push_back(nb >> 2);
          continue;
        }
        // A face in the plane belongs to the side of its tet.
        const int side = above ? 1 : below ? -1 : orient(t.a, t.b, t.c, n[f]);
        if (side == 0) return give_up();
        (side > 0 ? up : down).push_back(4 * s + f);
      }
    }
    if (grow.empty()) break;
    for (int32_t s : grow)
      if (!in_cavity_[s]) {
        in_cavity_[s] = 1;
        cavity_.push_back(s);
      }
    if (static_cast<int>(cavity_.size()) > options_.max_cavity_tets) return give_up();
  }
  for (int32_t s : cavity_) in_cavity_[s] = 0;
  std::vector<int32_t> cone;
  if (!cone_half(t, 1, up, cone) || !cone_half(t, -1, down, cone)) return false;
  std::unordered_set<uint64_t> made;
  for (size_t i = 0; i < cone.size(); i += 4)
    for (const auto& e : kLocalEdgeNodes) made.insert(edge_key(cone[i + e[0]], cone[i + e[1]]));
  for (int32_t s : cavity_) {
    const int32_t* n = m_.tet(s);
    for (const auto& e : kLocalEdgeNodes) {
      const uint64_t k = edge_key(n[e[0]], n[e[1]]);
      if (required.count(k) && !made.count(k)) return false;
    }
  }
  m_.replace_tets(cavity_.data(), static_cast<int>(cavity_.size()), cone.data(),
                  static_cast<int>(cone.size() / 4), m_.region(cavity_[0]), kInteriorFace, slots_);
  ++stats.cavity_retetrahedralizations;
  return true;
}

}  // namespace tetmesh::generation::recovery
