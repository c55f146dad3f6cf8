// TetMesh snapshots: the state without the face adjacency, which restore rebuilds.
#include <numeric>
#include <utility>

#include "mesh/tet_mesh.hpp"

namespace tetmesh {

TetMeshSnapshot TetMesh::snapshot() const {
  TetMeshSnapshot s;
  s.xyz = xyz_;
  s.tet_nodes = tet_nodes_;
  bool one_region = true, identity = true;
  for (int32_t t = 0; t < tet_slot_count(); ++t) {
    if (!tet_alive(t)) continue;
    one_region = one_region && tet_region_[t] == tet_region_[0];
    identity = identity && tet_origin_[t] == t;
  }
  s.tet_region =
      one_region && !tet_region_.empty() ? std::vector<int32_t>{tet_region_[0]} : tet_region_;
  if (!identity) s.tet_origin = tet_origin_;
  s.free_slots = free_slots_;
  s.node_tet = node_tet_;
  s.node_fixed = node_fixed_;
  s.node_on_boundary = node_on_boundary_;
  s.node_nonmanifold = node_nonmanifold_;
  for (int32_t t = 0; t < tet_slot_count(); ++t) {
    if (!tet_alive(t)) continue;
    for (int f = 0; f < 4; ++f)
      if (face_tags_[4 * t + f] != kInteriorFace) {
        s.boundary_codes.push_back(4 * t + f);
        s.boundary_tags.push_back(face_tags_[4 * t + f]);
      }
  }
  s.reoriented = reoriented_;
  return s;
}

void TetMesh::restore(TetMeshSnapshot&& s) {
  require_no_undo_log("restore");
  // The arrays change hands by swaps (no copy, no throw), so on an exception they go back.
  TetMesh m;
  auto exchange = [&] {
    std::swap(m.xyz_, s.xyz);
    std::swap(m.tet_nodes_, s.tet_nodes);
    std::swap(m.tet_region_, s.tet_region);
    std::swap(m.tet_origin_, s.tet_origin);
    std::swap(m.free_slots_, s.free_slots);
    std::swap(m.node_tet_, s.node_tet);
    std::swap(m.node_fixed_, s.node_fixed);
    std::swap(m.node_on_boundary_, s.node_on_boundary);
    std::swap(m.node_nonmanifold_, s.node_nonmanifold);
  };
  exchange();
  const size_t slots = m.tet_nodes_.size() / 4;
  const bool one_region = m.tet_region_.size() == 1;
  const bool identity = m.tet_origin_.empty();
  try {
    if (one_region) m.tet_region_.resize(slots, m.tet_region_[0]);  // sets tet_slot_count()
    if (identity) {
      m.tet_origin_.resize(slots);
      std::iota(m.tet_origin_.begin(), m.tet_origin_.end(), 0);
    }
    // The snapshot came from a valid mesh: every face is in at most two tets, so the
    // adjacency is the one it had.
    m.rebuild_adjacency(0);
    m.face_tags_.assign(4 * slots, kInteriorFace);
  } catch (...) {
    if (one_region) m.tet_region_.resize(1);
    if (identity) m.tet_origin_.clear();
    exchange();
    throw;
  }
  for (size_t i = 0; i < s.boundary_codes.size(); ++i)
    m.face_tags_[s.boundary_codes[i]] = s.boundary_tags[i];
  m.reoriented_ = s.reoriented;
  s.boundary_codes.clear();
  s.boundary_tags.clear();
  *this = std::move(m);
}

}  // namespace tetmesh
