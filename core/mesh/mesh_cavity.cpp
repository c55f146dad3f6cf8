// TetMesh cavity replacement: the one primitive every flip uses, and slot allocation.
#include <algorithm>
#include <string>
#include <vector>

#include "common/status.hpp"
#include "mesh/mesh_faces.hpp"
#include "mesh/tet_mesh.hpp"

namespace tetmesh {

void TetMesh::reserve_tet_slots(int64_t slots) {
  if (slots <= static_cast<int64_t>(tet_region_.capacity())) return;
  const size_t n = static_cast<size_t>(std::min<int64_t>(slots, INT32_MAX));
  tet_nodes_.reserve(4 * n);
  tet_neighbors_.reserve(4 * n);
  face_tags_.reserve(4 * n);
  tet_region_.reserve(n);
  tet_origin_.reserve(n);
}

int32_t TetMesh::allocate_slot() {
  if (!free_slots_.empty()) {
    const int32_t t = free_slots_.back();
    // Logging: an entry from under the free list's low mark is one rollback puts back.
    if (undo_.log != nullptr && free_slots_.size() == undo_.log->free_low_) {
      undo_.log->popped_free_.push_back(t);
      --undo_.log->free_low_;
    }
    free_slots_.pop_back();
    save_slot_if_wanted(t);  // a dead slot's stale contents are part of the state too
    return t;
  }
  const int32_t t = tet_slot_count();
  if (tet_region_.size() == tet_region_.capacity()) {
    // Grow by an eighth, not the default doubling: flips add few tets net, and doubling four
    // arrays of a 1M-tet mesh was the peak of a whole optimize run.
    const size_t slots = tet_region_.size() + tet_region_.size() / 8 + 64;
    tet_nodes_.reserve(4 * slots);
    tet_neighbors_.reserve(4 * slots);
    face_tags_.reserve(4 * slots);
    tet_region_.reserve(slots);
    tet_origin_.reserve(slots);
  }
  tet_nodes_.insert(tet_nodes_.end(), 4, -1);
  tet_neighbors_.insert(tet_neighbors_.end(), 4, kNoNeighbor);
  face_tags_.insert(face_tags_.end(), 4, kInteriorFace);
  tet_region_.push_back(0);
  tet_origin_.push_back(-1);
  return t;
}

void TetMesh::replace_tets(const int32_t* old_tets, int old_count, const int32_t* new_tet_nodes,
                           int new_count, int32_t region, int32_t unmatched_face_tag,
                           std::vector<int32_t>& new_slots) {
  replace_cavity(old_tets, old_count, new_tet_nodes, new_count, region, nullptr, unmatched_face_tag,
                 new_slots);
}

void TetMesh::set_face_tag(int32_t code, int32_t tag) {
  save_slot_if_wanted(code >> 2);
  face_tags_[code] = tag;
  const int32_t twin = tet_neighbors_[code];
  if (twin >= 0) {
    save_slot_if_wanted(twin >> 2);
    face_tags_[twin] = tag;
  }
  if (tag == kInteriorFace) return;
  const int32_t* n = tet(code >> 2);
  for (int i = 0; i < 3; ++i) {
    const int32_t v = n[kLocalFaceNodes[code & 3][i]];
    save_node_if_wanted(v);
    node_on_boundary_[v] = 1;
  }
}

void TetMesh::replace_tets(const int32_t* old_tets, int old_count, const int32_t* new_tet_nodes,
                           int new_count, const int32_t* regions, int32_t unmatched_face_tag,
                           std::vector<int32_t>& new_slots) {
  replace_cavity(old_tets, old_count, new_tet_nodes, new_count, 0, regions, unmatched_face_tag,
                 new_slots);
}

namespace {

bool same_key(const FaceKey& a, const FaceKey& b) {
  return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

}  // namespace

void TetMesh::replace_cavity(const int32_t* old_tets, int old_count, const int32_t* new_tet_nodes,
                             int new_count, int32_t region, const int32_t* regions,
                             int32_t unmatched_face_tag, std::vector<int32_t>& new_slots) {
  struct External {
    FaceKey key;
    int32_t neighbor, tag;
  };
  // Matching by a small open-addressing table of face keys. Per key: a chain of unused
  // external faces in index order, and at most one new face still waiting for its twin.
  // New faces taken in index order then get what greedy matching in index order gives (new
  // face j takes the first unused external with its key, the rest pair up in order), in
  // linear time.
  struct Slot {
    FaceKey key;
    int32_t next_external;  // first unused external with this key, or -1
    int32_t pending;        // a new face waiting for its twin, or -1
    uint32_t stamp;         // live in this call when equal to the call's stamp
  };
  // Scratch reused across calls: flips and insertions call this millions of times. One
  // thread_local object, since each thread_local of a shared library costs a TLS lookup a call.
  struct Scratch {
    std::vector<External> external;
    std::vector<Slot> table;
    uint32_t call_stamp = 0;
    std::vector<int32_t> link, ext_used, ext_next, old_nodes, old_sorted;
  };
  thread_local Scratch scratch;
  std::vector<External>& external = scratch.external;
  std::vector<Slot>& table = scratch.table;
  uint32_t& call_stamp = scratch.call_stamp;
  std::vector<int32_t>&link = scratch.link, &ext_used = scratch.ext_used,
  &ext_next = scratch.ext_next, &old_nodes = scratch.old_nodes, &old_sorted = scratch.old_sorted;
  external.clear();
  // Most cavities are a few tets (a flip's 2-7, an insertion's ~20): a scan of them beats
  // sorting; only large ones are sorted for a binary search.
  constexpr int kScanOldBelow = 24;
  if (old_count >= kScanOldBelow) {
    old_sorted.assign(old_tets, old_tets + old_count);
    std::sort(old_sorted.begin(), old_sorted.end());
  }
  auto in_old = [&](int32_t u) {
    if (old_count < kScanOldBelow)
      return std::find(old_tets, old_tets + old_count, u) != old_tets + old_count;
    return std::binary_search(old_sorted.begin(), old_sorted.end(), u);
  };
  for (int i = 0; i < old_count; ++i) {
    const int32_t t = old_tets[i];
    for (int f = 0; f < 4; ++f) {
      const int32_t nb = tet_neighbors_[4 * t + f];
      if (nb >= 0 && in_old(nb >> 2)) continue;
      external.push_back({face_key(tet(t), f), nb, face_tags_[4 * t + f]});
    }
  }
  // Plan all links before touching the mesh, so an inconsistent request changes nothing.
  const int new_faces = 4 * new_count;
  link.assign(new_faces, -1);  // >= 0: external index; <= -2: -(2 + new face)
  ext_used.assign(external.size(), 0);
  size_t capacity = 64;
  while (capacity < 2 * (external.size() + static_cast<size_t>(new_faces))) capacity *= 2;
  // Stamps instead of clearing the table every call; cleared on growth and on wrap-around.
  // A table grown for one huge cavity is given back at the next ordinary call.
  constexpr size_t kKeptSlots = size_t(1) << 14;
  if (table.size() > kKeptSlots && capacity <= kKeptSlots) std::vector<Slot>().swap(table);
  if (table.size() < capacity || ++call_stamp == 0) {
    table.assign(std::max(capacity, table.size()), Slot{{0, 0, 0}, -1, -1, 0});
    call_stamp = 1;
  }
  capacity = table.size();
  const size_t mask = capacity - 1;
  auto find_slot = [&](const FaceKey& k) -> Slot& {
    size_t h = (static_cast<uint32_t>(k[0]) * 73856093u ^ static_cast<uint32_t>(k[1]) * 19349663u ^
                static_cast<uint32_t>(k[2]) * 83492791u) &
               mask;
    while (table[h].stamp == call_stamp && !same_key(table[h].key, k)) h = (h + 1) & mask;
    if (table[h].stamp != call_stamp) table[h] = Slot{k, -1, -1, call_stamp};
    return table[h];
  };
  ext_next.assign(external.size(), -1);
  for (size_t e = external.size(); e-- > 0;) {
    Slot& s = find_slot(external[e].key);
    ext_next[e] = s.next_external;
    s.next_external = static_cast<int32_t>(e);
  }
  for (int j = 0; j < new_faces; ++j) {
    Slot& s = find_slot(face_key(new_tet_nodes + 4 * (j / 4), j % 4));
    if (s.next_external >= 0) {
      const int32_t e = s.next_external;
      link[j] = e;
      ext_used[e] = 1;
      s.next_external = ext_next[e];
    } else if (s.pending >= 0) {
      link[j] = -(2 + s.pending);
      link[s.pending] = -(2 + j);
      s.pending = -1;
    } else {
      s.pending = j;
    }
  }
  if (unmatched_face_tag == kInteriorFace)
    for (int j = 0; j < new_faces; ++j)
      if (link[j] == -1)
        fail(Status::kInternal, "replace_tets: new face " +
                                    face_string(face_key(new_tet_nodes + 4 * (j / 4), j % 4)) +
                                    " matches no face of the cavity");
  for (size_t e = 0; e < external.size(); ++e)
    if (!ext_used[e] && (external[e].neighbor >= 0 || unmatched_face_tag == kInteriorFace))
      fail(Status::kInternal, "replace_tets: cavity face " + face_string(external[e].key) +
                                  " is not covered by the new tets");

  old_nodes.resize(4 * static_cast<size_t>(old_count));
  for (int i = 0; i < old_count; ++i) {
    const int32_t t = old_tets[i];
    save_slot_if_wanted(t);
    std::copy(&tet_nodes_[4 * t], &tet_nodes_[4 * t] + 4, &old_nodes[4 * i]);
    tet_nodes_[4 * t] = -1;
    free_slots_.push_back(t);
  }
  new_slots.resize(new_count);
  for (int i = 0; i < new_count; ++i) {
    const int32_t t = allocate_slot();
    new_slots[i] = t;
    std::copy(new_tet_nodes + 4 * i, new_tet_nodes + 4 * i + 4, &tet_nodes_[4 * t]);
    tet_region_[t] = regions ? regions[i] : region;
    tet_origin_[t] = -1;
    for (int k = 0; k < 4; ++k) {
      save_node_if_wanted(new_tet_nodes[4 * i + k]);
      node_tet_[new_tet_nodes[4 * i + k]] = t;
    }
  }
  // A node of the cavity that no new tet holds (an edge collapse removed it) is isolated now.
  for (int i = 0; i < old_count; ++i)
    for (int k = 0; k < 4; ++k) {
      const int32_t v = old_nodes[4 * i + k];
      const int32_t t = node_tet_[v];
      if (t >= 0 && (!tet_alive(t) || local_index(tet(t), v) < 0)) {
        save_node_if_wanted(v);
        node_tet_[v] = -1;
      }
    }
  for (int j = 0; j < new_faces; ++j) {
    const int32_t code = 4 * new_slots[j / 4] + j % 4;
    if (link[j] >= 0) {
      const External& e = external[link[j]];
      tet_neighbors_[code] = e.neighbor;
      face_tags_[code] = e.tag;
      if (e.neighbor >= 0) {
        save_slot_if_wanted(e.neighbor >> 2);
        tet_neighbors_[e.neighbor] = code;
      }
    } else if (link[j] <= -2) {
      const int k = -(link[j] + 2);
      tet_neighbors_[code] = 4 * new_slots[k / 4] + k % 4;
      face_tags_[code] = kInteriorFace;
    } else {
      tet_neighbors_[code] = kNoNeighbor;
      face_tags_[code] = unmatched_face_tag;
    }
  }
}

}  // namespace tetmesh
