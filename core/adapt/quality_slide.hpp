// Node moves for quality: the nodes of a tet left above the quality bound are moved where
// their star's worst WCN is lower, including boundary nodes, which the local cycle's smoother
// never moves. A boundary node moves only where the discrete surface stays the same:
//  - on a flat facet (every tagged face around it in one plane, with one tag): in that plane;
//  - on a straight ridge (its tagged faces in exactly two planes, each with one tag, and its
//    two ridge edges on one line): along that line.
// Inside its link either way (every star tet stays positive), so the surface's union, its
// tags, its ridges and the region volumes are unchanged; corners, fixed and non-manifold nodes
// never move. Interior free nodes move in 3D. The tets left above 2 on a triangle with a node
// near a ridge (V05's 136-degree cap across the brick's edge) need this: no split or flip
// that keeps that node where it is gives its tets a better shape.
// A move is a compass search of the star's max WCN; it is taken only if that max falls by
// margin (relative), so the mesh's max never rises.
#pragma once

#include <cstdint>
#include <vector>

#include "mesh/tet_mesh.hpp"

namespace tetmesh::adapt {

struct QualitySlideReport {
  int64_t tried = 0;           // nodes tried
  int64_t moves = 0;           // of those, moved
  int64_t boundary_moves = 0;  // of the moves, of boundary nodes
  std::vector<int32_t> moved;  // the moved nodes, in order
};

// `flatness`: relative tolerance of "in one plane" and "on one line" (of the star's size):
// split nodes lie on their facets up to rounding.
QualitySlideReport slide_for_quality(TetMesh& mesh, const std::vector<int32_t>& bad_tets,
                                     double flatness = 1e-12, double margin = 1e-6);

}  // namespace tetmesh::adapt
