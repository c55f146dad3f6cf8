// TetMesh walks: the star of a node and the ring of tets around an edge.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "mesh/mesh_faces.hpp"
#include "mesh/tet_mesh.hpp"

namespace tetmesh {

namespace {

// Parity of the permutation taking (0,1,2,3) to (i0,i1,i2,i3): true if even.
bool even_permutation(int i0, int i1, int i2, int i3) {
  int p[4] = {i0, i1, i2, i3};
  int inversions = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) inversions += p[i] > p[j];
  return inversions % 2 == 0;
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

}  // namespace

void TetMesh::tets_around_node(int32_t v, std::vector<int32_t>& out) const {
  // A linear search: no state kept between calls. Callers that walk large stars (boundary
  // recovery, a coarse corner facing a fine sphere) pass their own scratch (the overload
  // below), which keeps the walk linear in the star's size.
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
    const int32_t across = tet_neighbors_[code];
    const int32_t next = across >> 2;
    if (closed_only && static_cast<int>(out.tets.size()) >= max_tets && next != t) return;
    if (next == t) {
      out.closed = true;
      out.ring.pop_back();  // the first ring node again
      return;
    }
    const int32_t* nn = tet(next);
    const int32_t shared = out.ring.back();
    // The crossed face is (a, b, shared): next's node opposite it is the one not in it.
    const int32_t fresh = nn[across & 3];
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
    const int32_t across = tet_neighbors_[code];
    const int32_t next = across >> 2;
    const int32_t* nn = tet(next);
    const int32_t fresh = nn[across & 3];
    back_tets.push_back(next);
    back_ring.push_back(fresh);
    far_local = local_index(nn, shared);
    shared = fresh;
    cur = next;
  }
  out.tets.insert(out.tets.begin(), back_tets.rbegin(), back_tets.rend());
  out.ring.insert(out.ring.begin(), back_ring.rbegin(), back_ring.rend());
}

}  // namespace tetmesh
