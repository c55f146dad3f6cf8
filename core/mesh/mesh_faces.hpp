// Faces and local indices of tets: the one home of sorted_face, face_key and local_index,
// and a hash table from a face's node set to the tet faces that carry it.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "mesh/tet_mesh.hpp"

namespace tetmesh {

using FaceKey = std::array<int32_t, 3>;

// The node triple in increasing order: the same key for every winding.
inline FaceKey sorted_face(int32_t a, int32_t b, int32_t c) {
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
  return {a, b, c};
}

// Key of local face f (opposite local vertex f) of a tet's four nodes.
inline FaceKey face_key(const int32_t* nodes, int f) {
  return sorted_face(nodes[kLocalFaceNodes[f][0]], nodes[kLocalFaceNodes[f][1]],
                     nodes[kLocalFaceNodes[f][2]]);
}

// Position of node v among a tet's four nodes, or -1.
inline int local_index(const int32_t* nodes, int32_t v) {
  for (int i = 0; i < 4; ++i)
    if (nodes[i] == v) return i;
  return -1;
}

// "(a, b, c)" with the ids shifted to index base `base`, for messages.
inline std::string face_string(const FaceKey& k, int base = 0) {
  return "(" + std::to_string(k[0] + base) + ", " + std::to_string(k[1] + base) + ", " +
         std::to_string(k[2] + base) + ")";
}

// The embedding test of a shared face: face f of tet `a` and face g of tet `b` carry the same
// three nodes. Positively oriented tets on opposite sides of the face see it with opposite
// windings (their outward normals are opposite); the same winding means both tets lie on
// the same side: they overlap ("folded").
inline bool faces_wound_oppositely(const int32_t* a, int f, const int32_t* b, int g) {
  const int32_t x = a[kLocalFaceNodes[f][0]], z = a[kLocalFaceNodes[f][2]];
  const int32_t p[3] = {b[kLocalFaceNodes[g][0]], b[kLocalFaceNodes[g][1]],
                        b[kLocalFaceNodes[g][2]]};
  for (int j = 0; j < 3; ++j)
    if (p[j] == x) return p[(j + 1) % 3] == z;  // (x, y, z) reversed is (x, z, y)
  return false;
}

// True if the two tets have the same four nodes (in any order).
inline bool same_nodes(const int32_t* a, const int32_t* b) {
  for (int i = 0; i < 4; ++i)
    if (local_index(b, a[i]) < 0) return false;
  return true;
}

// Calls run(key, codes, count) once per distinct face of the live tets, with the neighbor
// codes 4 t + f of the `count` tet faces carrying it (2 for an interior face, 1 on the hull,
// 3 or more in a non-conforming mesh). Faces are bucketed by their smallest node and each
// bucket is sorted: O(F log d) for F faces and valences d, whatever one node's valence.
template <typename Run>
void for_each_face(const TetMesh& m, Run&& run) {
  const int32_t nodes = m.node_count(), slots = m.tet_slot_count();
  std::vector<int32_t> offsets(static_cast<size_t>(nodes) + 1, 0);
  for (int32_t t = 0; t < slots; ++t)
    if (m.tet_alive(t))
      for (int f = 0; f < 4; ++f) ++offsets[face_key(m.tet(t), f)[0] + 1];
  for (int32_t v = 0; v < nodes; ++v) offsets[v + 1] += offsets[v];
  std::vector<int32_t> codes(offsets[nodes]);
  {
    std::vector<int32_t> fill(offsets.begin(), offsets.end() - 1);
    for (int32_t t = 0; t < slots; ++t)
      if (m.tet_alive(t))
        for (int f = 0; f < 4; ++f) codes[fill[face_key(m.tet(t), f)[0]]++] = 4 * t + f;
  }
  // One bucket at a time as (other two nodes packed, code), so sorting compares integers.
  std::vector<std::pair<uint64_t, int32_t>> bucket;
  std::vector<int32_t> run_codes;
  for (int32_t v = 0; v < nodes; ++v) {
    bucket.clear();
    for (int32_t i = offsets[v]; i < offsets[v + 1]; ++i) {
      const FaceKey k = face_key(m.tet(codes[i] >> 2), codes[i] & 3);
      bucket.push_back({static_cast<uint64_t>(k[1]) << 32 | static_cast<uint32_t>(k[2]), codes[i]});
    }
    std::sort(bucket.begin(), bucket.end());
    for (size_t first = 0; first < bucket.size();) {
      size_t stop = first + 1;
      while (stop < bucket.size() && bucket[stop].first == bucket[first].first) ++stop;
      run_codes.clear();
      for (size_t c = first; c < stop; ++c) run_codes.push_back(bucket[c].second);
      const FaceKey key = {v, static_cast<int32_t>(bucket[first].first >> 32),
                           static_cast<int32_t>(bucket[first].first & 0xffffffffu)};
      run(key, run_codes.data(), static_cast<int>(run_codes.size()));
      first = stop;
    }
  }
}

struct FaceKeyHash {
  size_t operator()(const FaceKey& k) const noexcept {
    uint64_t h = static_cast<uint32_t>(k[0]);
    h = h * 0x9E3779B97F4A7C15ULL ^ static_cast<uint32_t>(k[1]);
    h = h * 0x9E3779B97F4A7C15ULL ^ static_cast<uint32_t>(k[2]);
    return static_cast<size_t>(h ^ (h >> 29));
  }
};

// Face key -> neighbor code 4 * t + f of one live tet face carrying it. Built once in time
// linear in the mesh, so looking up many triangles costs nothing per node valence.
using FaceIndex = std::unordered_map<FaceKey, int32_t, FaceKeyHash>;

}  // namespace tetmesh
