// Point location by a stochastic visibility walk with exact orient3d: from a hint tet, step
// through a face that separates the tet from the point, trying the faces in a random
// rotation so the walk cannot cycle forever on a non-Delaunay mesh. A walk that still has
// not arrived after a step limit (or leaves the mesh) is settled by an exact scan.
#pragma once

#include <cstdint>

#include "mesh/tet_mesh.hpp"

namespace tetmesh {

enum class Location : int {
  kInside = 0,    // strictly inside `tet`
  kOnFace = 1,    // on face `face` of `tet` (strictly inside the triangle)
  kOnEdge = 2,    // on the edge (edge_a, edge_b) of `tet` (strictly between its ends)
  kOnVertex = 3,  // equal to node `vertex`
  kOutside = 4,   // in no tet of the mesh
};

struct PointLocation {
  Location where = Location::kOutside;
  int32_t tet = -1;
  int face = -1;                     // kOnFace: local face (opposite local vertex `face`)
  int32_t edge_a = -1, edge_b = -1;  // kOnEdge: node ids
  int32_t vertex = -1;               // kOnVertex: node id
  int steps = 0;                     // tets visited by the walk
  bool scanned = false;              // the walk gave up and the exact scan answered
};

// orient3d (exact) of the tet with nodes n whose local vertex f is replaced by p: > 0 when
// p is on the inner side of face f, so joining p to that face gives a positive tet.
int side_of_face(const TetMesh& mesh, const int32_t* n, int f, const double* p);

// Classifies p against live tet t: false if some face separates them, else fills `out`.
// Exact.
bool classify_in_tet(const TetMesh& mesh, int32_t t, const double* p, PointLocation& out);

class PointLocator {
 public:
  explicit PointLocator(uint32_t seed = 0x9e3779b9u) : state_(seed ? seed : 1u) {}
  // hint: a live tet to start from (or -1: the first live slot).
  PointLocation locate(const TetMesh& mesh, const double* p, int32_t hint);

 private:
  uint32_t next() {
    state_ ^= state_ << 13;
    state_ ^= state_ >> 17;
    state_ ^= state_ << 5;
    return state_;
  }
  uint32_t state_;
};

}  // namespace tetmesh
