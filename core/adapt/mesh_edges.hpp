// The edges of a TetMesh and their lengths in units of a sizing field: L = |e| / h(midpoint),
// the measure that adaptation drives into [1/sqrt2, sqrt2].
#pragma once

#include <cstdint>
#include <vector>

#include "mesh/tet_mesh.hpp"
#include "sizing/sizing_field.hpp"

namespace tetmesh::adapt {

struct MeshEdge {
  int32_t a = -1, b = -1;  // a < b
  int32_t tet = -1;        // one live tet that holds both nodes
};

// Every edge of the live tets once, sorted by (a, b). Edges are bucketed by their smaller
// node, so the cost is O(E log d) for valences d.
std::vector<MeshEdge> unique_edges(const TetMesh& mesh);

// ratios[i] = |e_i| / h(midpoint of e_i), with the sizes evaluated in one batch.
std::vector<double> edge_ratios(const TetMesh& mesh, const std::vector<MeshEdge>& edges,
                                const sizing::SizingField& sizing);

// The midpoint of nodes a and b, where an edge split places its new node.
void edge_midpoint(const TetMesh& mesh, int32_t a, int32_t b, double out[3]);

}  // namespace tetmesh::adapt
