// Boundary recovery (seed §2.5.3): make every prescribed surface triangle a face of a
// tetrahedralization of its nodes, without any Steiner point on the surface.
//
//  - A missing edge (a, b): the faces and edges that the open segment crosses are found by a
//    walk from the star of a; 2-3 flips of crossed faces and removals of crossed edges (3-2,
//    4-4, rings of 5+ retriangulated by dynamic programming) are applied while each one
//    strictly lowers the number of crossed faces and edges. Strictly lower means no cycle.
//  - A missing triangle whose edges exist: the mesh edges that pierce it are removed the
//    same way, while the number of piercing edges drops.
//  - Then: a Steiner point inside the mesh (the centroid of a tet the segment or the
//    triangle crosses, split in 1-4), then the flips again.
//  - Last resort (Si & Gaertner's, TetGen's order): a missing edge, or the longest edge of a
//    missing triangle, is split at its midpoint ON the surface; the pieces of the triangles
//    holding it are recovered the same way, recursively. At the end every such point is
//    suppressed (steiner_suppression.hpp): moved off the surface into the volume, with the
//    pieces around it merged, so the boundary is exactly the input triangles.
// Recovered triangles are protected from then on (no flip removes them or their edges).
// Exact predicates decide every test.
#pragma once

#include <cstdint>
#include <vector>

#include "mesh/tet_mesh.hpp"

namespace tetmesh::generation {

struct RecoveryOptions {
  int max_ring = 14;               // edge rings larger than this are not retriangulated
  int search_depth = 3;            // longest flip sequence tried when no single flip helps
  int max_cavity_tets = 256;       // largest cavity re-coned from a node of the target
  int max_steiner_per_item = 6;    // Steiner points per missing triangle
  int64_t max_steiner_total = -1;  // -1: no global bound; 0: flips only
  // Splits of surface edges (ON the surface, suppressed into the volume at the end);
  // -1: 4 per triangle left by the flips and interior points, plus 64; 0: none.
  int64_t max_surface_splits = -1;
  // Exact orientations that the floating-point filter could not decide are memoized by
  // node ids for the recoverer's lifetime (same results; off only to compare).
  bool memoize_orientations = true;
  // The crossing search tests each face once (not from both its tets) and caches the
  // target's tests by edge and node within one search (same results; off only to compare).
  bool cache_crossing_tests = true;
};

struct RecoveryStats {
  int64_t triangles = 0;
  int64_t missing_after_insertion = 0;  // triangles not faces of the mesh at the start
  int64_t recovered_by_flips = 0;       // of those, recovered with flips only
  int64_t recovered_with_steiner = 0;   // needed Steiner points
  int64_t unrecovered = 0;
  int64_t steiner_points = 0;             // interior points (also those suppression adds)
  int64_t surface_steiner_points = 0;     // edge midpoints put on the surface
  int64_t suppressed_steiner_points = 0;  // of those, moved off the surface at the end
  int64_t flips_2_3 = 0, edge_removals = 0;
  int64_t cavity_retetrahedralizations = 0;  // crossed tets re-coned from a target node
  int64_t steiner_moves = 0;  // moves that opened flat tets around Steiner points at the end
  int64_t memoized_orientations = 0;           // exact orientations the memo answered
  std::vector<int32_t> unrecovered_triangles;  // indices into tris, ascending
};

// tris: 3 mesh node ids per triangle; every node must be in the mesh (have tets). Steiner
// points are appended as nodes (TetMesh::add_nodes). The mesh stays valid throughout.
RecoveryStats recover_boundary(TetMesh& mesh, const std::vector<int32_t>& tris,
                               const RecoveryOptions& options = {});

// True if (a, b, c) is a face of the mesh (a must have tets).
bool mesh_has_face(const TetMesh& mesh, int32_t a, int32_t b, int32_t c);
bool mesh_has_edge(const TetMesh& mesh, int32_t a, int32_t b);
// The same with caller scratch for the star walk (see TetMesh::tets_around_node).
bool mesh_has_face(const TetMesh& mesh, int32_t a, int32_t b, int32_t c, std::vector<int32_t>& star,
                   std::vector<uint8_t>& visited);
bool mesh_has_edge(const TetMesh& mesh, int32_t a, int32_t b, std::vector<int32_t>& star,
                   std::vector<uint8_t>& visited);

}  // namespace tetmesh::generation
