// The seed's octree-based pseudo-tiling (2.5.2): the points that the generator inserts into
// its 5-tet bounding box before the boundary nodes. An octree with a cubic root is refined by
// the sizing field and balanced 2:1 (octree.hpp); its points are the lower corner and the
// centre of every leaf. On a uniform region they form the body-centred cubic lattice, whose
// Delaunay tets (two adjacent cube corners and the centres of two adjacent cubes on that edge)
// have WCN 1.054.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "generation/octree.hpp"

namespace tetmesh::generation {

// True to keep point p (world coordinates), e.g. inside the domain and not too close to the
// surface. Called once per distinct point, in the output order.
using KeepFunction = std::function<bool(const double p[3])>;

struct PseudoTilingOptions {
  double margin = 0.1;  // root side = (1 + 2 margin) * largest extent of the surface's box
  OctreeOptions octree;
  // The seed emits lower corners only, so the root's three upper faces get no points. When
  // true, leaf corners lying on those faces are emitted too (then a uniform tree of n^3
  // leaves gives (n+1)^3 corners instead of n^3).
  bool close_upper_faces = false;
  // Every corner of every leaf (implies close_upper_faces): at a 2:1 transition the fine
  // leaves' corners on the coarse leaf's faces and edges (hanging corners) are emitted too.
  bool all_corners = false;
};

struct PseudoTilingStats {
  int64_t leaves = 0;
  int64_t sizing_splits = 0;   // leaves split because side > factor * h(centre)
  int64_t balance_splits = 0;  // leaves split by the 2:1 balance
  int depth = 0;               // deepest leaf level
  int64_t candidates = 0;      // distinct lattice points before the keep filter
  int64_t dropped = 0;         // points the keep filter refused
};

struct PseudoTiling {
  OctreeRoot root;
  std::vector<double> xyz;         // 3 per point, in Morton order of lattice coordinates
  std::vector<double> leaf_side;   // per point: side (world) of the leaf it is a corner or centre
                                   // of (the smallest such leaf)
  std::vector<uint8_t> is_centre;  // per point: 1 for a leaf centre, 0 for a corner
  PseudoTilingStats stats;
};

// Points of the pseudo-tiling over the cubic root around the box [lo, hi]. `keep` may be
// empty (keep everything). Throws tetmesh::Error as Octree::build does.
PseudoTiling pseudo_tiling(const double lo[3], const double hi[3], const SizingFunction& h,
                           const KeepFunction& keep, const PseudoTilingOptions& options);

// The same from a built octree (for tests and for trees built by hand).
PseudoTiling pseudo_tiling_points(const Octree& tree, const KeepFunction& keep,
                                  const PseudoTilingOptions& options);

// A keep filter: inside(p) and distance_to_surface(p) >= fraction * h(p). Points closer to
// the surface than a fraction of the local size would make slivers against the boundary
// triangles once these are recovered. `distance` must be the distance to a surface that
// bounds `inside` (the filter reuses the last measured point: any point closer to it than
// its distance is on its side, with its distance within that gap). Not thread-safe: one
// filter per thread.
KeepFunction keep_inside_away_from_surface(std::function<bool(const double p[3])> inside,
                                           std::function<double(const double p[3])> distance,
                                           SizingFunction h, double fraction);

// Morton order of 3 unsigned coordinates (x the least significant bit of each triple):
// true when a comes before b. Needs no key, so any 32-bit coordinates work.
bool morton_less(const uint32_t a[3], const uint32_t b[3]);

}  // namespace tetmesh::generation
