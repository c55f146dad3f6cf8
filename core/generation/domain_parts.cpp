// Flood fill of the parts between boundary faces, and their extraction.
#include "generation/domain_parts.hpp"

namespace tetmesh::generation {

DomainParts connected_parts(const TetMesh& mesh) {
  DomainParts out;
  const int32_t slots = mesh.tet_slot_count();
  out.part_of_tet.assign(slots, -1);
  std::vector<int32_t> stack;
  for (int32_t seed = 0; seed < slots; ++seed) {
    if (!mesh.tet_alive(seed) || out.part_of_tet[seed] >= 0) continue;
    const int32_t part = out.count();
    out.first_tet.push_back(seed);
    out.part_of_tet[seed] = part;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const int32_t t = stack.back();
      stack.pop_back();
      for (int f = 0; f < 4; ++f) {
        const int32_t nb = mesh.neighbor(t, f);
        if (nb < 0 || mesh.face_is_boundary(t, f) || out.part_of_tet[nb >> 2] >= 0) continue;
        out.part_of_tet[nb >> 2] = part;
        stack.push_back(nb >> 2);
      }
    }
  }
  return out;
}

void extract_tets(const TetMesh& mesh, const std::vector<int32_t>& ref_of_tet,
                  int32_t first_kept_node, int32_t kept_count, std::vector<double>& xyz,
                  std::vector<int32_t>& tets, std::vector<int32_t>& refs,
                  std::vector<int32_t>& new_id) {
  const int32_t nodes = mesh.node_count(), slots = mesh.tet_slot_count();
  new_id.assign(nodes, -1);
  std::vector<uint8_t> used(nodes, 0);
  for (int32_t t = 0; t < slots; ++t) {
    if (!mesh.tet_alive(t) || ref_of_tet[t] == kDroppedTet) continue;
    for (int i = 0; i < 4; ++i) used[mesh.tet(t)[i]] = 1;
  }
  int32_t next = 0;
  for (int32_t v = first_kept_node; v < first_kept_node + kept_count; ++v) new_id[v] = next++;
  for (int32_t v = 0; v < nodes; ++v)
    if (used[v] && new_id[v] < 0) new_id[v] = next++;
  xyz.assign(3 * static_cast<size_t>(next), 0.0);
  for (int32_t v = 0; v < nodes; ++v)
    if (new_id[v] >= 0)
      for (int k = 0; k < 3; ++k) xyz[3 * static_cast<size_t>(new_id[v]) + k] = mesh.node(v)[k];
  tets.clear();
  refs.clear();
  for (int32_t t = 0; t < slots; ++t) {
    if (!mesh.tet_alive(t)) continue;
    const int32_t ref = ref_of_tet[t];
    if (ref == kDroppedTet) continue;
    for (int i = 0; i < 4; ++i) tets.push_back(new_id[mesh.tet(t)[i]]);
    refs.push_back(ref);
  }
}

}  // namespace tetmesh::generation
