// Edge collapse as a cavity operation: node a is merged into node b, the tets around edge
// (a, b) disappear and the other tets around a get b in its place. A collapse is taken only
// when
//  - every new tet is positively oriented (exact test) and its WCN is no worse than
//    max(max_wcn, the worst WCN of the old stars),
//  - no new edge (b, x) is longer than max_ratio in units of the size,
//  - the link condition holds (no face or edge would be doubled),
//  - a is not fixed and no tet holding a fixed node is removed,
//  - on the boundary: a and b are on the surface and (a, b) is a surface edge; a is not a
//    corner; a ridge node moves only along its ridge; the new surface triangles keep their
//    tags, stay within hausd of the removed node and do not turn by more than the ridge angle.
// With relocate, an interior edge of two free nodes may instead collapse to its midpoint
// (b moves there; its whole star is then checked), whichever of the two is better.
// A pass collapses an independent set of short edges (shortest first): the stars of a and b
// of one collapse share no tet with another's, so the set could be applied in threads.
#pragma once

#include <cstdint>
#include <vector>

#include "adapt/mesh_edges.hpp"
#include "mesh/tet_mesh.hpp"
#include "sizing/sizing_field.hpp"

namespace tetmesh::adapt {

struct CollapseOptions {
  double min_ratio = 0.7071067811865476;  // collapse edges with L below this
  double max_ratio = 1.4142135623730951;  // no new edge may be longer than this
  double max_wcn = 2.0;                   // quality bound of the new tets
  bool collapse_boundary = true;          // allow collapses on the surface
  double hausd = 0.0;                     // Hausdorff tolerance (absolute); 0: planar only
  double ridge_angle_deg = 45.0;          // dihedral angle above which a surface edge is a ridge
  // Interior collapses may also put the surviving node at the edge's midpoint (when it is
  // free): taken when that makes the new star better than keeping it where it is.
  bool relocate = true;
};

struct CollapseReport {
  int64_t short_edges = 0;  // edges with L below min_ratio at the start of the pass
  int64_t collapses = 0;
  int64_t boundary_collapses = 0;
  int64_t relocated = 0;  // of the collapses, those that moved the surviving node
  int64_t conflicts = 0;  // short edges left for the next pass: a neighbor was collapsed
  int64_t rejected = 0;   // short edges neither of whose directions passes the checks
  // Of those, by the check that failed: topology (fixed, non-manifold, link), quality
  // (inverted or WCN above the bound), length (a new edge too long), surface (hausd, ridges).
  int64_t rejected_by[4] = {0, 0, 0, 0};
  // The short edges left (conflicts and rejections, both nodes alive): a later round retries
  // them without rebuilding the whole edge list.
  std::vector<MeshEdge> left;
  // Per edge of `left`: the reason (a rejected_by index) it was rejected with, if no collapse
  // touched the stars of its nodes since it was checked (the checks would give the same
  // verdict), else -1 (a conflict, or its stars changed: check it again).
  std::vector<int8_t> left_settled;
  // The surviving node of each collapse, in order (a later collapse of the same pass may
  // remove one): the new tets are in their stars, where a local cycle should look.
  std::vector<int32_t> survivors;
};

// One pass. Removed nodes stay in the mesh as isolated nodes (node_tet == -1); see
// TetMesh::drop_isolated_nodes.
CollapseReport collapse_pass(TetMesh& mesh, const sizing::SizingField& sizing,
                             const CollapseOptions& options);
// The same over the given candidate edges only (their ratios are re-evaluated; edges with a
// removed node are skipped), e.g. a previous round's CollapseReport::left. With `settled`
// (that round's left_settled, one per candidate), a settled edge whose nodes' stars no
// collapse of this round has touched yet is counted as rejected again without its checks:
// the same result, without the repeated checks of the edges that no round can collapse.
CollapseReport collapse_candidates(TetMesh& mesh, const sizing::SizingField& sizing,
                                   const CollapseOptions& options,
                                   const std::vector<MeshEdge>& candidates,
                                   const std::vector<int8_t>* settled = nullptr);
// Collapses for quality, not length: for each given tet (worst first, an independent set),
// the collapse of one of its edges, of any length, in the direction whose new tets are best,
// taken only if every new tet's WCN is at most the tet's minus margin (the tet is removed: it
// holds the edge). All other checks as above (no new edge above max_ratio, link, surface). For
// tets a pass leaves above the quality bound, e.g. on needle or cap surface triangles.
// short_edges counts the tets tried; rejected those none of whose edges passes.
CollapseReport collapse_for_quality(TetMesh& mesh, const sizing::SizingField& sizing,
                                    const CollapseOptions& options,
                                    const std::vector<int32_t>& bad_tets, double margin = 1e-3);

}  // namespace tetmesh::adapt
