// Simply connected nodes: four tets around an interior node merged into one.
#include "generation/simply_partitioned.hpp"

#include <vector>

#include "geometry/predicates.hpp"
#include "mesh/mesh_faces.hpp"

namespace tetmesh::generation {

int64_t remove_simply_partitioned(TetMesh& mesh) {
  int64_t removed = 0;
  std::vector<int32_t> star, slots;
  for (int32_t v = 0; v < mesh.node_count(); ++v) {
    if (!mesh.node_movable(v) || mesh.node_tet(v) < 0) continue;
    mesh.tets_around_node(v, star);
    if (star.size() != 4) continue;
    // The outer tet is the first tet with v replaced by the node opposite v's face in it:
    // that node is the fourth neighbour, found in any other tet of the star.
    const int32_t* first = mesh.tet(star[0]);
    const int lv = local_index(first, v);
    int32_t outer[4] = {first[0], first[1], first[2], first[3]};
    int32_t fourth = -1;
    for (int i = 0; i < 4 && fourth < 0; ++i) {
      const int32_t w = mesh.tet(star[1])[i];
      if (w != v && local_index(first, w) < 0) fourth = w;
    }
    if (fourth < 0) continue;
    outer[lv] = fourth;
    if (geometry::orient3d(mesh.node(outer[0]), mesh.node(outer[1]), mesh.node(outer[2]),
                           mesh.node(outer[3])) <= 0)
      continue;
    mesh.replace_tets(star.data(), 4, outer, 1, mesh.region(star[0]), kInteriorFace, slots);
    ++removed;
  }
  return removed;
}

}  // namespace tetmesh::generation
