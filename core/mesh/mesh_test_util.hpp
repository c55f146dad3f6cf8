// Test support of the core/mesh tests: the status and the message of a call that throws, and
// dead slots made on purpose.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/status.hpp"
#include "mesh/tet_mesh.hpp"

namespace tetmesh {

inline Status status_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.status();
  }
  return Status::kOk;
}

inline std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// Splits tet t at its centroid and merges the four pieces back: the mesh's tets are the same,
// but three slots are dead (on the free list) and the centroid is an isolated node.
inline void split_and_merge_back(TetMesh& m, int32_t t) {
  const int32_t* n = m.tet(t);
  const int32_t a0 = n[0], b0 = n[1], c0 = n[2], d0 = n[3];
  double centroid[3];
  for (int k = 0; k < 3; ++k)
    centroid[k] = (m.node(a0)[k] + m.node(b0)[k] + m.node(c0)[k] + m.node(d0)[k]) / 4;
  const int32_t p = m.add_nodes(centroid, 1);
  const int32_t split[16] = {p, b0, c0, d0, a0, p, c0, d0, a0, b0, p, d0, a0, b0, c0, p};
  std::vector<int32_t> slots;
  m.replace_tets(&t, 1, split, 4, m.region(t), kInteriorFace, slots);
  const std::vector<int32_t> pieces = slots;
  const int32_t merged[4] = {a0, b0, c0, d0};
  m.replace_tets(pieces.data(), 4, merged, 1, m.region(pieces[0]), kInteriorFace, slots);
}

}  // namespace tetmesh
