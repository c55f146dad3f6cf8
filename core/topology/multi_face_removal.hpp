// Multi-face removal (Shewchuk, "Two discrete optimization algorithms for the topological
// improvement of tetrahedral meshes"): the inverse of edge removal. Take two nodes p and q and
// a set G of triangles each "sandwiched" between them (both tets {p} + g and {q} + g exist);
// G must be a disk whose vertices all lie on its boundary polygon. Its 2|G| tets are replaced
// by the |G| + 2 tets {p, q} + e around the new edge pq, one per boundary edge e of G. The
// 2-3 flip is the case |G| = 1 and the 4-4 flip the case |G| = 2.
//
// Which G: the triangles sandwiched between p and q form a tree across the edges whose ring
// is exactly (p, x, q, y); from the face of tet t opposite p, a dynamic program over that
// tree chooses, edge by edge, between closing the edge (its tet {p, q} + e) and growing G
// across it, so as to minimize the largest cost of the new tets: the optimal G containing
// the starting face, as for the edge-removal DP over ring triangulations.
#pragma once

#include <cstdint>
#include <vector>

#include "mesh/tet_mesh.hpp"
#include "quality/tet_costs.hpp"

namespace tetmesh {

struct MultiFaceRemoval {
  double max_cost = 0;             // the largest cost of the new tets
  std::vector<int32_t> old_tets;   // 2 |G| live tets
  std::vector<int32_t> new_nodes;  // 4 per new tet, positively oriented
  // The search's scratch, kept with the result so that a caller searching many faces does
  // not allocate it each time (1.7M allocations on a 150k-tet optimize).
  std::vector<int32_t> search_path;
};

// Finds the best multi-face removal that removes local face f of tet t (a face sandwiched
// between t's apex and the apex of the neighbour across it), with G's triangles at most
// max_depth steps across edges from the starting one. Returns true and fills `out` only if every
// new tet is valid (cost < 1), the largest new cost is below `bound`, the cavity is one region with
// no boundary face inside it, and pq is not an edge yet. Faces on the boundary are never removed.
// `face_flip_costs`, when given: the costs of the tets {u, v, p, q} over face f's edges (u, v)
// in face_flip_tets' order (its tets, nodes in the same order), NaN where not computed, so
// that a search after the 2-3 flip of the same face does not compute them again.
bool find_multi_face_removal(const TetMesh& mesh, const TetCosts& costs, int32_t t, int f,
                             double bound, int max_depth, MultiFaceRemoval& out,
                             const double* face_flip_costs = nullptr);

}  // namespace tetmesh
