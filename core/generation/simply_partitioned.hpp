// Removal of simply partitioned tets (seed §2.5.4, Fig. 2.13): an interior node with exactly
// four tets (four neighbours) is dropped and its four tets become the one tet of its
// neighbours. The node is left isolated (no tet); callers compact the nodes afterwards.
#pragma once

#include <cstdint>

#include "mesh/tet_mesh.hpp"

namespace tetmesh::generation {

// Returns the number of nodes removed. Boundary and fixed nodes are never removed.
int64_t remove_simply_partitioned(TetMesh& mesh);

}  // namespace tetmesh::generation
