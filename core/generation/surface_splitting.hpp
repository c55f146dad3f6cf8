// Boundary recovery's last resort (Si & Gaertner's, TetGen's order): a missing edge, or the
// longest edge of a missing triangle, is split ON the surface, where a mesh edge crosses it
// in its plane or at its midpoint; the pieces of the triangles holding it are recovered by
// flips, recursively. Every such point is then suppressed (steiner_suppression.hpp), so the
// boundary is exactly the input triangles. Internal to boundary_recovery.cpp.
#pragma once

#include <cstdint>
#include <vector>

#include "generation/boundary_recovery.hpp"
#include "generation/recovery_flips.hpp"
#include "mesh/tet_mesh.hpp"

namespace tetmesh::generation::recovery {

// Tries the triangles `pending` (indices into tris) by surface splits, then suppresses
// every point put on the surface; records its counts in rec.stats.
void recover_by_surface_splits(Recoverer& rec, TetMesh& mesh, const std::vector<int32_t>& tris,
                               const std::vector<int32_t>& pending, const RecoveryOptions& options);

}  // namespace tetmesh::generation::recovery
