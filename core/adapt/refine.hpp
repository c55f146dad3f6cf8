// Refinement toward a sizing field: edges with L = |e| / h(midpoint) above max_ratio are split
// at their midpoints, longest first, in passes. Each pass splits an independent set of edges
// (no two cavities share a tet, Omega_h's style, so a pass can later run in threads), then
// runs the seed's LSOI convergence cycle on the region it changed (local_cycle.hpp).
// The mesh stays valid (every tet positive), fixed nodes keep their coordinates bit for bit,
// and protected (tagged) edges are split only with split_boundary, on the discrete surface.
#pragma once

#include <cstdint>

#include "adapt/local_cycle.hpp"
#include "mesh/tet_mesh.hpp"
#include "sizing/sizing_field.hpp"

namespace tetmesh::adapt {

struct RefineOptions {
  double max_ratio = 1.4142135623730951;  // split edges with L above this
  bool split_boundary = false;            // also split edges of tagged faces (on the surface)
  int max_passes = 20;
  bool lsoi_cycle = true;  // the LSOI convergence cycle after each pass
  // The cycle over the pass's cavities and a ring around them (local_cycle.hpp), not over
  // the whole mesh (optimize with lsoi_default_options): same guarantees, work ~ the splits.
  bool local_cycle = true;
  LocalCycleOptions cycle;  // of the local cycle
  // A split whose worst piece has a WCN above this, and above the worst tet it replaces, is
  // refused (edge_split.hpp, split_shape_acceptable); infinity accepts every valid split.
  double flat_limit = 20.0;
  // Stop after this many passes in a row that reached neither a new low of the unprotected
  // long edges nor a new low of their longest L: on S08 the cycle's flips made as many long
  // edges as the splits removed, for all 20 passes (800 s). 0: never.
  int no_progress_passes = 3;
  // Stop, before a pass, when the last pass made at least 1 / stall_fraction splits and the
  // unprotected long edges changed by less than this fraction of them (up or down) with no new
  // low of their max L (refine.cpp, stalled()). 0: never. 0.1 takes S09's refinement from 75
  // to 23 s of CPU and S08's whole generation from 222 to 33 s at the same max WCN (their
  // bounds); S07's poles then end at WCN 665 after the apex stage's first pass, and its second
  // pass (apex_insertion.hpp, interior_points) brings them to the bound, 135.7418.
  double stall_fraction = 0.1;
  // ... and only when that pass's splits were fewer than this fraction of the mesh's tets: a
  // stall churns a thin layer (S06's last pass split 322 edges on ~550k tets, S09's ~1,250 on
  // 2M, S07's ~1,300 on 450k), while a pass of a small mesh still reshapes its bulk (S01: 279
  // on 10k tets; the stall stop there saved 1.5 s of CPU and left median WCN 2.28, p80 5.01
  // where the full refinement gives 2.12, 4.62). Infinity: any pass; 0: none.
  double stall_max_split_share = 0.01;
};

enum class RefineStop : int {
  kConverged = 0,   // no splittable edge above max_ratio is left
  kStalled = 1,     // a pass found long edges but could split none of them
  kPassLimit = 2,   // ran max_passes
  kNoProgress = 3,  // no_progress_passes passes in a row left as many long edges, as long
};
const char* refine_stop_name(RefineStop stop);

struct RefineReport {
  int64_t splits = 0;
  int passes = 0;
  int64_t boundary_splits = 0;  // splits of edges on tagged faces
  int64_t invalid_skipped = 0;  // planned splits dropped: a piece would not be positive
  int64_t flat_skipped = 0;     // planned splits dropped: a piece would be flat (flat_limit)
  int64_t protected_left = 0;   // at the end: long edges left because they are protected
  int64_t long_left = 0;        // at the end: all edges with L above max_ratio
  double max_ratio_before = 0;  // max L over all edges before and after
  double max_ratio_after = 0;
  double max_interior_ratio_after = 0;  // max L over the unprotected edges after
  RefineStop stop = RefineStop::kConverged;
};

// One pass, without the LSOI cycle: an independent set of the long edges is split.
struct RefinePass {
  int64_t splits = 0, boundary_splits = 0;
  int64_t long_edges = 0;            // edges above max_ratio at the start of the pass
  int64_t protected_edges = 0;       // of those, left because protected (or pinched)
  int64_t invalid = 0;               // of those, left because a piece would not be positive
  int64_t flat = 0;                  // of those, left because a piece would be flat
  double max_ratio = 0;              // max L at the start of the pass
  double max_unprotected_ratio = 0;  // max L of the long edges not protected (or pinched)
  int32_t first_node = -1;           // the midpoints are nodes [first_node, first_node + splits)
};
RefinePass refine_pass(TetMesh& mesh, const sizing::SizingField& sizing,
                       const RefineOptions& options);

// Throws Error(kInvalidArgument) for max_ratio not above 1 or max_passes < 0.
RefineReport refine_to_size(TetMesh& mesh, const sizing::SizingField& sizing,
                            const RefineOptions& options);

}  // namespace tetmesh::adapt
