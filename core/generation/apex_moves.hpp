// Moves the interior apex of a boundary tet towards its boundary face's best apex
// (quality::best_apex_wcn), when the node's star gets a lower max WCN.
//
// Why: on a needle triangle (S00: 3.0 by 0.13, S01: 32 by 0.44) a tet's WCN hardly changes
// over a long way (S01: 67.42 at 0.56 from the best apex, 67.00 there), so the optimizer,
// which stops when a move gains little, leaves the worst tet above the surface's own bound
// (quality::surface_wcn_bound) while the straight move to the best apex reaches it.
// The apex insertion stage does not try such tets either: they are within 0.9 of their bound.
//
// Each move is a line search from the node to the best apex (the whole way, then halves);
// the first position whose star's max cost is lower than the star's max now is kept, with
// every star tet positive in exact arithmetic. So the mesh's max cost never rises, the
// boundary, fixed and boundary nodes are unchanged, and the connectivity is the same.
#pragma once

#include <cstdint>

#include "mesh/tet_mesh.hpp"
#include "quality/tet_costs.hpp"

namespace tetmesh::generation {

struct ApexMoveOptions {
  double target_wcn = 2.0;  // tets above this WCN with one boundary face are tried
  int rounds = 8;           // passes over those tets, worst first; a pass without a move stops
  int halvings = 10;        // line search steps: 1, 1/2, ..., 2^-halvings of the way
};

struct ApexMoveReport {
  int64_t candidates = 0;  // tets tried in the first round
  int64_t moves = 0;       // kept moves over all rounds
  int rounds = 0;          // rounds run
  double max_wcn_before = 0, max_wcn_after = 0;
};

// costs: costs.cost_fn set and costs.cost current for every live tet; kept current.
ApexMoveReport move_apexes_to_best(TetMesh& mesh, TetCosts& costs,
                                   const ApexMoveOptions& options = {});

}  // namespace tetmesh::generation
