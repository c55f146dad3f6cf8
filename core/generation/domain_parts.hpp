// The connected parts of a mesh between its boundary faces (seed §2.5.5, removal of the tets
// outside the domain): flood fill across faces that are not boundary faces, so each part is
// a region bounded by recovered surface triangles and the hull.
#pragma once

#include <cstdint>
#include <vector>

#include "mesh/tet_mesh.hpp"

namespace tetmesh::generation {

struct DomainParts {
  std::vector<int32_t> part_of_tet;  // per tet slot; -1 for dead slots
  std::vector<int32_t> first_tet;    // per part: its lowest live slot
  int32_t count() const { return static_cast<int32_t>(first_tet.size()); }
};

DomainParts connected_parts(const TetMesh& mesh);

inline constexpr int32_t kDroppedTet = INT32_MIN;

// The mesh restricted to the tet slots with ref_of_tet[slot] != kDroppedTet (that ref becomes
// the tet ref), as 0-based arrays. Nodes [first_kept_node, first_kept_node + kept_count)
// come first in their order (they are kept even when no tet uses them), then every other
// used node in id order. Writes the new id of every mesh node (-1 if dropped) to new_id.
void extract_tets(const TetMesh& mesh, const std::vector<int32_t>& ref_of_tet,
                  int32_t first_kept_node, int32_t kept_count, std::vector<double>& xyz,
                  std::vector<int32_t>& tets, std::vector<int32_t>& refs,
                  std::vector<int32_t>& new_id);

}  // namespace tetmesh::generation
