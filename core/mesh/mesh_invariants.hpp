// Test support: a snapshot of what the optimizer must never change, and the comparison.
#pragma once

#include <string>
#include <vector>

#include "mesh/tet_mesh.hpp"

namespace tetmesh {

struct MeshSnapshot {
  std::vector<int32_t> boundary_tris, boundary_tags;
  std::vector<double> fixed_coordinates;  // of fixed and boundary nodes, in node order
  int32_t node_count = 0;
  double volume = 0;
  double max_cost = 0;
};

MeshSnapshot snapshot(const TetMesh& mesh, double (*cost_fn)(const double*, const double*,
                                                             const double*, const double*));

// Empty string if the mesh is valid (positive volumes, symmetric adjacency), the boundary
// triangles and tags are identical, fixed/boundary nodes bit-identical, node count equal,
// volume equal to `volume_tolerance` relative and max cost not above the snapshot's.
std::string compare_invariants(const MeshSnapshot& before, const TetMesh& after,
                               double (*cost_fn)(const double*, const double*, const double*,
                                                 const double*),
                               double volume_tolerance = 1e-12);

}  // namespace tetmesh
