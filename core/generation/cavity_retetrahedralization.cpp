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

}  // namespace tetmesh::generation::recovery
