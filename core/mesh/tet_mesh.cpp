#include "mesh/tet_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "common/geometry.hpp"
#include "common/status.hpp"

namespace tetmesh {

namespace {

using FaceKey = std::array<int32_t, 3>;

FaceKey sorted_face(int32_t a, int32_t b, int32_t c) {
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
  return {a, b, c};
}

FaceKey face_key(const int32_t* nodes, int f) {
  return sorted_face(nodes[kLocalFaceNodes[f][0]], nodes[kLocalFaceNodes[f][1]],
                     nodes[kLocalFaceNodes[f][2]]);
}

int local_index(const int32_t* nodes, int32_t v) {
  for (int i = 0; i < 4; ++i)
    if (nodes[i] == v) return i;
  return -1;
}

// Parity of the permutation taking (0,1,2,3) to (i0,i1,i2,i3): true if even.
bool even_permutation(int i0, int i1, int i2, int i3) {
  int p[4] = {i0, i1, i2, i3};
  int inversions = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) inversions += p[i] > p[j];
  return inversions % 2 == 0;
}

std::string face_string(const FaceKey& k) {
  return "(" + std::to_string(k[0]) + ", " + std::to_string(k[1]) + ", " + std::to_string(k[2]) +
         ")";
}

}  // namespace

TetMesh TetMesh::from_arrays(std::vector<double> xyz, std::vector<int32_t> tets,
                             std::vector<int32_t> tet_refs, bool allow_inverted) {
  if (xyz.size() % 3 != 0)
    fail(Status::kInvalidArgument, "coordinate array length is not a multiple of 3");
  if (tets.size() % 4 != 0)
    fail(Status::kInvalidArgument, "tet array length is not a multiple of 4");
  const size_t node_count = xyz.size() / 3, tet_count = tets.size() / 4;
  if (node_count == 0 || tet_count == 0)
    fail(Status::kInvalidMesh, "empty mesh: " + std::to_string(node_count) + " nodes, " +
                                   std::to_string(tet_count) + " tets");
  if (node_count > static_cast<size_t>(INT32_MAX) || tet_count > static_cast<size_t>(INT32_MAX / 4))
    fail(Status::kInvalidArgument, "mesh too large for 32-bit indices");
  if (!tet_refs.empty() && tet_refs.size() != tet_count)
    fail(Status::kInvalidArgument, "tet_refs has " + std::to_string(tet_refs.size()) +
                                       " entries for " + std::to_string(tet_count) + " tets");
  for (size_t v = 0; v < node_count; ++v)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(xyz[3 * v + k]))
        fail(Status::kInvalidMesh, "node " + std::to_string(v) + " has a non-finite coordinate");
  for (size_t t = 0; t < tet_count; ++t) {
    const int32_t* n = &tets[4 * t];
    for (int i = 0; i < 4; ++i) {
      if (n[i] < 0 || static_cast<size_t>(n[i]) >= node_count)
        fail(Status::kInvalidMesh, "tet " + std::to_string(t) + " node " + std::to_string(i) +
                                       " = " + std::to_string(n[i]) + " is out of range [0, " +
                                       std::to_string(node_count - 1) + "]");
      for (int j = 0; j < i; ++j)
        if (n[i] == n[j])
          fail(Status::kInvalidMesh,
               "tet " + std::to_string(t) + " repeats node " + std::to_string(n[i]));
    }
    if (!allow_inverted) {
      const double vol =
          orient3d(&xyz[3 * n[0]], &xyz[3 * n[1]], &xyz[3 * n[2]], &xyz[3 * n[3]]) / 6.0;
      if (!(vol > 0))
        fail(Status::kInvalidMesh, "tet " + std::to_string(t) + " has " +
                                       (vol == 0 ? "zero" : "negative") + " volume " +
                                       std::to_string(vol) + " (nodes " + std::to_string(n[0]) +
                                       " " + std::to_string(n[1]) + " " + std::to_string(n[2]) +
                                       " " + std::to_string(n[3]) + ")");
    }
  }
  TetMesh m;
  m.xyz_ = std::move(xyz);
  m.tet_nodes_ = std::move(tets);
  m.tet_region_ = tet_refs.empty() ? std::vector<int32_t>(tet_count, 0) : std::move(tet_refs);
  m.node_fixed_.assign(node_count, 0);
  m.node_on_boundary_.assign(node_count, 0);
  m.node_tet_.assign(node_count, -1);
  for (size_t t = 0; t < tet_count; ++t)
    for (int i = 0; i < 4; ++i) m.node_tet_[m.tet_nodes_[4 * t + i]] = static_cast<int32_t>(t);
  m.rebuild_adjacency();
  m.mark_default_boundary();
  m.update_boundary_nodes();
  // A node's star walk must reach every tet that uses the node; where it does not, the
  // mesh is pinched at that node.
  std::vector<int32_t> incident(node_count, 0), star;
  std::vector<uint8_t> visited;
  for (size_t t = 0; t < tet_count; ++t)
    for (int i = 0; i < 4; ++i) ++incident[m.tet_nodes_[4 * t + i]];
  m.node_nonmanifold_.assign(node_count, 0);
  for (size_t v = 0; v < node_count; ++v) {
    m.tets_around_node(static_cast<int32_t>(v), star, visited);
    m.node_nonmanifold_[v] = static_cast<int32_t>(star.size()) != incident[v];
  }
  return m;
}

// Matches faces through a node-to-tets table (CSR): each face is looked up among the tets
// of its smallest node, so no global face sort is needed.
void TetMesh::rebuild_adjacency() {
  const int32_t nodes = node_count(), slots = tet_slot_count();
  std::vector<int32_t> offsets(static_cast<size_t>(nodes) + 1, 0);
  for (int32_t t = 0; t < slots; ++t)
    if (tet_alive(t))
      for (int i = 0; i < 4; ++i) ++offsets[tet_nodes_[4 * t + i] + 1];
  for (int32_t v = 0; v < nodes; ++v) offsets[v + 1] += offsets[v];
  std::vector<int32_t> star(offsets[nodes]);
  std::vector<int32_t> fill(offsets.begin(), offsets.end() - 1);
  for (int32_t t = 0; t < slots; ++t)
    if (tet_alive(t))
      for (int i = 0; i < 4; ++i) star[fill[tet_nodes_[4 * t + i]]++] = t;

  tet_neighbors_.assign(4 * static_cast<size_t>(slots), kNoNeighbor);
  for (int32_t t = 0; t < slots; ++t) {
    if (!tet_alive(t)) continue;
    for (int f = 0; f < 4; ++f) {
      // Linked from the other side already: a third tet on this face would still be found
      // when its own face is matched, so each shared face is searched for once.
      if (tet_neighbors_[4 * t + f] != kNoNeighbor) continue;
      const FaceKey k = face_key(&tet_nodes_[4 * t], f);
      int matches = 0;
      for (int32_t s = offsets[k[0]]; s < offsets[k[0] + 1]; ++s) {
        const int32_t u = star[s];
        if (u == t) continue;
        const int32_t* un = &tet_nodes_[4 * u];
        const int ib = local_index(un, k[1]), ic = local_index(un, k[2]);
        if (ib < 0 || ic < 0) continue;
        const int ia = local_index(un, k[0]);
        const int g = 6 - ia - ib - ic;  // the local vertex of u not on the face
        if (++matches > 1)
          fail(Status::kInvalidMesh, "face " + face_string(k) +
                                         " is shared by more than two tets (" + std::to_string(t) +
                                         ", " + std::to_string(tet_neighbors_[4 * t + f] >> 2) +
                                         ", " + std::to_string(u) + ")");
        tet_neighbors_[4 * t + f] = 4 * u + g;
        if (tet_neighbors_[4 * u + g] != kNoNeighbor)
          fail(Status::kInvalidMesh, "face " + face_string(k) +
                                         " is shared by more than two tets (" + std::to_string(u) +
                                         ", " + std::to_string(tet_neighbors_[4 * u + g] >> 2) +
                                         ", " + std::to_string(t) + ")");
        tet_neighbors_[4 * u + g] = 4 * t + f;
      }
    }
  }
}

void TetMesh::mark_default_boundary() {
  const int32_t slots = tet_slot_count();
  face_tags_.assign(4 * static_cast<size_t>(slots), kInteriorFace);
  for (int32_t t = 0; t < slots; ++t) {
    if (!tet_alive(t)) continue;
    for (int f = 0; f < 4; ++f) {
      const int32_t nb = tet_neighbors_[4 * t + f];
      if (nb < 0 || tet_region_[nb >> 2] != tet_region_[t])
        face_tags_[4 * t + f] = kDefaultBoundaryTag;
    }
  }
}

void TetMesh::update_boundary_nodes() {
  std::fill(node_on_boundary_.begin(), node_on_boundary_.end(), 0);
  const int32_t slots = tet_slot_count();
  for (int32_t t = 0; t < slots; ++t) {
    if (!tet_alive(t)) continue;
    for (int f = 0; f < 4; ++f)
      if (face_tags_[4 * t + f] != kInteriorFace)
        for (int i = 0; i < 3; ++i)
          node_on_boundary_[tet_nodes_[4 * t + kLocalFaceNodes[f][i]]] = 1;
  }
}

void TetMesh::set_boundary_triangles(const std::vector<int32_t>& tris,
                                     const std::vector<int32_t>& tags) {
  if (tris.size() % 3 != 0)
    fail(Status::kInvalidArgument, "triangle array length is not a multiple of 3");
  const size_t count = tris.size() / 3;
  if (!tags.empty() && tags.size() != count)
    fail(Status::kInvalidArgument, "triangle tags has " + std::to_string(tags.size()) +
                                       " entries for " + std::to_string(count) + " triangles");
  // Find every face first so a bad triangle leaves the mesh untouched.
  std::vector<int32_t> face_codes(count);
  std::vector<int32_t> star;
  for (size_t i = 0; i < count; ++i) {
    const int32_t a = tris[3 * i], b = tris[3 * i + 1], c = tris[3 * i + 2];
    for (int32_t v : {a, b, c})
      if (v < 0 || v >= node_count())
        fail(Status::kInvalidArgument, "triangle " + std::to_string(i) + " node " +
                                           std::to_string(v) + " is out of range [0, " +
                                           std::to_string(node_count() - 1) + "]");
    if (a == b || b == c || a == c)
      fail(Status::kInvalidArgument, "triangle " + std::to_string(i) + " repeats a node");
    const FaceKey k = sorted_face(a, b, c);
    tets_around_node(k[0], star);
    int32_t code = -1;
    for (int32_t t : star) {
      for (int f = 0; f < 4 && code < 0; ++f)
        if (face_key(tet(t), f) == k) code = 4 * t + f;
      if (code >= 0) break;
    }
    if (code < 0)
      fail(Status::kInvalidArgument,
           "triangle " + std::to_string(i) + " " + face_string(k) + " is not a face of the mesh");
    face_codes[i] = code;
  }
  for (size_t i = 0; i < count; ++i) {
    const int32_t code = face_codes[i], tag = tags.empty() ? kDefaultBoundaryTag : tags[i];
    face_tags_[code] = tag;
    const int32_t nb = tet_neighbors_[code];
    if (nb >= 0) face_tags_[nb] = tag;
  }
  update_boundary_nodes();
}

void TetMesh::set_fixed_nodes(const std::vector<int32_t>& nodes) {
  for (size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i] < 0 || nodes[i] >= node_count())
      fail(Status::kInvalidArgument, "fixed node entry " + std::to_string(i) + " = " +
                                         std::to_string(nodes[i]) + " is out of range [0, " +
                                         std::to_string(node_count() - 1) + "]");
  std::fill(node_fixed_.begin(), node_fixed_.end(), 0);
  for (int32_t v : nodes) node_fixed_[v] = 1;
}

double TetMesh::tet_volume(int32_t t) const {
  const int32_t* n = tet(t);
  return orient3d(node(n[0]), node(n[1]), node(n[2]), node(n[3])) / 6.0;
}

double TetMesh::total_volume() const {
  // Pairwise-free but compensated (Kahan) so the conservation check is not limited by
  // summation error on 1M tets.
  double sum = 0, carry = 0;
  for (int32_t t = 0; t < tet_slot_count(); ++t) {
    if (!tet_alive(t)) continue;
    const double y = tet_volume(t) - carry;
    const double s = sum + y;
    carry = (s - sum) - y;
    sum = s;
  }
  return sum;
}

// Breadth-first walk through the faces that contain v. `visit(u)` returns true the first
// time it sees tet u.
template <typename Visit>
void walk_star(const TetMesh& m, int32_t v, std::vector<int32_t>& out, Visit&& visit) {
  out.clear();
  const int32_t start = m.node_tet(v);
  if (start < 0) return;
  visit(start);
  out.push_back(start);
  for (size_t i = 0; i < out.size(); ++i) {
    const int32_t t = out[i];
    const int iv = local_index(m.tet(t), v);
    for (int f = 0; f < 4; ++f) {
      const int32_t nb = m.neighbor(t, f);
      if (f != iv && nb >= 0 && visit(nb >> 2)) out.push_back(nb >> 2);
    }
  }
}

void TetMesh::tets_around_node(int32_t v, std::vector<int32_t>& out) const {
  // Stars are small (tens of tets): a linear search beats any set here.
  walk_star(*this, v, out,
            [&out](int32_t u) { return std::find(out.begin(), out.end(), u) == out.end(); });
}

void TetMesh::tets_around_node(int32_t v, std::vector<int32_t>& out,
                               std::vector<uint8_t>& visited) const {
  if (visited.size() < static_cast<size_t>(tet_slot_count())) visited.resize(tet_slot_count(), 0);
  walk_star(*this, v, out, [&visited](int32_t u) {
    if (visited[u]) return false;
    visited[u] = 1;
    return true;
  });
  for (int32_t t : out) visited[t] = 0;
}

void TetMesh::edge_ring(int32_t t, int32_t a, int32_t b, EdgeRing& out, bool closed_only,
                        int max_tets) const {
  out.a = a;
  out.b = b;
  out.tets.clear();
  out.ring.clear();
  out.closed = false;
  out.first_face = out.last_face = -1;
  const int32_t* n = tet(t);
  const int ia = local_index(n, a), ib = local_index(n, b);
  int ic = -1, id = -1;
  for (int i = 0; i < 4; ++i)
    if (i != ia && i != ib) (ic < 0 ? ic : id) = i;
  if (!even_permutation(ia, ib, ic, id)) std::swap(ic, id);
  // Now orient3d(a, b, c, d) > 0. Walk forward through the face (a, b, d), opposite c.
  out.tets.push_back(t);
  out.ring.push_back(n[ic]);
  out.ring.push_back(n[id]);
  int32_t cur = t, far_local = ic;  // the face to cross is opposite far_local
  for (;;) {
    const int32_t code = 4 * cur + far_local;
    if (face_tags_[code] != kInteriorFace || tet_neighbors_[code] < 0) {
      out.last_face = code;
      if (closed_only) return;
      break;
    }
    const int32_t next = tet_neighbors_[code] >> 2;
    if (closed_only && static_cast<int>(out.tets.size()) >= max_tets && next != t) return;
    if (next == t) {
      out.closed = true;
      out.ring.pop_back();  // the first ring node again
      return;
    }
    const int32_t* nn = tet(next);
    const int32_t shared = out.ring.back();
    int32_t fresh = -1;
    for (int i = 0; i < 4; ++i)
      if (nn[i] != a && nn[i] != b && nn[i] != shared) fresh = nn[i];
    out.tets.push_back(next);
    out.ring.push_back(fresh);
    cur = next;
    far_local = local_index(nn, shared);
  }
  // Open ring: walk backward from t through the face (a, b, c), opposite d.
  std::vector<int32_t> back_tets, back_ring;
  cur = t;
  far_local = id;
  int32_t shared = n[ic];
  for (;;) {
    const int32_t code = 4 * cur + far_local;
    if (face_tags_[code] != kInteriorFace || tet_neighbors_[code] < 0) {
      out.first_face = code;
      break;
    }
    const int32_t next = tet_neighbors_[code] >> 2;
    const int32_t* nn = tet(next);
    int32_t fresh = -1;
    for (int i = 0; i < 4; ++i)
      if (nn[i] != a && nn[i] != b && nn[i] != shared) fresh = nn[i];
    back_tets.push_back(next);
    back_ring.push_back(fresh);
    far_local = local_index(nn, shared);
    shared = fresh;
    cur = next;
  }
  out.tets.insert(out.tets.begin(), back_tets.rbegin(), back_tets.rend());
  out.ring.insert(out.ring.begin(), back_ring.rbegin(), back_ring.rend());
}

int32_t TetMesh::allocate_slot() {
  if (!free_slots_.empty()) {
    const int32_t t = free_slots_.back();
    free_slots_.pop_back();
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
  }
  tet_nodes_.insert(tet_nodes_.end(), 4, -1);
  tet_neighbors_.insert(tet_neighbors_.end(), 4, kNoNeighbor);
  face_tags_.insert(face_tags_.end(), 4, kInteriorFace);
  tet_region_.push_back(0);
  return t;
}

void TetMesh::replace_tets(const int32_t* old_tets, int old_count, const int32_t* new_tet_nodes,
                           int new_count, int32_t region, int32_t unmatched_face_tag,
                           std::vector<int32_t>& new_slots) {
  struct External {
    FaceKey key;
    int32_t neighbor, tag;
    bool used;
  };
  // Small cavities (<= ~64 tets): linear searches beat hashing here.
  std::vector<External> external;
  external.reserve(2 * static_cast<size_t>(old_count) + 4);
  auto in_old = [&](int32_t u) {
    return std::find(old_tets, old_tets + old_count, u) != old_tets + old_count;
  };
  for (int i = 0; i < old_count; ++i) {
    const int32_t t = old_tets[i];
    for (int f = 0; f < 4; ++f) {
      const int32_t nb = tet_neighbors_[4 * t + f];
      if (nb >= 0 && in_old(nb >> 2)) continue;
      external.push_back({face_key(tet(t), f), nb, face_tags_[4 * t + f], false});
    }
  }
  // Plan all links before touching the mesh, so an inconsistent request changes nothing.
  const int new_faces = 4 * new_count;
  std::vector<int32_t> link(new_faces, -1);  // >= 0: external index; <= -2: -(2 + new face)
  std::vector<FaceKey> keys(new_faces);
  for (int j = 0; j < new_faces; ++j) keys[j] = face_key(new_tet_nodes + 4 * (j / 4), j % 4);
  for (int j = 0; j < new_faces; ++j) {
    for (size_t e = 0; e < external.size(); ++e)
      if (!external[e].used && external[e].key == keys[j]) {
        external[e].used = true;
        link[j] = static_cast<int32_t>(e);
        break;
      }
  }
  for (int j = 0; j < new_faces; ++j) {
    if (link[j] != -1) continue;
    for (int k = j + 1; k < new_faces; ++k)
      if (link[k] == -1 && keys[k] == keys[j]) {
        link[j] = -(2 + k);
        link[k] = -(2 + j);
        break;
      }
    if (link[j] == -1 && unmatched_face_tag == kInteriorFace)
      fail(Status::kInternal,
           "replace_tets: new face " + face_string(keys[j]) + " matches no face of the cavity");
  }
  for (const External& e : external)
    if (!e.used && (e.neighbor >= 0 || unmatched_face_tag == kInteriorFace))
      fail(Status::kInternal,
           "replace_tets: cavity face " + face_string(e.key) + " is not covered by the new tets");

  for (int i = 0; i < old_count; ++i) {
    const int32_t t = old_tets[i];
    tet_nodes_[4 * t] = -1;
    free_slots_.push_back(t);
  }
  new_slots.resize(new_count);
  for (int i = 0; i < new_count; ++i) {
    const int32_t t = allocate_slot();
    new_slots[i] = t;
    std::copy(new_tet_nodes + 4 * i, new_tet_nodes + 4 * i + 4, &tet_nodes_[4 * t]);
    tet_region_[t] = region;
    for (int k = 0; k < 4; ++k) node_tet_[new_tet_nodes[4 * i + k]] = t;
  }
  for (int j = 0; j < new_faces; ++j) {
    const int32_t code = 4 * new_slots[j / 4] + j % 4;
    if (link[j] >= 0) {
      const External& e = external[link[j]];
      tet_neighbors_[code] = e.neighbor;
      face_tags_[code] = e.tag;
      if (e.neighbor >= 0) tet_neighbors_[e.neighbor] = code;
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

void TetMesh::compact() {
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
  }
  tet_nodes_.resize(4 * static_cast<size_t>(live));
  tet_neighbors_.resize(4 * static_cast<size_t>(live));
  face_tags_.resize(4 * static_cast<size_t>(live));
  tet_region_.resize(live);
  free_slots_.clear();
  for (int32_t& t : node_tet_)
    if (t >= 0) t = new_index[t];
}

namespace {

// Spreads the low 21 bits of x so that two zero bits follow each (3D Morton code).
uint64_t spread_bits(uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

// Morton codes of points in the bounding box of a point set.
struct MortonKey {
  double lo[3] = {INFINITY, INFINITY, INFINITY};
  double scale = 0;
  explicit MortonKey(const std::vector<double>& xyz) {
    double hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < xyz.size(); i += 3)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], xyz[i + k]);
        hi[k] = std::max(hi[k], xyz[i + k]);
      }
    for (int k = 0; k < 3; ++k) scale = std::max(scale, hi[k] - lo[k]);
    scale = scale > 0 ? 2097151.0 / scale : 0;
  }
  uint64_t operator()(const double p[3]) const {
    uint64_t code = 0;
    for (int k = 0; k < 3; ++k)
      code |= spread_bits(static_cast<uint64_t>((p[k] - lo[k]) * scale)) << k;
    return code;
  }
};

}  // namespace

void TetMesh::compact_spatially() {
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
  free_slots_.clear();
  for (int32_t& t : node_tet_)
    if (t >= 0) t = new_index[t];
}

std::vector<int32_t> TetMesh::live_tet_nodes() const {
  std::vector<int32_t> out;
  out.reserve(4 * static_cast<size_t>(live_tet_count()));
  for (int32_t t = 0; t < tet_slot_count(); ++t)
    if (tet_alive(t)) out.insert(out.end(), tet(t), tet(t) + 4);
  return out;
}

std::vector<int32_t> TetMesh::live_tet_regions() const {
  std::vector<int32_t> out;
  out.reserve(live_tet_count());
  for (int32_t t = 0; t < tet_slot_count(); ++t)
    if (tet_alive(t)) out.push_back(tet_region_[t]);
  return out;
}

void TetMesh::boundary_faces(std::vector<int32_t>& tris, std::vector<int32_t>& tags) const {
  std::vector<std::array<int32_t, 4>> faces;
  for (int32_t t = 0; t < tet_slot_count(); ++t) {
    if (!tet_alive(t)) continue;
    for (int f = 0; f < 4; ++f) {
      if (face_tags_[4 * t + f] == kInteriorFace) continue;
      const int32_t nb = tet_neighbors_[4 * t + f];
      const bool same_region_inside = nb >= 0 && tet_region_[nb >> 2] == tet_region_[t];
      if (nb >= 0) {
        const int32_t u = nb >> 2;
        if (tet_region_[u] < tet_region_[t] || (same_region_inside && u < t)) continue;
      }
      std::array<int32_t, 3> tri = {tet(t)[kLocalFaceNodes[f][0]], tet(t)[kLocalFaceNodes[f][1]],
                                    tet(t)[kLocalFaceNodes[f][2]]};
      std::rotate(tri.begin(), std::min_element(tri.begin(), tri.end()), tri.end());
      // A declared face inside one region has no outward side; give it one winding that does
      // not depend on slot numbers, which flips renumber.
      if (same_region_inside && tri[1] > tri[2]) std::swap(tri[1], tri[2]);
      faces.push_back({tri[0], tri[1], tri[2], face_tags_[4 * t + f]});
    }
  }
  std::sort(faces.begin(), faces.end());
  tris.clear();
  tags.clear();
  for (const auto& f : faces) {
    tris.insert(tris.end(), f.begin(), f.begin() + 3);
    tags.push_back(f[3]);
  }
}

MeshCheck TetMesh::check(bool require_positive) const {
  auto bad = [](int32_t t, const std::string& msg) { return MeshCheck{false, t, msg}; };
  const int32_t slots = tet_slot_count();
  if (tet_nodes_.size() != 4 * static_cast<size_t>(slots) ||
      tet_neighbors_.size() != tet_nodes_.size() || face_tags_.size() != tet_nodes_.size())
    return bad(-1, "array sizes disagree");
  int32_t dead = 0;
  for (int32_t t = 0; t < slots; ++t) dead += !tet_alive(t);
  if (dead != static_cast<int32_t>(free_slots_.size()))
    return bad(-1, "free list does not match dead slots");
  for (int32_t t : free_slots_)
    if (t < 0 || t >= slots || tet_alive(t))
      return bad(t, "free list holds a live or invalid slot");
  std::vector<std::array<int32_t, 4>> faces;  // key + code, to find faces used three times
  faces.reserve(4 * static_cast<size_t>(slots));
  for (int32_t t = 0; t < slots; ++t) {
    if (!tet_alive(t)) continue;
    const std::string tname = "tet " + std::to_string(t);
    const int32_t* n = tet(t);
    for (int i = 0; i < 4; ++i) {
      if (n[i] < 0 || n[i] >= node_count()) return bad(t, tname + " has an out-of-range node");
      for (int j = 0; j < i; ++j)
        if (n[i] == n[j]) return bad(t, tname + " repeats a node");
    }
    if (require_positive && !(tet_volume(t) > 0))
      return bad(t, tname + " has non-positive volume " + std::to_string(tet_volume(t)));
    for (int f = 0; f < 4; ++f) {
      const int32_t code = 4 * t + f, nb = tet_neighbors_[code];
      const FaceKey k = face_key(n, f);
      faces.push_back({k[0], k[1], k[2], code});
      if (nb < 0) {
        if (face_tags_[code] == kInteriorFace)
          return bad(t, tname + " has an untagged hull face " + face_string(k));
        continue;
      }
      const int32_t u = nb >> 2;
      if (u < 0 || u >= slots || !tet_alive(u)) return bad(t, tname + " points to a dead neighbor");
      if (tet_neighbors_[nb] != code)
        return bad(t, tname + " face " + std::to_string(f) + ": adjacency is not symmetric");
      if (face_key(tet(u), nb & 3) != k)
        return bad(t, tname + " face " + std::to_string(f) + ": neighbor does not share the face");
      if (face_tags_[nb] != face_tags_[code])
        return bad(t, tname + " face " + std::to_string(f) + ": tags differ on the two sides");
      if (tet_region_[u] != tet_region_[t] && face_tags_[code] == kInteriorFace)
        return bad(
            t, tname + " face " + std::to_string(f) + ": region interface without a boundary tag");
    }
  }
  std::sort(faces.begin(), faces.end());
  for (size_t i = 0; i + 2 < faces.size(); ++i)
    if (faces[i][0] == faces[i + 2][0] && faces[i][1] == faces[i + 2][1] &&
        faces[i][2] == faces[i + 2][2])
      return bad(faces[i][3] >> 2, "face " + face_string({faces[i][0], faces[i][1], faces[i][2]}) +
                                       " is shared by three tets");
  for (size_t i = 0; i + 1 < faces.size(); ++i)
    if (faces[i][0] == faces[i + 1][0] && faces[i][1] == faces[i + 1][1] &&
        faces[i][2] == faces[i + 1][2] && tet_neighbors_[faces[i][3]] != faces[i + 1][3])
      return bad(faces[i][3] >> 2, "face " + face_string({faces[i][0], faces[i][1], faces[i][2]}) +
                                       " is shared by two tets that are not linked");
  for (int32_t v = 0; v < node_count(); ++v) {
    const int32_t t = node_tet_[v];
    if (t < 0) continue;
    if (t >= slots || !tet_alive(t) || local_index(tet(t), v) < 0)
      return bad(t, "node " + std::to_string(v) + ": node_tet is not an incident live tet");
  }
  return {};
}

size_t TetMesh::memory_bytes() const {
  return xyz_.capacity() * sizeof(double) +
         (tet_nodes_.capacity() + tet_neighbors_.capacity() + face_tags_.capacity() +
          tet_region_.capacity() + free_slots_.capacity() + node_tet_.capacity()) *
             sizeof(int32_t) +
         node_fixed_.capacity() + node_on_boundary_.capacity() + node_nonmanifold_.capacity();
}

}  // namespace tetmesh
