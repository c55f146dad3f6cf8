// Test support of the smoothing and topology tests: a structured box mesh with jittered
// interior nodes and its cost cache filled, and the list of all its nodes.
#pragma once

#include <cstdint>
#include <vector>

#include "mesh/mesh_builders.hpp"
#include "mesh/tet_mesh.hpp"
#include "quality/quality.hpp"
#include "quality/tet_costs.hpp"

namespace tetmesh {

// n cells a side, interior nodes jittered by up to `jitter` cells (structured_box_mesh).
inline TetMesh box_mesh_with_costs(int n, uint32_t seed, TetCosts& costs, double jitter = 0.3,
                                   TetCostFn cost_fn = quality::cost) {
  const MeshArrays a = structured_box_mesh(n, n, n, jitter, seed);
  TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
  costs.cost_fn = cost_fn;
  costs.refresh_all(m);
  return m;
}

inline std::vector<int32_t> every_node(const TetMesh& m) {
  std::vector<int32_t> nodes(static_cast<size_t>(m.node_count()));
  for (int32_t v = 0; v < m.node_count(); ++v) nodes[static_cast<size_t>(v)] = v;
  return nodes;
}

}  // namespace tetmesh
