#include "generation/pseudo_tiling.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>
#include <vector>

#include "common/status.hpp"
#include "quality/quality.hpp"

namespace tetmesh::generation {
namespace {

uint64_t interleave(uint32_t x, uint32_t y, uint32_t z) {
  uint64_t key = 0;
  for (int b = 0; b < 21; ++b) {
    key |= uint64_t(x >> b & 1) << (3 * b) | uint64_t(y >> b & 1) << (3 * b + 1) |
           uint64_t(z >> b & 1) << (3 * b + 2);
  }
  return key;
}

// A point's coordinates in units of half the smallest leaf `half`, from the root's origin.
std::vector<int64_t> lattice_of(const PseudoTiling& t, size_t i, double half) {
  std::vector<int64_t> c(3);
  for (int k = 0; k < 3; ++k)
    c[size_t(k)] = std::llround((t.xyz[3 * i + k] - t.root.origin[k]) / half);
  return c;
}

TEST(PseudoTiling, BccTetHasTheSeedsWcn) {
  // Two adjacent corners of a unit cube and the centres of two cubes that share that edge
  // and a face: the Delaunay tet of the body-centred cubic lattice (seed Figure 2.12).
  const double a[3] = {0, 0, 0}, b[3] = {1, 0, 0};
  const double c[3] = {0.5, 0.5, 0.5}, d[3] = {0.5, -0.5, 0.5};
  double w = quality::wcn(a, b, c, d);
  if (!std::isfinite(w)) w = quality::wcn(a, b, d, c);
  EXPECT_NEAR(w, 1.054, 5e-4);
  EXPECT_NEAR(w, 1.0540925533894596, 1e-12);
  // Its edges: two of length s, four of s sqrt(3)/2, so the RMS edge is sqrt(5/6) s.
  EXPECT_NEAR(kBccLeafSizeFactor, std::sqrt(6.0 / 5.0), 1e-15);
}

TEST(PseudoTiling, UniformSizingGivesTheBccLattice) {
  const double lo[3] = {0, 0, 0}, hi[3] = {10, 6, 3};
  PseudoTilingOptions options;
  options.margin = 0.1;  // root side 12
  // h = 1.2: side 12 / 2^d <= 1.0954 * 1.2 = 1.31 -> d = 4, leaves of side 0.75.
  const SizingFunction h = [](const double*) { return 1.2; };
  const PseudoTiling t = pseudo_tiling(lo, hi, h, KeepFunction{}, options);
  const int64_t n = 16;
  EXPECT_EQ(t.stats.leaves, n * n * n);
  EXPECT_EQ(t.stats.depth, 4);
  EXPECT_EQ(t.stats.balance_splits, 0);
  ASSERT_EQ(int64_t(t.leaf_side.size()), 2 * n * n * n);  // n^3 lower corners + n^3 centres
  EXPECT_EQ(t.stats.candidates, 2 * n * n * n);
  EXPECT_EQ(t.stats.dropped, 0);
  int64_t centres = 0;
  for (size_t i = 0; i < t.leaf_side.size(); ++i) {
    EXPECT_DOUBLE_EQ(t.leaf_side[i], 0.75);
    const std::vector<int64_t> c = lattice_of(t, i, 0.375);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(t.xyz[3 * i + k], t.root.origin[k] + 0.375 * double(c[size_t(k)]), 1e-12);
      EXPECT_GE(c[size_t(k)], 0);
      EXPECT_LT(c[size_t(k)], 2 * n);
    }
    // BCC: corners have all-even half-side coordinates, centres all-odd.
    const int64_t parity = c[0] & 1;
    EXPECT_EQ(c[1] & 1, parity);
    EXPECT_EQ(c[2] & 1, parity);
    EXPECT_EQ(t.is_centre[i], parity);
    centres += parity;
  }
  EXPECT_EQ(centres, n * n * n);

  options.close_upper_faces = true;
  const PseudoTiling closed = pseudo_tiling(lo, hi, h, KeepFunction{}, options);
  EXPECT_EQ(int64_t(closed.leaf_side.size()), (n + 1) * (n + 1) * (n + 1) + n * n * n);
}

TEST(PseudoTiling, AllCornersAddsTheHangingCornersOfTransitions) {
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  const SizingFunction h = [](const double* p) { return 0.03 + 0.6 * std::abs(p[0] - 0.37); };
  PseudoTilingOptions options;
  const PseudoTiling seed = pseudo_tiling(lo, hi, h, KeepFunction{}, options);
  options.all_corners = true;
  const PseudoTiling all = pseudo_tiling(lo, hi, h, KeepFunction{}, options);
  EXPECT_EQ(all.stats.leaves, seed.stats.leaves);
  // Every leaf corner, once: count them independently on the doubled lattice.
  const Octree tree = Octree::build(cubic_root(lo, hi, options.margin), h, options.octree);
  std::vector<uint64_t> keys;
  for (int32_t leaf : tree.leaves()) {
    const Octree::Node& n = tree.nodes()[size_t(leaf)];
    const uint64_t s = tree.lattice_side(n.level);
    for (uint64_t k = 0; k < 8; ++k) {
      keys.push_back((n.x + (k & 1) * s) << 42 | (n.y + (k >> 1 & 1) * s) << 21 |
                     (n.z + (k >> 2 & 1) * s));
    }
  }
  std::sort(keys.begin(), keys.end());
  const auto corners = int64_t(std::unique(keys.begin(), keys.end()) - keys.begin());
  EXPECT_EQ(int64_t(all.leaf_side.size()), corners + all.stats.leaves);
  int64_t centres = 0;
  for (uint8_t c : all.is_centre) centres += c;
  EXPECT_EQ(centres, all.stats.leaves);
  // More than the seed's lower corners plus the upper faces: the hanging corners.
  EXPECT_GT(int64_t(all.leaf_side.size()), int64_t(seed.leaf_side.size()) * 105 / 100);
}

TEST(PseudoTiling, MortonLessMatchesInterleavedKeys) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<uint32_t> coord(0, (uint32_t(1) << 21) - 1);
  std::uniform_int_distribution<uint32_t> small(0, 7);
  for (int i = 0; i < 100000; ++i) {
    const bool tiny = i % 2 == 0;  // many ties and near ties in small coordinates
    const uint32_t a[3] = {tiny ? small(rng) : coord(rng), tiny ? small(rng) : coord(rng),
                           tiny ? small(rng) : coord(rng)};
    const uint32_t b[3] = {tiny ? small(rng) : coord(rng), tiny ? small(rng) : coord(rng),
                           tiny ? small(rng) : coord(rng)};
    ASSERT_EQ(morton_less(a, b), interleave(a[0], a[1], a[2]) < interleave(b[0], b[1], b[2]))
        << a[0] << " " << a[1] << " " << a[2] << " vs " << b[0] << " " << b[1] << " " << b[2];
  }
}

// h = 0.004 + 0.3 |x - x0|: gradation 1.3 around a point, like the default surface sizing.
SizingFunction graded_from_point() {
  return [](const double* p) {
    const double dx = p[0] - 0.2, dy = p[1] - 0.7, dz = p[2] - 0.5;
    return 0.004 + 0.3 * std::sqrt(dx * dx + dy * dy + dz * dz);
  };
}

TEST(PseudoTiling, GradedPointsAreDistinctAndInMortonOrder) {
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  PseudoTilingOptions options;
  const PseudoTiling t = pseudo_tiling(lo, hi, graded_from_point(), KeepFunction{}, options);
  const size_t count = t.leaf_side.size();
  // Disjoint leaves never share a lower corner, and a centre is interior to its leaf: the
  // seed's point set has exactly two points per leaf.
  EXPECT_EQ(int64_t(count), 2 * t.stats.leaves);
  EXPECT_GT(t.stats.depth, 7);
  const double half = t.root.side / double(uint64_t(2) << options.octree.max_depth);
  std::vector<int64_t> prev;
  for (size_t i = 0; i < count; ++i) {
    const std::vector<int64_t> c = lattice_of(t, i, half);
    if (i > 0) {
      const uint32_t a[3] = {uint32_t(prev[0]), uint32_t(prev[1]), uint32_t(prev[2])};
      const uint32_t b[3] = {uint32_t(c[0]), uint32_t(c[1]), uint32_t(c[2])};
      ASSERT_TRUE(morton_less(a, b)) << "point " << i;  // strictly: sorted and distinct
    }
    prev = c;
  }
  std::cout << "graded unit cube (h = 0.004 + 0.3 r): " << t.stats.leaves << " leaves, depth "
            << t.stats.depth << ", " << count << " points\n";
}

TEST(PseudoTiling, OutputIsDeterministic) {
  const double lo[3] = {-1, -2, 0}, hi[3] = {3, 1, 0.5};
  const SizingFunction h = [](const double* p) { return 0.1 + 0.3 * std::abs(p[0] + p[1]); };
  const PseudoTiling a = pseudo_tiling(lo, hi, h, KeepFunction{}, PseudoTilingOptions{});
  const PseudoTiling b = pseudo_tiling(lo, hi, h, KeepFunction{}, PseudoTilingOptions{});
  EXPECT_GT(a.xyz.size(), 3000u);
  EXPECT_EQ(a.xyz, b.xyz);  // bitwise: same points, same order
  EXPECT_EQ(a.leaf_side, b.leaf_side);
  EXPECT_EQ(a.is_centre, b.is_centre);
}

TEST(PseudoTiling, KeepFilterDropsPointsOutsideAndNearTheSurface) {
  // Domain: the ball of radius 1; keep points inside and at least h/2 from the sphere.
  const double lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
  const SizingFunction h = [](const double*) { return 0.1; };
  const auto radius = [](const double* p) {
    return std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  };
  const KeepFunction keep = keep_inside_away_from_surface(
      [&](const double* p) { return radius(p) < 1; },
      [&](const double* p) { return std::abs(1 - radius(p)); }, h, 0.5);
  int64_t calls = 0;
  const KeepFunction counted = [&](const double* p) {
    ++calls;
    return keep(p);
  };
  const PseudoTiling all = pseudo_tiling(lo, hi, h, KeepFunction{}, PseudoTilingOptions{});
  const PseudoTiling kept = pseudo_tiling(lo, hi, h, counted, PseudoTilingOptions{});
  EXPECT_EQ(calls, all.stats.candidates);
  EXPECT_EQ(kept.stats.candidates, all.stats.candidates);
  EXPECT_EQ(int64_t(kept.leaf_side.size()) + kept.stats.dropped, kept.stats.candidates);
  int64_t expected = 0;
  for (size_t i = 0; i < all.leaf_side.size(); ++i) expected += keep(&all.xyz[3 * i]) ? 1 : 0;
  EXPECT_EQ(int64_t(kept.leaf_side.size()), expected);
  for (size_t i = 0; i < kept.leaf_side.size(); ++i) {
    EXPECT_LE(radius(&kept.xyz[3 * i]), 0.95 + 1e-12);
  }
  // The ball's share of the root cube (side 2.4), within the lattice's discreteness.
  const double fraction = double(expected) / double(all.leaf_side.size());
  EXPECT_NEAR(fraction, 4.0 / 3.0 * M_PI * std::pow(0.95, 3) / std::pow(2.4, 3), 0.02);

  EXPECT_THROW(keep_inside_away_from_surface(
                   {}, [](const double*) { return 0.0; }, h, 0.5),
               Error);
  EXPECT_THROW(keep_inside_away_from_surface([](const double*) { return true; },
                                             [](const double*) { return 0.0; }, h, -1),
               Error);
}

TEST(PseudoTiling, KeepFilterReusingTheLastDistanceAnswersAsThePlainTest) {
  // A ball of radius 1 and a graded size: the filter skips most queries along the Morton
  // order, and its answers are those of inside(p) && distance(p) >= h(p) / 2 point by point.
  const double lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
  const auto radius = [](const double* p) {
    return std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  };
  const SizingFunction h = [&](const double* p) { return 0.03 + 0.3 * std::abs(1 - radius(p)); };
  const auto inside = [&](const double* p) { return radius(p) < 1; };
  const auto distance = [&](const double* p) { return std::abs(1 - radius(p)); };
  int64_t queries = 0;
  const KeepFunction keep = keep_inside_away_from_surface(
      [&](const double* p) {
        ++queries;
        return inside(p);
      },
      distance, h, 0.5);
  const PseudoTiling all = pseudo_tiling(lo, hi, h, KeepFunction{}, PseudoTilingOptions{});
  ASSERT_GT(all.leaf_side.size(), 5000u);
  int64_t kept = 0;
  for (size_t i = 0; i < all.leaf_side.size(); ++i) {
    const double* p = &all.xyz[3 * i];
    const bool plain = inside(p) && distance(p) >= 0.5 * h(p);
    ASSERT_EQ(keep(p), plain) << "point " << i;
    kept += plain;
  }
  EXPECT_GT(kept, 1000);
  // Inside and outside, under half of the points need the inside query.
  EXPECT_LT(queries, int64_t(all.leaf_side.size()) / 2);
}

}  // namespace
}  // namespace tetmesh::generation
