// Test support of core/smoothing: a shell mesh whose inner body (the fixed surface of a hole)
// can be moved like a moving boundary.
#pragma once

#include <vector>

#include "mesh/mesh_builders.hpp"
#include "mesh/tet_mesh.hpp"

namespace tetmesh {

// A shell: the 6^3 grid with its central 2^3 cubes taken out. The hole's surface is the inner
// body (fixed nodes); the outer box is the outer wall.
inline TetMesh shell() {
  const MeshArrays g = structured_box_mesh(6, 6, 6, 0.2, 5);
  std::vector<int32_t> tets, id(g.xyz.size() / 3, -1);
  std::vector<double> xyz;
  for (size_t t = 0; t < g.tets.size() / 4; ++t) {
    double c[3] = {0, 0, 0};
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 3; ++k) c[k] += 0.25 * g.xyz[3 * g.tets[4 * t + j] + k];
    if (c[0] > 2 && c[0] < 4 && c[1] > 2 && c[1] < 4 && c[2] > 2 && c[2] < 4) continue;
    for (int j = 0; j < 4; ++j) {
      int32_t& v = id[g.tets[4 * t + j]];
      if (v < 0) {
        v = static_cast<int32_t>(xyz.size() / 3);
        for (int k = 0; k < 3; ++k) xyz.push_back(g.xyz[3 * g.tets[4 * t + j] + k]);
      }
      tets.push_back(v);
    }
  }
  TetMesh mesh = TetMesh::from_arrays(xyz, tets, {});
  std::vector<int32_t> inner;
  for (int32_t v = 0; v < mesh.node_count(); ++v) {
    const double* p = mesh.node(v);
    bool on_outer_wall = false;  // the grid's hull nodes are not jittered
    for (int k = 0; k < 3; ++k) on_outer_wall = on_outer_wall || p[k] == 0 || p[k] == 6;
    if (mesh.node_on_boundary(v) && !on_outer_wall) inner.push_back(v);
  }
  mesh.set_fixed_nodes(inner);
  return mesh;
}

}  // namespace tetmesh
