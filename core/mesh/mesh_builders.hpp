// Small synthetic meshes for the engine's unit tests (built into tetmesh_unit_tests only).
#pragma once

#include <cstdint>
#include <vector>

namespace tetmesh {

struct MeshArrays {
  std::vector<double> xyz;
  std::vector<int32_t> tets;
  std::vector<int32_t> tet_refs;
};

// An nx × ny × nz grid of unit cubes, each split into 6 tets around its main diagonal
// (Freudenthal/Kuhn), conforming and positively oriented: tests/grid_mesh.h, the generator the
// C tests use too. Interior nodes are displaced by up to `jitter` (fraction of the cell size,
// < 0.25 keeps all tets valid; above, the first seed from `seed` on that keeps them valid is
// used) with a fixed pseudo-random sequence.
MeshArrays structured_box_mesh(int nx, int ny, int nz, double jitter = 0.0, uint32_t seed = 1);

}  // namespace tetmesh
