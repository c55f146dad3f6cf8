// TetMesh reordering: compaction of dead slots, Morton (Z-curve) orders of tets and nodes.
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "common/morton.hpp"
#include "mesh/tet_mesh.hpp"

namespace tetmesh {

void TetMesh::reset_tet_origins() {
  require_no_undo_log("reset_tet_origins");
  for (int32_t t = 0; t < tet_slot_count(); ++t) tet_origin_[t] = t;
}

void TetMesh::compact_by_origin() {
  require_no_undo_log("compact_by_origin");
  // Origins are distinct slot numbers of the earlier mesh, so a table indexed by origin sorts
  // them in linear time and 4 bytes a tet (a sort of (origin, slot) pairs took 16). Should two
  // tets carry the same origin, they keep their slot order.
  int32_t max_origin = -1;
  for (int32_t t = 0; t < tet_slot_count(); ++t)
    if (tet_alive(t)) max_origin = std::max(max_origin, tet_origin_[t]);
  std::vector<int32_t> order;
  order.reserve(live_tet_count());
  {
    std::vector<int32_t> slot_of(static_cast<size_t>(max_origin) + 1, -1);
    bool distinct = true;
    for (int32_t t = 0; t < tet_slot_count() && distinct; ++t)
      if (tet_alive(t) && tet_origin_[t] >= 0) {
        distinct = slot_of[tet_origin_[t]] < 0;
        slot_of[tet_origin_[t]] = t;
      }
    if (distinct) {
      for (int32_t t : slot_of)
        if (t >= 0) order.push_back(t);
    } else {
      for (int32_t t = 0; t < tet_slot_count(); ++t)
        if (tet_alive(t) && tet_origin_[t] >= 0) order.push_back(t);
      std::stable_sort(order.begin(), order.end(),
                       [this](int32_t a, int32_t b) { return tet_origin_[a] < tet_origin_[b]; });
    }
  }
  for (int32_t t = 0; t < tet_slot_count(); ++t)
    if (tet_alive(t) && tet_origin_[t] < 0) order.push_back(t);
  compact_in_order(order);
}

std::vector<int32_t> TetMesh::drop_isolated_nodes() {
  require_no_undo_log("drop_isolated_nodes");
  const int32_t n = node_count();
  std::vector<uint8_t> used(n, 0);
  for (int32_t t = 0; t < tet_slot_count(); ++t)
    if (tet_alive(t))
      for (int k = 0; k < 4; ++k) used[tet_nodes_[4 * t + k]] = 1;
  std::vector<int32_t> new_id(n, -1), old_id;
  for (int32_t v = 0; v < n; ++v)
    if (used[v]) {
      new_id[v] = static_cast<int32_t>(old_id.size());
      old_id.push_back(v);
    }
  const size_t kept = old_id.size();
  for (size_t w = 0; w < kept; ++w) {
    const int32_t v = old_id[w];
    std::copy(&xyz_[3 * v], &xyz_[3 * v] + 3, &xyz_[3 * w]);
    node_tet_[w] = node_tet_[v];
    node_fixed_[w] = node_fixed_[v];
    node_on_boundary_[w] = node_on_boundary_[v];
    node_nonmanifold_[w] = node_nonmanifold_[v];
  }
  xyz_.resize(3 * kept);
  node_tet_.resize(kept);
  node_fixed_.resize(kept);
  node_on_boundary_.resize(kept);
  node_nonmanifold_.resize(kept);
  for (int32_t t = 0; t < tet_slot_count(); ++t)
    if (tet_alive(t))
      for (int k = 0; k < 4; ++k) tet_nodes_[4 * t + k] = new_id[tet_nodes_[4 * t + k]];
  return old_id;
}

void TetMesh::compact() {
  require_no_undo_log("compact");
  // In place: live slots only move down, so no second copy of the arrays is needed (this
  // runs at the end of optimize, when the optimizer's own arrays are still allocated).
  const int32_t slots = tet_slot_count();
  std::vector<int32_t> new_index(slots, -1);
  int32_t live = 0;
  for (int32_t t = 0; t < slots; ++t)
    if (tet_alive(t)) new_index[t] = live++;
  for (int32_t t = 0; t < slots; ++t) {
    const int32_t u = new_index[t];
    if (u < 0) continue;
    for (int k = 0; k < 4; ++k) {
      tet_nodes_[4 * u + k] = tet_nodes_[4 * t + k];
      const int32_t nb = tet_neighbors_[4 * t + k];
      tet_neighbors_[4 * u + k] = nb < 0 ? nb : 4 * new_index[nb >> 2] + (nb & 3);
      face_tags_[4 * u + k] = face_tags_[4 * t + k];
    }
    tet_region_[u] = tet_region_[t];
    tet_origin_[u] = tet_origin_[t];
  }
  tet_nodes_.resize(4 * static_cast<size_t>(live));
  tet_neighbors_.resize(4 * static_cast<size_t>(live));
  face_tags_.resize(4 * static_cast<size_t>(live));
  tet_region_.resize(live);
  tet_origin_.resize(live);
  free_slots_.clear();
  for (int32_t& t : node_tet_)
    if (t >= 0) t = new_index[t];
}

namespace {

// Morton codes of points in the bounding box of a point set. Positions are normalized by
// division, on halved coordinates: neither a subnormal extent (whose reciprocal overflows to
// inf, and 0 * inf is NaN) nor one near DBL_MAX (whose difference overflows) reaches the
// integer cast as a value out of range.
struct MortonKey {
  double lo[3] = {INFINITY, INFINITY, INFINITY};
  double extent = 0;  // the largest half-extent of the box
  explicit MortonKey(const std::vector<double>& xyz) {
    double hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < xyz.size(); i += 3)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], xyz[i + k]);
        hi[k] = std::max(hi[k], xyz[i + k]);
      }
    for (int k = 0; k < 3; ++k) extent = std::max(extent, hi[k] / 2 - lo[k] / 2);
  }
  uint64_t operator()(const double p[3]) const {
    uint64_t code = 0;
    for (int k = 0; k < 3; ++k) {
      const double t = extent > 0 ? (p[k] / 2 - lo[k] / 2) / extent : 0;
      code |= morton_spread_bits(morton_quantize(t)) << k;
    }
    return code;
  }
};

}  // namespace

void TetMesh::compact_spatially() {
  require_no_undo_log("compact_spatially");
  const MortonKey key(xyz_);
  std::vector<std::pair<uint64_t, int32_t>> keyed;
  keyed.reserve(live_tet_count());
  for (int32_t t = 0; t < tet_slot_count(); ++t) {
    if (!tet_alive(t)) continue;
    double c[3];
    for (int k = 0; k < 3; ++k)
      c[k] =
          (node(tet(t)[0])[k] + node(tet(t)[1])[k] + node(tet(t)[2])[k] + node(tet(t)[3])[k]) / 4;
    keyed.push_back({key(c), t});
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<int32_t> order(keyed.size());
  for (size_t i = 0; i < keyed.size(); ++i) order[i] = keyed[i].second;
  keyed.clear();
  keyed.shrink_to_fit();
  compact_in_order(order);
}

std::vector<int32_t> TetMesh::spatial_node_order() const {
  const MortonKey key(xyz_);
  std::vector<std::pair<uint64_t, int32_t>> keyed(node_count());
  for (int32_t v = 0; v < node_count(); ++v) keyed[v] = {key(node(v)), v};
  std::sort(keyed.begin(), keyed.end());
  std::vector<int32_t> new_id(node_count());
  for (int32_t i = 0; i < node_count(); ++i) new_id[keyed[i].second] = i;
  return new_id;
}

void TetMesh::renumber_nodes(const std::vector<int32_t>& new_id) {
  require_no_undo_log("renumber_nodes");
  const int32_t n = node_count();
  std::vector<double> xyz(xyz_.size());
  std::vector<int32_t> node_tet(n);
  std::vector<uint8_t> fixed(n), on_boundary(n), nonmanifold(n);
  for (int32_t v = 0; v < n; ++v) {
    const int32_t w = new_id[v];
    nonmanifold[w] = node_nonmanifold_[v];
    std::copy(&xyz_[3 * v], &xyz_[3 * v] + 3, &xyz[3 * w]);
    node_tet[w] = node_tet_[v];
    fixed[w] = node_fixed_[v];
    on_boundary[w] = node_on_boundary_[v];
  }
  xyz_ = std::move(xyz);
  node_tet_ = std::move(node_tet);
  node_fixed_ = std::move(fixed);
  node_on_boundary_ = std::move(on_boundary);
  node_nonmanifold_ = std::move(nonmanifold);
  for (int32_t t = 0; t < tet_slot_count(); ++t)
    if (tet_alive(t))
      for (int k = 0; k < 4; ++k) tet_nodes_[4 * t + k] = new_id[tet_nodes_[4 * t + k]];
}

void TetMesh::compact_in_order(const std::vector<int32_t>& order) {
  const int32_t live = static_cast<int32_t>(order.size());
  std::vector<int32_t> new_index(tet_slot_count(), -1);
  for (int32_t i = 0; i < live; ++i) new_index[order[i]] = i;
  // One array at a time, so the peak is one extra array, not a second mesh.
  auto permute4 = [&](std::vector<int32_t>& values, bool is_neighbor) {
    std::vector<int32_t> out(4 * static_cast<size_t>(live));
    for (int32_t u = 0; u < live; ++u)
      for (int k = 0; k < 4; ++k) {
        const int32_t x = values[4 * static_cast<size_t>(order[u]) + k];
        out[4 * static_cast<size_t>(u) + k] =
            !is_neighbor || x < 0 ? x : 4 * new_index[x >> 2] + (x & 3);
      }
    values = std::move(out);
  };
  permute4(tet_nodes_, false);
  permute4(tet_neighbors_, true);
  permute4(face_tags_, false);
  std::vector<int32_t> regions(live);
  for (int32_t u = 0; u < live; ++u) regions[u] = tet_region_[order[u]];
  tet_region_ = std::move(regions);
  std::vector<int32_t> origins(live);
  for (int32_t u = 0; u < live; ++u) origins[u] = tet_origin_[order[u]];
  tet_origin_ = std::move(origins);
  free_slots_.clear();
  for (int32_t& t : node_tet_)
    if (t >= 0) t = new_index[t];
}

}  // namespace tetmesh
