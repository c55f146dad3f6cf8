#include "adapt/mesh_edges.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace tetmesh::adapt {

std::vector<MeshEdge> unique_edges(const TetMesh& mesh) {
  const int32_t nodes = mesh.node_count(), slots = mesh.tet_slot_count();
  std::vector<int32_t> offsets(static_cast<size_t>(nodes) + 1, 0);
  for (int32_t t = 0; t < slots; ++t) {
    if (!mesh.tet_alive(t)) continue;
    const int32_t* n = mesh.tet(t);
    for (const auto& e : kLocalEdgeNodes) ++offsets[std::min(n[e[0]], n[e[1]]) + 1];
  }
  for (int32_t v = 0; v < nodes; ++v) offsets[v + 1] += offsets[v];
  // (other node, tet) per edge occurrence, bucketed by the smaller node.
  std::vector<std::pair<int32_t, int32_t>> other(static_cast<size_t>(offsets[nodes]));
  {
    std::vector<int32_t> fill(offsets.begin(), offsets.end() - 1);
    for (int32_t t = 0; t < slots; ++t) {
      if (!mesh.tet_alive(t)) continue;
      const int32_t* n = mesh.tet(t);
      for (const auto& e : kLocalEdgeNodes) {
        const int32_t a = std::min(n[e[0]], n[e[1]]), b = std::max(n[e[0]], n[e[1]]);
        other[fill[a]++] = {b, t};
      }
    }
  }
  // A bucket holds each edge about five times, in increasing tet order: keep the first
  // occurrence of each other node (its smallest tet) with a stamp, then sort the few left.
  std::vector<MeshEdge> edges;
  edges.reserve(other.size() / 4);
  std::vector<int32_t> seen(static_cast<size_t>(nodes), -1);  // seen[b] == v: (v, b) kept
  std::vector<std::pair<int32_t, int32_t>> firsts;
  for (int32_t v = 0; v < nodes; ++v) {
    firsts.clear();
    for (int32_t k = offsets[v]; k < offsets[v + 1]; ++k)
      if (seen[other[k].first] != v) {
        seen[other[k].first] = v;
        firsts.push_back(other[k]);
      }
    std::sort(firsts.begin(), firsts.end());
    for (const auto& f : firsts) edges.push_back({v, f.first, f.second});
  }
  return edges;
}

void edge_midpoint(const TetMesh& mesh, int32_t a, int32_t b, double out[3]) {
  const double *p = mesh.node(a), *q = mesh.node(b);
  for (int k = 0; k < 3; ++k) out[k] = 0.5 * (p[k] + q[k]);
}

std::vector<double> edge_ratios(const TetMesh& mesh, const std::vector<MeshEdge>& edges,
                                const sizing::SizingField& sizing) {
  std::vector<double> mid(3 * edges.size()), h(edges.size()), ratios(edges.size());
  for (size_t i = 0; i < edges.size(); ++i)
    edge_midpoint(mesh, edges[i].a, edges[i].b, &mid[3 * i]);
  sizing.evaluate(edges.size(), mid.data(), h.data());
  for (size_t i = 0; i < edges.size(); ++i) {
    const double *p = mesh.node(edges[i].a), *q = mesh.node(edges[i].b);
    const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
    ratios[i] = std::sqrt(dx * dx + dy * dy + dz * dz) / h[i];
  }
  return ratios;
}

}  // namespace tetmesh::adapt
