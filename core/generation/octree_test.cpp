#include "generation/octree.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "common/status.hpp"

namespace tetmesh::generation {
namespace {

using Node = Octree::Node;

// Independent oracle, O(n^2): two leaves are adjacent when their closed cubes touch (across
// a face, an edge or a corner). Returns the largest level difference over adjacent pairs.
int worst_adjacent_level_jump(const Octree& tree) {
  const std::vector<int32_t> leaves = tree.leaves();
  int worst = 0;
  for (size_t i = 0; i < leaves.size(); ++i) {
    const Node& a = tree.nodes()[size_t(leaves[i])];
    const int64_t sa = tree.lattice_side(a.level);
    for (size_t j = i + 1; j < leaves.size(); ++j) {
      const Node& b = tree.nodes()[size_t(leaves[j])];
      const int64_t sb = tree.lattice_side(b.level);
      const bool touch = int64_t(a.x) <= b.x + sb && int64_t(b.x) <= a.x + sa &&
                         int64_t(a.y) <= b.y + sb && int64_t(b.y) <= a.y + sa &&
                         int64_t(a.z) <= b.z + sb && int64_t(b.z) <= a.z + sa;
      if (touch) worst = std::max(worst, std::abs(int(a.level) - int(b.level)));
    }
  }
  return worst;
}

// The same by neighbour lookup (fast, for big trees): every one of the 26 same-size
// neighbour cells of a leaf lies in a leaf at most one level coarser.
int64_t unbalanced_leaves(const Octree& tree) {
  const int64_t limit = int64_t(1) << tree.max_depth();
  int64_t bad = 0;
  for (int32_t leaf : tree.leaves()) {
    const Node& n = tree.nodes()[size_t(leaf)];
    const int64_t s = tree.lattice_side(n.level);
    for (int d = 0; d < 27; ++d) {
      const int64_t q[3] = {n.x + (d % 3 - 1) * s, n.y + (d / 3 % 3 - 1) * s,
                            n.z + (d / 9 - 1) * s};
      if (d == 13 || std::min({q[0], q[1], q[2]}) < 0 || std::max({q[0], q[1], q[2]}) >= limit) {
        continue;
      }
      const Node& m =
          tree.nodes()[size_t(tree.find_leaf(uint32_t(q[0]), uint32_t(q[1]), uint32_t(q[2])))];
      if (int(m.level) < int(n.level) - 1) {
        ++bad;
        break;
      }
    }
  }
  return bad;
}

// Leaves tile the root exactly: disjoint (distinct Morton-sorted lower corners, each leaf's
// volume counted once) and their volumes add up to the root's.
void expect_tiles_root(const Octree& tree) {
  long double volume = 0;
  const std::vector<int32_t> leaves = tree.leaves();
  EXPECT_EQ(int64_t(leaves.size()), tree.leaf_count());
  for (int32_t leaf : leaves) {
    const Node& n = tree.nodes()[size_t(leaf)];
    const long double s = tree.lattice_side(n.level);
    volume += s * s * s;
    EXPECT_EQ(tree.find_leaf(n.x, n.y, n.z), leaf);
    const uint32_t last = tree.lattice_side(n.level) - 1;  // the opposite corner's voxel
    EXPECT_EQ(tree.find_leaf(n.x + last, n.y + last, n.z + last), leaf);
  }
  const long double root = std::pow(2.0L, 3 * tree.max_depth());
  EXPECT_EQ(volume, root);
  for (const Node& n : tree.nodes()) {  // regularized: a node has 0 or 8 children
    if (n.first_child < 0) continue;
    for (int k = 0; k < 8; ++k) {
      EXPECT_EQ(tree.nodes()[size_t(n.first_child + k)].level, n.level + 1);
    }
  }
}

uint64_t interleave(uint32_t x, uint32_t y, uint32_t z) {
  uint64_t key = 0;
  for (int b = 0; b < 21; ++b) {
    key |= uint64_t(x >> b & 1) << (3 * b) | uint64_t(y >> b & 1) << (3 * b + 1) |
           uint64_t(z >> b & 1) << (3 * b + 2);
  }
  return key;
}

TEST(CubicRoot, IsACubeCentredOnTheBoxWithTheMargin) {
  // S09's box: wider in x and z than in y; the root must still be a cube.
  const double lo[3] = {-99.72, 0.0, -100.0}, hi[3] = {99.72, 99.85, 100.0};
  const OctreeRoot root = cubic_root(lo, hi, 0.1);
  EXPECT_DOUBLE_EQ(root.side, 240.0);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(root.origin[k] + 0.5 * root.side, 0.5 * (lo[k] + hi[k]), 1e-12);
    EXPECT_LE(root.origin[k], lo[k] - 0.1 * 200.0 + 1e-9);  // margin: 10% of the largest extent
    EXPECT_GE(root.origin[k] + root.side, hi[k] + 0.1 * 200.0 - 1e-9);
  }
  const double flat_lo[3] = {1, 2, 3};
  EXPECT_DOUBLE_EQ(cubic_root(flat_lo, flat_lo, 0).side, 1.0);
  const double nan_hi[3] = {1, std::nan(""), 3};
  EXPECT_THROW(cubic_root(flat_lo, nan_hi, 0.1), Error);
  EXPECT_THROW(cubic_root(flat_lo, hi, -0.5), Error);
}

TEST(Octree, UniformSizingGivesOneLevelOfCubes) {
  OctreeRoot root;
  root.side = 8.0;
  // side 8 / 2^d <= sqrt(6/5) * h with h = 0.9: 8/0.986 = 8.1 -> d = 4 (side 0.5 leaves)
  const Octree tree = Octree::build(
      root, [](const double*) { return 0.9; }, OctreeOptions{});
  EXPECT_EQ(tree.leaf_count(), 4096);
  for (int32_t leaf : tree.leaves()) EXPECT_EQ(tree.nodes()[size_t(leaf)].level, 4);
  EXPECT_DOUBLE_EQ(tree.world_side(4), 0.5);
  expect_tiles_root(tree);
  EXPECT_EQ(unbalanced_leaves(tree), 0);
}

TEST(Octree, DepthIsBoundedByMaxDepth) {
  OctreeOptions options;
  options.max_depth = 3;
  const Octree tree = Octree::build(
      OctreeRoot{}, [](const double*) { return 1e-9; }, options);
  EXPECT_EQ(tree.leaf_count(), 512);
  for (int32_t leaf : tree.leaves()) EXPECT_EQ(tree.nodes()[size_t(leaf)].level, 3);
}

TEST(Octree, BalanceFixesADeepCornerAcrossFacesEdgesAndCorners) {
  // Refine towards the root's centre only: level 6 leaves touch level 1 leaves.
  Octree tree(OctreeRoot{}, 8);
  const uint32_t mid = uint32_t(1) << 7;
  for (int level = 0; level < 6; ++level) {
    tree.split(tree.find_leaf(mid, mid, mid), Octree::Origin::kSizing);
  }
  EXPECT_GE(worst_adjacent_level_jump(tree), 4);
  EXPECT_GT(unbalanced_leaves(tree), 0);
  const int64_t splits = tree.balance(int64_t(1) << 20);
  EXPECT_GT(splits, 0);
  EXPECT_EQ(worst_adjacent_level_jump(tree), 1);
  EXPECT_EQ(unbalanced_leaves(tree), 0);
  expect_tiles_root(tree);
  EXPECT_EQ(tree.balance(int64_t(1) << 20), 0) << "balance is idempotent";
}

TEST(Octree, BalanceCoversEdgeAndCornerOnlyNeighbours) {
  // A deep leaf at the corner of an octant whose only coarse neighbours meet it at a corner:
  // refine leaf (0,0,0) of octant 0 to level 4; octant 7 meets octant 0 at a single point.
  Octree tree(OctreeRoot{}, 6);
  const uint32_t mid = uint32_t(1) << 5;
  tree.split(0, Octree::Origin::kSizing);
  for (int level = 1; level < 4; ++level) {
    tree.split(tree.find_leaf(mid - 1, mid - 1, mid - 1), Octree::Origin::kSizing);
  }
  tree.balance(int64_t(1) << 20);
  EXPECT_EQ(worst_adjacent_level_jump(tree), 1);
  // The corner neighbour (octant 7) had to be split, although it shares no face or edge.
  EXPECT_GE(tree.nodes()[size_t(tree.find_leaf(mid, mid, mid))].level, 3);
  expect_tiles_root(tree);
}

TEST(Octree, GradedSizingIsBalancedAndLeavesFollowTheField) {
  // h grows linearly (gradation 1.3) from a point off-centre: h = 0.02 + 0.3 |x - x0|.
  const double x0[3] = {0.3, 0.6, 0.45};
  const SizingFunction h = [&](const double* p) {
    return 0.02 +
           0.3 * std::sqrt((p[0] - x0[0]) * (p[0] - x0[0]) + (p[1] - x0[1]) * (p[1] - x0[1]) +
                           (p[2] - x0[2]) * (p[2] - x0[2]));
  };
  const Octree tree = Octree::build(OctreeRoot{}, h, OctreeOptions{});
  expect_tiles_root(tree);
  EXPECT_EQ(unbalanced_leaves(tree), 0);
  ASSERT_LT(tree.leaf_count(), 6000);  // small enough for the O(n^2) oracle
  EXPECT_LE(worst_adjacent_level_jump(tree), 1);
  // The rule: side <= c h(centre) for every leaf; a leaf made by the sizing split has
  // 2 side > c h(parent centre), i.e. RMS tiling edge sqrt(5/6) side in (h_parent / 2, h].
  int64_t from_sizing = 0, from_balance = 0;
  double worst_low = std::numeric_limits<double>::infinity();
  for (int32_t leaf : tree.leaves()) {
    const Node& n = tree.nodes()[size_t(leaf)];
    double c[3];
    tree.centre(n, c);
    const double side = tree.world_side(n.level);
    EXPECT_LE(side, kBccLeafSizeFactor * h(c));
    if (n.origin == Octree::Origin::kBalance) {
      ++from_balance;
      continue;
    }
    ASSERT_EQ(n.origin, Octree::Origin::kSizing);
    ++from_sizing;
    const uint32_t mask = ~(2 * tree.lattice_side(n.level) - 1);
    Node parent = n;
    parent.x &= mask;
    parent.y &= mask;
    parent.z &= mask;
    parent.level = uint8_t(n.level - 1);
    double pc[3];
    tree.centre(parent, pc);
    EXPECT_GT(2 * side, kBccLeafSizeFactor * h(pc));
    worst_low = std::min(worst_low, side / (kBccLeafSizeFactor * h(c)));
  }
  EXPECT_GT(from_sizing, 1000);
  // Graded at 1.3 the sizing alone is already 2:1 balanced: the balance splits nothing.
  EXPECT_EQ(from_balance, 0);
  // At its own centre: h(parent centre) >= h(centre) - 0.3 (sqrt(3)/2) side (the centres are
  // sqrt(3)/2 side apart), so side / (c h(centre)) > 1 / (2 + 0.3 (sqrt(3)/2) c) = 0.4377.
  EXPECT_GT(worst_low, 1 / (2 + 0.3 * std::sqrt(0.75) * kBccLeafSizeFactor));
  EXPECT_LE(worst_low, 0.6);
}

TEST(Octree, DeepGradedSizingIsBalanced) {
  // 12 levels below a point source of size 1e-4: too big for the oracle, checked by lookup.
  const SizingFunction h = [](const double* p) {
    return 1e-4 + 0.3 * std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  };
  OctreeRoot root;
  root.origin[0] = root.origin[1] = root.origin[2] = -0.5;
  const Octree tree = Octree::build(root, h, OctreeOptions{});
  int deepest = 0;
  for (int32_t leaf : tree.leaves())
    deepest = std::max(deepest, int(tree.nodes()[size_t(leaf)].level));
  EXPECT_GE(deepest, 13);
  EXPECT_EQ(unbalanced_leaves(tree), 0);
  expect_tiles_root(tree);
}

TEST(Octree, BoxesOutsideTheDomainAreNotRefinedButStayBalanced) {
  // Domain: the unit cube minus a solid ball of radius 0.45 at its centre (a body). Leaves
  // entirely inside the ball are outside the domain: the sizing does not refine them.
  const SizingFunction h = [](const double*) { return 0.04; };
  OctreeOptions options;
  options.outside_domain = [](const double* lo, const double* hi) {
    double far2 = 0;  // the box's farthest corner from the centre must be inside the ball
    for (int k = 0; k < 3; ++k) {
      const double d = std::max(std::abs(lo[k] - 0.5), std::abs(hi[k] - 0.5));
      far2 += d * d;
    }
    return far2 < 0.45 * 0.45;
  };
  const Octree full = Octree::build(OctreeRoot{}, h, OctreeOptions{});
  const Octree culled = Octree::build(OctreeRoot{}, h, options);
  EXPECT_LT(culled.leaf_count(), full.leaf_count() * 8 / 10);  // the ball: 38% of the cube
  EXPECT_EQ(unbalanced_leaves(culled), 0);
  expect_tiles_root(culled);
  int64_t coarse = 0;
  for (int32_t leaf : culled.leaves()) {
    const Node& n = culled.nodes()[size_t(leaf)];
    double c[3], lo[3], hi[3];
    culled.centre(n, c);
    culled.box(n, lo, hi);
    if (culled.world_side(n.level) > kBccLeafSizeFactor * h(c)) {
      EXPECT_TRUE(options.outside_domain(lo, hi));
      ++coarse;
    }
  }
  EXPECT_GT(coarse, 0);
}

TEST(Octree, LeavesComeInMortonOrder) {
  const SizingFunction h = [](const double* p) { return 0.01 + 0.5 * std::abs(p[0] - 0.37); };
  const Octree tree = Octree::build(OctreeRoot{}, h, OctreeOptions{});
  const std::vector<int32_t> leaves = tree.leaves();
  ASSERT_GT(leaves.size(), 1000u);
  for (size_t i = 1; i < leaves.size(); ++i) {
    const Node& a = tree.nodes()[size_t(leaves[i - 1])];
    const Node& b = tree.nodes()[size_t(leaves[i])];
    ASSERT_LT(interleave(a.x, a.y, a.z), interleave(b.x, b.y, b.z));
  }
}

TEST(Octree, FindLeafContainsThePoint) {
  const SizingFunction h = [](const double* p) { return 0.01 + 0.4 * std::abs(p[1] - 0.5); };
  const Octree tree = Octree::build(OctreeRoot{}, h, OctreeOptions{});
  std::mt19937 rng(7);
  std::uniform_int_distribution<uint32_t> coord(0, (uint32_t(1) << tree.max_depth()) - 1);
  for (int i = 0; i < 10000; ++i) {
    const uint32_t q[3] = {coord(rng), coord(rng), coord(rng)};
    const Node& n = tree.nodes()[size_t(tree.find_leaf(q[0], q[1], q[2]))];
    ASSERT_LT(n.first_child, 0);
    const uint32_t s = tree.lattice_side(n.level);
    ASSERT_TRUE(q[0] - n.x < s && q[1] - n.y < s && q[2] - n.z < s);
  }
}

TEST(Octree, BadSizingAndLimitsAreRefused) {
  auto status_of = [](auto&& f) {
    try {
      f();
    } catch (const Error& e) {
      return e.status();
    }
    return Status::kOk;
  };
  const OctreeRoot root;
  EXPECT_EQ(status_of([&] { Octree::build(root, [](const double*) { return 0.0; }, {}); }),
            Status::kInvalidArgument);
  EXPECT_EQ(status_of([&] { Octree::build(root, [](const double*) { return std::nan(""); }, {}); }),
            Status::kInvalidArgument);
  EXPECT_EQ(status_of([&] { Octree::build(root, SizingFunction{}, {}); }),
            Status::kInvalidArgument);
  OctreeOptions small;
  small.max_leaves = 1000;
  EXPECT_EQ(status_of([&] {
              Octree::build(
                  root, [](const double*) { return 1e-6; }, small);
            }),
            Status::kOutOfMemory);
  for (int depth : {0, 31}) {
    EXPECT_EQ(status_of([&] { Octree tree(root, depth); }), Status::kInvalidArgument);
  }
  OctreeRoot flat;
  flat.side = 0;
  EXPECT_EQ(status_of([&] { Octree tree(flat, 4); }), Status::kInvalidArgument);
  // +infinity means "no constraint": the root stays a leaf.
  EXPECT_EQ(Octree::build(root, [](const double*) { return HUGE_VAL; }, {}).leaf_count(), 1);
}

}  // namespace
}  // namespace tetmesh::generation
