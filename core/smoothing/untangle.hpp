// Untangling: moves the free nodes (not fixed, not on the boundary) of a mesh with inverted
// tets until every tet is positive, as the first stage of tetmesh::optimize.
//
// Two stages. First the seed's guarded smoother (smoother.hpp) on every node of an inverted
// tet: the seed's cost ranks inverted tets (c_W = 1 - J for J <= 0), so a move that lowers a
// star's worst cost pulls its worst inverted tet back. When that stalls (a sweep leaves as
// many inverted tets as before), Knupp's untangling function (P. Knupp, "Hexahedral and
// tetrahedral mesh untangling", Eng. Comput. 17, 2001):
//     f(x) = sum over the tets t of the node's star of |alpha_t(x) - beta| - (alpha_t(x) - beta)
// with alpha_t six times the signed volume and beta > 0 a small target volume. With the other
// nodes held, alpha_t is affine in the node's position x, so f is convex and piecewise linear:
// its minimum (f = 0 when the star can be untangled at all) is found by subgradient steps with
// a line search, node after node (Gauss-Seidel). A move is kept only if it lowers f.
#pragma once

#include <cstdint>

#include "mesh/tet_mesh.hpp"

namespace tetmesh {

struct UntangleOptions {
  int seed_sweeps = 3;    // sweeps of the seed smoother while they reduce the inverted count
  int knupp_sweeps = 60;  // sweeps of Knupp's function, at most
  double beta = 0.05;     // target volume as a fraction of the mean |volume| of the star
};

struct UntangleStats {
  int64_t initial_inverted = 0, final_inverted = 0;
  int64_t seed_moves = 0, knupp_moves = 0;
  int sweeps = 0;
};

// Never moves fixed or boundary nodes; changes coordinates only.
UntangleStats untangle(TetMesh& mesh, const UntangleOptions& options = {});

}  // namespace tetmesh
