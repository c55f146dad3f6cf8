// Interior points at the best apexes of boundary faces whose tet is far above that face's own
// bound (quality::best_apex_wcn). A structured strip of boundary triangles (S04's bullet: 3:1
// right triangles) shares one interior node between several faces, which the optimizer can
// only place at a compromise: every tet over the strip ends at the same WCN (2.1385 against
// the face bound 1.6094). A new node at the face's best apex gives that face a tet of its own.
//
// Each point is inserted by Bowyer-Watson (boundary faces stay: they are protected), followed
// by the local convergence cycle around it; the try is kept only if no more tets are above
// the target and the list of their costs, worst first, gets lexicographically smaller (a lower
// max, or the same max and a lower second worst, ...; fewer tets above is smaller too), or
// a worst tet of the mesh gives way to tets all lower by count_rise_min_drop of its WCN, else
// the mesh goes back to what it was. (Without the count rule S06 kept 87 points that lowered its
// max by 3e-4 and left 4,426 tets above WCN 2 where there were 4,061.) Last, when points were kept,
// the local cycle runs at every tet still above the target, kept by the same rule. So the surface,
// the fixed and boundary nodes are unchanged, the max cost does not rise, and no tet is inverted.
// A second pass gives every bad tet other points, inserted by a cone (interior_points below).
//
// Where the max stays above the surface's bound, the bound is per triangle, and a boundary edge
// between two coplanar needle triangles needs more: its ring of tets holds both triangles'
// tets and the tets between their apexes, all with that long edge. Minimizing the ring's max
// over its apexes (Nelder-Mead, restarts) gives, with 0/1/2/3 tets between: S01's edge of
// 31.9 under triangles of bounds 67.0038 and 67.0035: 68.057/67.00907/67.0447/67.0842 (numerical
// minima, not certified), so S01's max of 67.00911 is 6.7e-7 above that ring's (the needle tets'
// apexes exactly at their best apexes would raise the tet between them to 96.68). S06's fin tip, a
// strip of 0.16 x 0.0167 triangles of bound 4.0685: 4.1466/4.0749/4.1276 on its diagonals, 4.0746
// on the others (its max 4.2957; the best apexes are inside the domain, no surface between).
#pragma once

#include <cstdint>

#include "adapt/local_cycle.hpp"
#include "mesh/tet_mesh.hpp"

namespace tetmesh::generation {

struct ApexInsertionOptions {
  double target_wcn = 2.0;  // tets with a boundary face above this WCN are tried
  // Only where the face's best apex is below this fraction of the tet's WCN: the rest are
  // near their bound already.
  double bound_fraction = 0.9;
  int max_tries = 400;  // worst first
  // Stop after this many tries in a row that were undone (S00: 169 tries, none kept; S07's
  // 550k tets: 24 undone tries took 18 s).
  int max_failures_in_a_row = 12;
  // A try that leaves more tets above the target is kept too when it replaces a worst tet of
  // the mesh and every tet it makes is below that one by at least this fraction of its WCN. Over a
  // fan of needle triangles (S07's poles: 0.026 x 0.0007) every interior point adds tets above WCN
  // 2, so the count rule alone keeps no point there; the fraction keeps out the tries that buy a
  // sliver of the max with hundreds of bad tets (S06, below). 0: the count rule only.
  double count_rise_min_drop = 0.05;
  adapt::LocalCycleOptions cycle;
  // Take back a try by copies of the whole mesh and costs and rescan every tet (O(mesh) a
  // try), instead of by the mesh's undo log and the tets the try touched: the same decisions,
  // kept as the reference the tests compare with. The log's tries run the cycle on one thread.
  // (The log: S09's 364 tries on 2.3M tets 16.6 -> 4.2 s CPU, S08's 400 on 0.7M 16.6 -> 12.8,
  // the same output meshes byte for byte.)
  bool undo_by_copy = false;
  // Then, while the max is above the surface's bound (quality::surface_wcn_bound), a second
  // pass over the worst tets of the mesh (ties of the max), boundary face or not, with the points
  // of interior_candidate_points (its faces' best apexes on both sides, its circumcentre, its
  // longest edge's midpoint), each inserted by a cone over a cavity around the tet
  // (insert_by_cone), with the same keep-or-roll-back rule and budget; its stop counts tets,
  // not points. While that pass keeps a point, both passes run again (a fixed worst tet lets the
  // next worst, often a boundary one, be tried), up to max_rounds rounds. Why: with the
  // refinement's stall stop (refine.hpp) S07's worst tet, WCN 665, has no boundary face, so
  // the first pass has nothing for it and stops on its 12 failures; the next, 614, has two
  // faces on the cavity sphere and all four nodes on it, so its circumsphere is about that
  // sphere and no point of the domain takes it by Bowyer-Watson. With this pass S07 ends at
  // its bound, 135.7418 (on the 500k tets the stage without it left at 665.1: 4 rounds, 16 of
  // 20 second-pass points kept, 3.5 s of CPU).
  bool interior_points = true;
  int max_points_per_tet = 10;  // of a tet in the second pass, tried until one is kept
  int max_rounds = 4;
  int max_cavity_tets = 64;  // of a second-pass point's cone (insert_by_cone)
};

struct ApexInsertionReport {
  int64_t candidates = 0;  // first passes: tets above the target with a boundary face (all rounds)
  int64_t not_inserted = 0;         // apexes Bowyer-Watson refused (outside, flat, duplicate)
  int64_t tried = 0;                // points inserted and cycled
  int64_t kept = 0;                 // tries kept (a lexicographically better list of bad tets)
  int64_t interior_candidates = 0;  // the second passes' tets (all rounds)
  int64_t interior_tried = 0, interior_kept = 0;  // their points (also in tried and kept)
  int rounds = 0;
  bool cleanup_kept = false;  // the final local cycle at the tets left above the target, kept
  int64_t above_before = 0, above_after = 0;  // tets above target_wcn
  double max_wcn_before = 0, max_wcn_after = 0;
};

ApexInsertionReport insert_boundary_apexes(TetMesh& mesh, const ApexInsertionOptions& options = {});

}  // namespace tetmesh::generation
