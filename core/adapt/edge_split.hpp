// Edge split as a cavity operation: the tets around edge (a, b) are each cut in two at a new
// node m on the edge, {.., a, ..} -> {.., m, ..} with a or b replaced. Tagged faces that hold
// the edge (the boundary surface, region interfaces, declared triangles) are cut into two
// pieces that keep their tag, so the discrete surface is unchanged. The cavity is gathered
// first and checked, then applied, so a batch of edges whose cavities share no tet (an
// independent set) can be planned together and applied in any order.
#pragma once

#include <cstdint>
#include <vector>

#include "mesh/tet_mesh.hpp"

namespace tetmesh::adapt {

struct EdgeCavity {
  int32_t a = -1, b = -1;
  std::vector<int32_t> tets;  // every live tet holding a and b
  bool tagged = false;        // a tagged face holds the edge (the edge is protected)
  bool pinched = false;       // a and b both non-manifold: the ring may be incomplete
};

// Gathers the tets around (a, b) from tet t (which holds both) through the faces that hold
// the edge, across tagged faces too. `mark` is caller scratch of tet_slot_count() bytes; tets
// whose mark is nonzero are not entered and make the call return false (the edge touches a
// cavity already planned). On true, the gathered tets are marked with 1 (the caller clears).
bool gather_edge_cavity(const TetMesh& mesh, int32_t t, int32_t a, int32_t b, EdgeCavity& cavity,
                        std::vector<uint8_t>& mark, std::vector<int32_t>& marked);

// True if cutting every tet of the cavity at point p leaves all pieces positively oriented
// (exact orientation tests).
bool split_keeps_validity(const TetMesh& mesh, const EdgeCavity& cavity, const double p[3]);

// The worst WCN among the pieces of cutting the cavity at p, and among the cavity's tets
// (the pieces' parents). The caller has checked split_keeps_validity.
struct SplitShape {
  double worst_piece = 0, worst_parent = 0;
};
SplitShape split_shape(const TetMesh& mesh, const EdgeCavity& cavity, const double p[3]);
// Only split_shape's worst_piece, for callers that know the parents' worst WCN already.
double worst_split_piece(const TetMesh& mesh, const EdgeCavity& cavity, const double p[3]);

// Whether a valid split is worth making: its pieces are no worse than `flat_limit` (WCN), or
// no worse than the tets they replace. A midpoint split of a flat tet halves its height, so
// accepting it feeds a chain of ever flatter tets near the surface (issue 7, S00).
bool split_shape_acceptable(const SplitShape& shape, double flat_limit);

// Reusable buffers of split_edge.
struct SplitScratch {
  std::vector<int32_t> new_nodes, regions, slots, tagged_faces, tags;
};

// Cuts the cavity at node m (an isolated node, usually just appended at the midpoint). The
// caller has checked split_keeps_validity at m's position. Writes the new tet slots to
// scratch.slots (two per cavity tet, in cavity order: a replaced, then b replaced).
void split_edge(TetMesh& mesh, const EdgeCavity& cavity, int32_t m, SplitScratch& scratch);

}  // namespace tetmesh::adapt
