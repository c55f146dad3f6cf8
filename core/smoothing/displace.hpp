// Moving a boundary: applies a displacement field as far as the mesh can follow while staying
// valid (Omega_h's warp_to_limit, with untangling and smoothing in between steps).
//
// Every node moves by fraction * disp. A trial step that leaves an inverted tet after
// untangle() (the free nodes may move to make room) is halved; an accepted step is followed by
// sweeps of the guarded smoother over the free nodes, so the next step can go further.
// Fixed and boundary nodes end exactly at x + achieved * disp.
#pragma once

#include <cstdint>

#include "mesh/tet_mesh.hpp"
#include "smoothing/smoother.hpp"

namespace tetmesh {

struct DisplaceOptions {
  SmoothingOptions smoothing;  // sweeps of the guarded smoother after each accepted step
  int max_steps = 32;          // accepted or rejected trial steps, at most
  double min_fraction = 1e-3;  // a step below this fraction of the displacement ends the run
};

struct DisplaceResult {
  double achieved = 0;  // fraction of the displacement applied, in [0, 1]
  int steps = 0;        // accepted steps
  int rejected = 0;     // trial steps that were halved
};

// Throws Error(kInvalidArgument) naming the node when the displacement of a fixed or boundary
// node would carry it through a boundary triangle that does not move (all three nodes with a
// zero displacement): that is no longer the same domain. disp: 3 * node_count() finite values.
// The mesh must be untangled on entry.
DisplaceResult displace(TetMesh& mesh, const double* disp, const DisplaceOptions& options,
                        int message_base = 0);

}  // namespace tetmesh
