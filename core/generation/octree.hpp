// Linear octree with a cubic root for the seed's octree pseudo-tiling (seed 2.5.2): leaves
// sized by a sizing field h(x) (target edge length), regularized (a split makes all 8 children)
// and balanced 2:1 across faces, edges and corners. Nodes live in one flat array; the 8
// children of a node are consecutive, so a node is 24 bytes and no pointers are stored.
//
// Coordinates are integers on the finest lattice: a node at level l has lower corner (x, y, z)
// and side 2^(max_depth - l) lattice units; the root (level 0) spans [0, 2^max_depth)^3.
// Child k of a node has offset (k & 1, k >> 1 & 1, k >> 2 & 1) half sides, so a depth-first
// walk visits leaves in Morton order of their lower corners (x the least significant bit).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

namespace tetmesh::generation {

// Target edge length at a point p (world coordinates). Must be > 0 (may be +infinity).
using SizingFunction = std::function<double(const double p[3])>;

// The seed's pseudo-tiling edges (BCC lattice: corners and centres of leaves of side s) are
// s (corner-corner, centre-centre) and s*sqrt(3)/2 (corner-centre); the root mean square edge
// of the BCC tet is sqrt(5/6) s. A leaf is split while s > kBccLeafSizeFactor * h(centre),
// so that every uniform region has RMS tiling edge <= h, and > h/2 where the sizing split it.
constexpr double kBccLeafSizeFactor = 1.0954451150103321;  // sqrt(6/5)

struct OctreeRoot {
  double origin[3] = {0, 0, 0};  // lower corner (world)
  double side = 1;               // cube side (world)
};

// The seed's fix for its ONERA M6 defect (3.4.3): a cubic root, centred on the box [lo, hi],
// of side (1 + 2 margin) * (largest extent), so that every leaf is a cube. A box with zero
// extent gets side 1 (times 1 + 2 margin).
OctreeRoot cubic_root(const double lo[3], const double hi[3], double margin);

// True when the closed box [lo, hi] (world) holds no part of the domain: entirely outside it
// and crossed by no surface triangle (e.g. the inside of a solid body). Optional.
using BoxFunction = std::function<bool(const double lo[3], const double hi[3])>;

struct OctreeOptions {
  int max_depth = 20;                            // 1..Octree::kMaxDepth
  double leaf_size_factor = kBccLeafSizeFactor;  // split while side > factor * h(centre)
  // Refuse trees larger than this: 2^24 leaves are ~0.5 GB of nodes and ~30M points,
  // beyond any mesh within 500 bytes a tet of this machine's memory (2^27 was 4 GB).
  int64_t max_leaves = int64_t(1) << 24;
  // Leaves for which this returns true are not split by the sizing (only by the balance):
  // their points are dropped by the keep filter anyway, so refining them is wasted work.
  BoxFunction outside_domain;
};

class Octree {
 public:
  static constexpr int kMaxDepth = 30;  // doubled lattice coordinates (centres) fit 32 bits

  enum class Origin : uint8_t { kRoot, kSizing, kBalance };  // why the parent was split

  struct Node {
    uint32_t x, y, z;     // lower corner, finest-lattice units
    int32_t first_child;  // -1 for a leaf; else the index of child 0 of 8 consecutive
    int32_t parent;       // -1 for the root
    uint8_t level;        // 0 for the root
    Origin origin;
  };

  // The root alone. Throws tetmesh::Error (kInvalidArgument) for a bad root or depth.
  Octree(const OctreeRoot& root, int max_depth);

  // Refine by sizing, then balance, and repeat until every leaf satisfies both (a balance
  // split makes children that the sizing may want smaller still). Throws tetmesh::Error:
  // kInvalidArgument when h is NaN or <= 0 somewhere, kOutOfMemory past max_leaves.
  static Octree build(const OctreeRoot& root, const SizingFunction& h,
                      const OctreeOptions& options);

  // Splits the leaf `node` into 8 children (regularization holds by construction).
  void split(int32_t node, Origin origin);

  // Splits leaves (all current leaves, or those in `worklist`) while side > factor * h(centre)
  // and level < max_depth. Returns the number of splits.
  // Leaves with outside_domain(box) true are not split (when the function is given).
  int64_t refine(const SizingFunction& h, double factor, int64_t max_leaves,
                 const BoxFunction& outside_domain = {});
  int64_t refine(const SizingFunction& h, double factor, int64_t max_leaves,
                 const BoxFunction& outside_domain, std::vector<int32_t> worklist);

  // 2:1 balance over the 26 neighbours (faces, edges and corners): afterwards no two leaves
  // whose closed cubes touch differ by more than one level. Appends the leaves it creates
  // to `created` when given. Returns the number of splits.
  int64_t balance(int64_t max_leaves, std::vector<int32_t>* created = nullptr);

  // The leaf whose half-open cube contains lattice point (x, y, z), all < 2^max_depth.
  int32_t find_leaf(uint32_t x, uint32_t y, uint32_t z) const;

  // Leaf indices in Morton order of their lower corners.
  std::vector<int32_t> leaves() const;

  const std::vector<Node>& nodes() const { return nodes_; }
  int max_depth() const { return max_depth_; }
  const OctreeRoot& root() const { return root_; }
  int64_t leaf_count() const { return leaf_count_; }
  uint32_t lattice_side(int level) const { return uint32_t(1) << (max_depth_ - level); }
  double world_side(int level) const { return root_.side * double(lattice_side(level)) / extent(); }
  // World position of a point given in finest-lattice units (may be fractional).
  void to_world(double lx, double ly, double lz, double p[3]) const;
  void centre(const Node& node, double p[3]) const;
  void box(const Node& node, double lo[3], double hi[3]) const;

 private:
  double extent() const { return double(uint64_t(1) << max_depth_); }
  void check_leaf_budget(int64_t max_leaves) const;

  OctreeRoot root_;
  int max_depth_;
  std::vector<Node> nodes_;
  int64_t leaf_count_ = 1;
};

}  // namespace tetmesh::generation
