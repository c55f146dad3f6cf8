// Suppression of a Steiner point that boundary recovery put ON the surface (on a surface
// edge or inside a surface triangle), so that the final boundary is the input triangles.
//
// The recovered pieces around the point v cut its star into sectors (two on a closed
// 2-manifold surface: inside and outside). The pieces of each input triangle around v form
// a planar fan; without v that polygon is re-triangulated (ear clipping, exact predicates),
// which covers the same region. Each sector, bounded by its link faces and those merged
// triangles, is then re-coned from a new point moved off the surface into the sector: the
// sector's kernel holds such a point close to v, since v sees every link face strictly and
// the merged triangles lie in the planes of the pieces. The first sector keeps node v (its
// coordinates move), the others get new nodes. Exact tests decide every new tet.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "mesh/tet_mesh.hpp"

namespace tetmesh::generation {

// A recovered piece of input triangle `parent`, its nodes in the parent's orientation.
struct SurfacePiece {
  std::array<int32_t, 3> nodes;
  int32_t parent;
};

struct SuppressionResult {
  bool ok = false;
  std::vector<SurfacePiece> merged;  // the pieces that replace those holding v
  std::vector<int32_t> moved_nodes;  // v first (moved), then the new nodes
};

// around: every piece that holds v (each one a face of the mesh). On failure the mesh is
// unchanged.
SuppressionResult suppress_surface_steiner(TetMesh& mesh, int32_t v,
                                           const std::vector<SurfacePiece>& around);

// Moves each of `nodes` (interior nodes: the recovery's Steiner points once suppressed) towards
// the centroid of its link while that lowers the worst WCN of its star, for `rounds` rounds.
// Suppression puts a point close to where it was on the surface, and an interior Steiner point
// goes into a tet the missing triangle crosses, so both are often a hair off the surface (1e-7
// on S00), in flat tets that the optimizer's smoothing steps, scaled by the inradius, cannot
// open and that refinement would split ever flatter.
// Every tet stays positive; returns how many moves were made.
int64_t spread_steiner_points(TetMesh& mesh, const std::vector<int32_t>& nodes, int rounds = 40);

}  // namespace tetmesh::generation
