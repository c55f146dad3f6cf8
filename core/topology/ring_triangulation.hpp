// Triangulating the ring of an edge (a, b) that is to be removed (seed §2.2.1).
//
// The ring nodes r_0..r_{n-1} surround the edge with orient3d(a, b, r_i, r_{i+1}) > 0. Each
// triangle (r_i, r_j, r_k), i < j < k, of a triangulation of the ring polygon subtends the
// two tets (r_i, r_j, r_k, b) and (r_i, r_k, r_j, a), both positively oriented when valid.
// For a boundary edge flip the ring is open (r_0 and r_{n-1} are the apexes of the two
// boundary triangles) and the polygon is closed by the new boundary edge (r_{n-1}, r_0).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "quality/tet_costs.hpp"

namespace tetmesh {

struct RingTriangulation {
  double max_cost = 0;
  std::vector<std::array<int, 3>> triangles;  // indices into the ring, i < j < k
};

// The triangulator's buffers, kept by a caller that triangulates many rings so that each one
// does not allocate (the allocations were a few percent of an optimize run).
struct RingWorkspace {
  std::vector<double> tri_cache, best;
  std::vector<int> split;
  // tri_cache entry valid only where its stamp is the current triangulator's generation: a
  // new ring starts empty without refilling n^3 entries (that fill was 4% of an optimize run).
  std::vector<uint32_t> tri_stamp;
  uint32_t generation = 0;
  std::vector<const double*> points;      // optimal(): the ring nodes' coordinates
  uint64_t reach_from[64], reach_to[64];  // optimal(): its chords below the bound, as bits
};

class RingTriangulator {
 public:
  // xyz: mesh coordinates; ring: node ids. With a workspace, its buffers are used (and must
  // outlive the triangulator); without, the triangulator has its own.
  RingTriangulator(const double* xyz, int32_t a, int32_t b, const std::vector<int32_t>& ring,
                   TetCostFn cost, RingWorkspace* workspace = nullptr);

  // Cost of the two tets of triangle (i, j, k), i < j < k; >= 1 if either is not valid.
  double triangle_cost(int i, int j, int k);

  // Min-max triangulation by dynamic programming over the polygon (Klincsek), O(n^3).
  // Triangles whose cost reaches `bound` are not used. Returns false when no triangulation
  // stays below bound.
  bool optimal(double bound, RingTriangulation& out);

  // The seed's way: ear clipping (a node whose ear gives two valid tets is cut off), then
  // 4-4 flips of the ring triangulation while they lower the max cost of their 4 tets.
  bool ear_clip_then_swap(double tolerance, RingTriangulation& out);

  // The nodes of the 2(n-2) new tets, 4 per tet, for a triangulation.
  void tets_of(const RingTriangulation& t, std::vector<int32_t>& tet_nodes) const;

 private:
  const double* point(int32_t v) const { return xyz_ + 3 * v; }
  // The cost function's value; quality::cost inline (the same bits), as the smoother does.
  double tet_cost(const double* p0, const double* p1, const double* p2, const double* p3) const;
  // The cache entry of triangle (i, j, k), NaN when not computed for this ring.
  double& cache_entry(int i, int j, int k);
  void start_cache();  // sizes the cache and starts a generation, at its first use
  int n_;
  const double* xyz_;
  int32_t a_, b_;
  const std::vector<int32_t>& ring_;
  TetCostFn cost_;
  bool inline_cost_;  // cost_ is quality::cost
  bool cache_started_ = false;
  RingWorkspace own_;
  RingWorkspace& ws_;
  std::vector<double>& tri_cache_;  // n^3 entries, see cache_entry()
};

// The 2-3 flip of interior face f of tet t, whose neighbour across f is tet `nb`: the three
// new tets' nodes (4 a tet) into `nodes` and their worst cost into `worst`. False as soon as
// one reaches `bound` or is not valid (cost >= 1).
// `costs`, when given, receives each computed tet's cost (the others left as they are).
bool face_flip_tets(const TetMesh& mesh, TetCostFn cost, int32_t t, int f, int32_t nb, double bound,
                    int32_t nodes[12], double& worst, double* costs = nullptr);

}  // namespace tetmesh
