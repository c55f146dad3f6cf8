// TetMesh undo log: the first state of each slot and node written while logging, and the
// rollback that writes them back.
#include <algorithm>
#include <cstring>
#include <string>

#include "common/status.hpp"
#include "mesh/tet_mesh.hpp"

namespace tetmesh {

void TetMesh::start_undo_log(TetMeshUndoLog& log) {
  if (undo_.log != nullptr) fail(Status::kInternal, "start_undo_log: the mesh is logging already");
  if (++log.stamp_ == 0) {  // wrapped: no slot may look saved
    std::fill(log.slot_stamp_.begin(), log.slot_stamp_.end(), 0);
    std::fill(log.node_stamp_.begin(), log.node_stamp_.end(), 0);
    log.stamp_ = 1;
  }
  log.slot_count_ = tet_slot_count();
  log.node_count_ = node_count();
  // The stamps grow with the mesh and are never cleared: the first start pays for them.
  if (log.slot_stamp_.size() < static_cast<size_t>(log.slot_count_))
    log.slot_stamp_.resize(log.slot_count_, 0);
  if (log.node_stamp_.size() < static_cast<size_t>(log.node_count_))
    log.node_stamp_.resize(log.node_count_, 0);
  log.slots_.clear();
  log.nodes_.clear();
  log.slot_records_.clear();
  log.node_records_.clear();
  log.free_low_ = free_slots_.size();
  log.popped_free_.clear();
  undo_.log = &log;
}

void TetMesh::save_slot(int32_t t) {
  TetMeshUndoLog& log = *undo_.log;
  log.slot_stamp_[t] = log.stamp_;
  log.slots_.push_back(t);
  TetMeshUndoLog::SlotRecord r;
  std::copy(&tet_nodes_[4 * t], &tet_nodes_[4 * t] + 4, r.nodes);
  std::copy(&tet_neighbors_[4 * t], &tet_neighbors_[4 * t] + 4, r.neighbors);
  std::copy(&face_tags_[4 * t], &face_tags_[4 * t] + 4, r.tags);
  r.region = tet_region_[t];
  r.origin = tet_origin_[t];
  log.slot_records_.push_back(r);
}

void TetMesh::save_node(int32_t v) {
  TetMeshUndoLog& log = *undo_.log;
  log.node_stamp_[v] = log.stamp_;
  log.nodes_.push_back(v);
  TetMeshUndoLog::NodeRecord r;
  std::copy(&xyz_[3 * v], &xyz_[3 * v] + 3, r.xyz);
  r.tet = node_tet_[v];
  r.fixed = node_fixed_[v];
  r.on_boundary = node_on_boundary_[v];
  r.nonmanifold = node_nonmanifold_[v];
  log.node_records_.push_back(r);
}

void TetMesh::rollback_undo_log() {
  if (undo_.log == nullptr) fail(Status::kInternal, "rollback_undo_log: the mesh is not logging");
  TetMeshUndoLog& log = *undo_.log;
  for (size_t i = 0; i < log.slots_.size(); ++i) {
    const int32_t t = log.slots_[i];
    const TetMeshUndoLog::SlotRecord& r = log.slot_records_[i];
    std::copy(r.nodes, r.nodes + 4, &tet_nodes_[4 * t]);
    std::copy(r.neighbors, r.neighbors + 4, &tet_neighbors_[4 * t]);
    std::copy(r.tags, r.tags + 4, &face_tags_[4 * t]);
    tet_region_[t] = r.region;
    tet_origin_[t] = r.origin;
  }
  const size_t slots = static_cast<size_t>(log.slot_count_);
  tet_nodes_.resize(4 * slots);
  tet_neighbors_.resize(4 * slots);
  face_tags_.resize(4 * slots);
  tet_region_.resize(slots);
  tet_origin_.resize(slots);
  for (size_t i = 0; i < log.nodes_.size(); ++i) {
    const int32_t v = log.nodes_[i];
    const TetMeshUndoLog::NodeRecord& r = log.node_records_[i];
    std::copy(r.xyz, r.xyz + 3, &xyz_[3 * v]);
    node_tet_[v] = r.tet;
    node_fixed_[v] = r.fixed;
    node_on_boundary_[v] = r.on_boundary;
    node_nonmanifold_[v] = r.nonmanifold;
  }
  const size_t nodes = static_cast<size_t>(log.node_count_);
  xyz_.resize(3 * nodes);
  node_tet_.resize(nodes);
  node_fixed_.resize(nodes);
  node_on_boundary_.resize(nodes);
  node_nonmanifold_.resize(nodes);
  free_slots_.resize(log.free_low_);
  free_slots_.insert(free_slots_.end(), log.popped_free_.rbegin(), log.popped_free_.rend());
  undo_.log = nullptr;
}

void TetMesh::stop_undo_log() {
  if (undo_.log == nullptr) fail(Status::kInternal, "stop_undo_log: the mesh is not logging");
  undo_.log = nullptr;
}

void TetMesh::require_no_undo_log(const char* operation) const {
  if (undo_.log != nullptr)
    fail(Status::kInternal, std::string(operation) + " while the mesh keeps an undo log");
}

bool TetMesh::same_arrays(const TetMesh& other) const {
  // Coordinates by their bytes: -0.0 and 0.0 differ, a NaN equals itself.
  const bool same_xyz = xyz_.size() == other.xyz_.size() &&
                        (xyz_.empty() || std::memcmp(xyz_.data(), other.xyz_.data(),
                                                     xyz_.size() * sizeof(double)) == 0);
  return same_xyz && tet_nodes_ == other.tet_nodes_ && tet_neighbors_ == other.tet_neighbors_ &&
         face_tags_ == other.face_tags_ && tet_region_ == other.tet_region_ &&
         tet_origin_ == other.tet_origin_ && free_slots_ == other.free_slots_ &&
         node_tet_ == other.node_tet_ && node_fixed_ == other.node_fixed_ &&
         node_on_boundary_ == other.node_on_boundary_ &&
         node_nonmanifold_ == other.node_nonmanifold_ && reoriented_ == other.reoriented_;
}

}  // namespace tetmesh
