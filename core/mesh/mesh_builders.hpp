// Small synthetic meshes for tests and benchmarks.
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
// (Freudenthal/Kuhn), conforming and positively oriented. Interior nodes are displaced by
// up to `jitter` (fraction of the cell size, < 0.25 keeps all tets valid) with a fixed
// pseudo-random sequence from `seed`, to make a mesh worth optimizing.
MeshArrays structured_box_mesh(int nx, int ny, int nz, double jitter = 0.0, uint32_t seed = 1);

}  // namespace tetmesh
