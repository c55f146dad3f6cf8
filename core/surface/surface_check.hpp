// Validation of a closed triangle surface before meshing, and its sharp features.
//
// check_surface throws Error(Status::kInvalidMesh) with a message that names the offending
// triangles, edges or nodes (the first few, plus the count) when the surface is not fit to
// be meshed: non-finite or absurd coordinates, a flat bounding box, fewer than 4
// triangles, node ids out of range, degenerate triangles (a repeated node, or three
// collinear nodes, decided exactly), open or non-manifold edges, non-manifold vertices (a
// fan that is not one disk), inconsistent orientation (an edge used twice in the same
// direction), or self-intersections (Embree candidates, exact tests). It never crashes on
// bad input and never accepts one of these silently.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "io/mesh_io.hpp"

namespace tetmesh::surface {

struct CheckOptions {
  int index_base = 0;               // node and triangle ids in messages start here
  bool self_intersections = true;   // the (costlier) Embree + exact intersection check
  double feature_angle_deg = 30.0;  // ridge: normals of the two sides differ by more
  size_t max_listed = 5;            // offenders named per kind of defect
  // false: a multi-region surface (a PLC) is accepted: edges may join more than two
  // triangles (an interface between regions; those edges become ridges), and the vertex-fan
  // and orientation checks are skipped. Every edge must still join two triangles or more.
  bool manifold = true;
};

// What a valid surface is made of. Node and triangle ids are 0-based.
struct SurfaceInfo {
  int32_t shells = 0;                          // connected components (through edges)
  std::vector<int32_t> shell_of_triangle;      // per triangle
  std::vector<double> shell_volume;            // signed enclosed volume: > 0 for outward normals
                                               // (meaningful when manifold)
  std::vector<std::array<int32_t, 2>> ridges;  // sharp or tag-boundary edges (lo, hi node)
  std::vector<int32_t> corners;                // nodes where ridges end, meet or turn sharply
};

// Largest accepted |coordinate|: beyond it, products in the predicates of other tools
// overflow (TetGen's among them).
constexpr double kMaxAbsCoordinate = 1e100;

SurfaceInfo check_surface(const io::SurfaceData& surface, const CheckOptions& options = {});

}  // namespace tetmesh::surface
