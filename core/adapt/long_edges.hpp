// The long edges of a mesh (L = |e| / h(midpoint) above a bound), kept current across
// refinement passes. A pass changes the mesh only around the nodes it touched (split cavities,
// flipped tets, moved nodes), so after it only the edges at those nodes are measured again:
// every other edge keeps its endpoints, its tets and so its L. The set is the one a full scan
// (unique_edges + edge_ratios) gives, in the same order, with the same tet per edge.
#pragma once

#include <cstdint>
#include <vector>

#include "mesh/tet_mesh.hpp"
#include "sizing/sizing_field.hpp"

namespace tetmesh::adapt {

struct LongEdge {
  int32_t a = -1, b = -1;  // a < b
  int32_t tet = -1;        // the smallest live tet slot that holds both (as unique_edges)
  double ratio = 0;        // L
};

class LongEdgeSet {
 public:
  // rebuild_fraction: update() measures everything again when more than this fraction of the
  // nodes are touched (one scan of the tets is cheaper than that many star walks).
  explicit LongEdgeSet(double max_ratio, double rebuild_fraction = 0.25)
      : max_ratio_(max_ratio), rebuild_fraction_(rebuild_fraction) {}

  // Measures every edge of the mesh. Returns the max L over all of them.
  double rebuild(const TetMesh& mesh, const sizing::SizingField& sizing);

  // Measures again the edges at `touched` (nodes whose position or star changed since the last
  // rebuild or update; repeats and dead nodes are allowed). Every edge that appeared, vanished,
  // or had an endpoint move must have a touched endpoint. Falls back to rebuild() when a
  // touched node is non-manifold (its star walk may not reach all its tets), and when more
  // than rebuild_fraction of the nodes are touched.
  void update(const TetMesh& mesh, const sizing::SizingField& sizing,
              const std::vector<int32_t>& touched);

  // The edges above max_ratio, longest first, ties by (a, b): a full scan's order.
  const std::vector<LongEdge>& edges() const { return edges_; }
  int64_t rebuilds() const { return rebuilds_; }

 private:
  void sort_edges();

  double max_ratio_, rebuild_fraction_;
  std::vector<LongEdge> edges_, fresh_;
  std::vector<uint8_t> dirty_, visited_;
  std::vector<int32_t> dirty_nodes_, star_;
  std::vector<int32_t> others_;        // the other nodes of a node's edges
  std::vector<int32_t> smallest_tet_;  // per node: -1, or the smallest tet seen with it
  std::vector<double> mid_, h_;
  int64_t rebuilds_ = 0;
};

}  // namespace tetmesh::adapt
