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
// every star tet positive in exact arithmetic. Where the worst tet shares the max with its
// neighbours (a plateau: S01's needle tets on triangles 968 and 969 and the tet between
// their two apexes, or interior tets the optimizer raised to the max), the tied tets'
// movable nodes are moved by Nelder-Mead on their stars' max cost, one by one, then
// together. So the mesh's max cost never rises, the boundary, fixed and boundary nodes are
// unchanged, and the connectivity is the same.
#pragma once

#include <cstdint>

#include "mesh/tet_mesh.hpp"
#include "quality/tet_costs.hpp"

namespace tetmesh::generation {

struct ApexMoveOptions {
  double target_wcn = 2.0;  // tets above this WCN with one boundary face are tried
  // Only tets within this fraction of the mesh's max WCN: a move lets the other tets of the
  // star rise to the star's max, so moves far below the max cost the distribution (S00
  // without the band: median 1.429 -> 1.459, p80 2.48 -> 2.73) and give the max nothing.
  double band = 0.01;
  // A move is kept when it lowers its star's max WCN by at least this fraction: at a tet
  // already at its face's bound (S02's 2.592518) Nelder-Mead finds gains of rounding size,
  // and moves for those only change the rest of the mesh.
  double min_gain = 1e-6;
  int rounds = 8;     // passes over those tets, worst first; a pass without a move stops
  int halvings = 10;  // line search steps: 1, 1/2, ..., 2^-halvings of the way
  // Then up to this many passes over the worst tet's plateau: its movable nodes and those of
  // the tets sharing a node with it whose cost is within plateau_tie (relative, in WCN) of
  // its own, moved by Nelder-Mead on their stars' max cost one by one, then together when
  // they are at most max_joint_nodes. A pass that moves nothing stops.
  int joint_moves = 8;
  double plateau_tie = 1e-4;
  int max_joint_nodes = 4;
  // Refuse a move that makes a dihedral angle smaller than the mesh's smallest. Off: on S00
  // the move that takes the max to the bound (50.4843 -> 50.4592) turns a neighbour of the
  // needle tet from 1.530 to 1.370 degrees, and with this on that move is not made.
  bool keep_min_dihedral = false;
};

struct ApexMoveReport {
  int64_t candidates = 0;   // tets tried in the first round
  int64_t moves = 0;        // kept moves over all rounds
  int64_t joint_moves = 0;  // kept Nelder-Mead moves of the worst tet's plateau
  int rounds = 0;           // rounds run
  double max_wcn_before = 0, max_wcn_after = 0;
};

// costs: costs.cost_fn set and costs.cost current for every live tet; kept current.
ApexMoveReport move_apexes_to_best(TetMesh& mesh, TetCosts& costs,
                                   const ApexMoveOptions& options = {});

}  // namespace tetmesh::generation
