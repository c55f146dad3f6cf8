#include "locate/surface_bvh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "io/mesh_io.hpp"

#ifndef TETMESH_SOURCE_DIR
#define TETMESH_SOURCE_DIR "."
#endif

namespace tetmesh::locate {
namespace {

struct Surface {
  std::vector<double> xyz;
  std::vector<int32_t> tris;
};

// Axis-aligned box [lo, hi]^3 with outward triangles, appended to s.
void add_box(Surface& s, double lo, double hi) {
  const auto base = static_cast<int32_t>(s.xyz.size() / 3);
  for (int i = 0; i < 8; ++i) {
    s.xyz.insert(s.xyz.end(), {(i & 1) ? hi : lo, (i & 2) ? hi : lo, (i & 4) ? hi : lo});
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    s.tris.insert(s.tris.end(), {base + q[0], base + q[1], base + q[2]});
    s.tris.insert(s.tris.end(), {base + q[0], base + q[2], base + q[3]});
  }
}

SurfaceBvh make_bvh(const Surface& s) {
  return SurfaceBvh(s.xyz.data(), s.xyz.size() / 3, s.tris.data(), s.tris.size() / 3);
}

TEST(SurfaceBvh, ClassifiesPointsOfTheUnitCubeIncludingLatticeAndFacePoints) {
  Surface s;
  add_box(s, 0, 1);
  const SurfaceBvh bvh = make_bvh(s);
  const double in[][3] = {
      {0.5, 0.5, 0.5}, {0.25, 0.5, 0.75}, {1e-9, 0.5, 0.5}, {0.5, 0.5, 1 - 1e-12}};
  for (const auto& p : in) EXPECT_EQ(bvh.classify(p), Side::kInside) << p[0] << " " << p[2];
  const double out[][3] = {{1.5, 0.5, 0.5}, {-1e-12, 0.5, 0.5}, {2, 2, 2}, {0.5, 0.5, 1 + 1e-15}};
  for (const auto& p : out) EXPECT_EQ(bvh.classify(p), Side::kOutside) << p[0] << " " << p[2];
  // On a face, on the diagonal edge of a face's two triangles, at a corner.
  const double on[][3] = {{0.5, 0.5, 0}, {0.3, 0.3, 0}, {1, 1, 1}, {0.25, 0, 0.5}};
  for (const auto& p : on) EXPECT_EQ(bvh.classify(p), Side::kOnSurface);
}

TEST(SurfaceBvh, NestedShellsCountByParity) {
  Surface s;
  add_box(s, 0, 3);
  add_box(s, 1, 2);
  const SurfaceBvh bvh = make_bvh(s);
  const double between[3] = {0.5, 0.5, 0.5}, core[3] = {1.5, 1.5, 1.5}, far[3] = {5, 0, 0};
  EXPECT_EQ(bvh.classify(between), Side::kInside);
  EXPECT_EQ(bvh.classify(core), Side::kOutside);  // inside two shells
  EXPECT_EQ(bvh.classify(far), Side::kOutside);
}

TEST(SurfaceBvh, RandomPointsAgreeWithTheBoxTest) {
  Surface s;
  add_box(s, -1, 1);
  const SurfaceBvh bvh = make_bvh(s);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int i = 0; i < 2000; ++i) {
    const double p[3] = {u(rng), u(rng), u(rng)};
    const bool inside = std::fabs(p[0]) < 1 && std::fabs(p[1]) < 1 && std::fabs(p[2]) < 1;
    ASSERT_EQ(bvh.classify(p), inside ? Side::kInside : Side::kOutside) << i;
    // The closest point: the box distance, outside or in.
    double d = 0;
    if (inside) {
      d = 1 - std::max({std::fabs(p[0]), std::fabs(p[1]), std::fabs(p[2])});
    } else {
      double sq = 0;
      for (double c : p) sq += std::pow(std::max(std::fabs(c) - 1, 0.0), 2);
      d = std::sqrt(sq);
    }
    const ClosestPoint c = bvh.closest(p);
    ASSERT_NEAR(c.distance, d, 1e-12) << i;
    ASSERT_GE(c.triangle, 0);
    ASSERT_NEAR(std::max({std::fabs(c.point[0]), std::fabs(c.point[1]), std::fabs(c.point[2])}),
                1.0, 1e-12);
  }
}

TEST(SurfaceBvh, ClosestPointOnACornerAndAnEdge) {
  Surface s;
  add_box(s, 0, 1);
  const SurfaceBvh bvh = make_bvh(s);
  const double corner[3] = {2, 2, 2}, edge[3] = {2, 2, 0.5};
  EXPECT_NEAR(bvh.closest(corner).distance, std::sqrt(3.0), 1e-15);
  const ClosestPoint e = bvh.closest(edge);
  EXPECT_NEAR(e.distance, std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(e.point[2], 0.5, 1e-15);
}

TEST(SurfaceBvh, OverlappingPairsCoverNeighboursAndSkipDistantShells) {
  Surface s;
  add_box(s, 0, 1);
  add_box(s, 10, 11);
  const SurfaceBvh bvh = make_bvh(s);
  const auto pairs = bvh.overlapping_pairs();
  std::set<std::pair<int32_t, int32_t>> seen(pairs.begin(), pairs.end());
  EXPECT_EQ(seen.size(), pairs.size());
  for (const auto& [a, b] : pairs) {
    EXPECT_LT(a, b);
    EXPECT_EQ(a / 12, b / 12) << "a pair across the two far apart boxes";
  }
  // The candidates are exactly the pairs whose closed boxes touch (brute force), up to the
  // small enlargement: the test box pairs are either touching or 1 apart.
  const auto box_gap = [&](int32_t a, int32_t b) {
    double gap = 0;
    for (int k = 0; k < 3; ++k) {
      double alo = 1e300, ahi = -1e300, blo = 1e300, bhi = -1e300;
      for (int j = 0; j < 3; ++j) {
        alo = std::min(alo, s.xyz[3 * s.tris[3 * a + j] + k]);
        ahi = std::max(ahi, s.xyz[3 * s.tris[3 * a + j] + k]);
        blo = std::min(blo, s.xyz[3 * s.tris[3 * b + j] + k]);
        bhi = std::max(bhi, s.xyz[3 * s.tris[3 * b + j] + k]);
      }
      gap = std::max({gap, blo - ahi, alo - bhi});
    }
    return gap;
  };
  size_t touching = 0;
  for (int32_t a = 0; a < 24; ++a) {
    for (int32_t b = a + 1; b < 24; ++b) {
      const bool touch = box_gap(a, b) <= 0;
      touching += touch;
      EXPECT_EQ(seen.count({a, b}) == 1, touch) << a << " " << b;
    }
  }
  EXPECT_EQ(pairs.size(), touching);
}

TEST(SurfaceBvh, WorksFarFromTheOriginAtSmallScale) {
  // Float coordinates alone could not separate these: the BVH works relative to the centre.
  Surface s;
  add_box(s, 0, 1);
  for (double& c : s.xyz) c = 1e6 + 1e-3 * c;
  const SurfaceBvh bvh = make_bvh(s);
  const double in[3] = {1e6 + 5e-4, 1e6 + 5e-4, 1e6 + 5e-4};
  const double out[3] = {1e6 + 1.2e-3, 1e6 + 5e-4, 1e6 + 5e-4};
  EXPECT_EQ(bvh.classify(in), Side::kInside);
  EXPECT_EQ(bvh.classify(out), Side::kOutside);
  EXPECT_NEAR(bvh.closest(out).distance, 2e-4, 1e-9);
}

// Generalized winding number (sum of signed solid angles / 4 pi, Van Oosterom-Strackee):
// an independent reference for inside/outside away from the surface.
double winding_number(const io::SurfaceData& s, const double* p) {
  double total = 0;
  for (size_t t = 0; t < s.tris.size() / 3; ++t) {
    double r[3][3], len[3];
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) r[j][k] = s.xyz[3 * s.tris[3 * t + j] + k] - p[k];
      len[j] = std::sqrt(r[j][0] * r[j][0] + r[j][1] * r[j][1] + r[j][2] * r[j][2]);
    }
    const auto dot3 = [](const double* a, const double* b) {
      return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    };
    const double det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) -
                       r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0]) +
                       r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
    const double den = len[0] * len[1] * len[2] + dot3(r[0], r[1]) * len[2] +
                       dot3(r[1], r[2]) * len[0] + dot3(r[2], r[0]) * len[1];
    total += 2 * std::atan2(det, den);
  }
  return total / (4 * 3.14159265358979323846);
}

TEST(SurfaceBvh, BunnyInsideOutsideMatchesTheWindingNumber) {
  const io::SurfaceData s = io::read_surface(std::string(TETMESH_SOURCE_DIR) +
                                             "/tests/data/surfaces/S02_npm_bunny/npm_bunny.off");
  const SurfaceBvh bvh(s.xyz.data(), s.xyz.size() / 3, s.tris.data(), s.tris.size() / 3);
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (size_t i = 0; i < s.xyz.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], s.xyz[i]);
    hi[i % 3] = std::max(hi[i % 3], s.xyz[i]);
  }
  std::mt19937_64 rng(9);
  int inside = 0;
  for (int trial = 0; trial < 400; ++trial) {
    double p[3];
    for (int k = 0; k < 3; ++k) p[k] = std::uniform_real_distribution<double>(lo[k], hi[k])(rng);
    const double w = winding_number(s, p);
    ASSERT_LT(std::fabs(w - std::round(w)), 1e-6) << "a point too close to the surface";
    const Side side = bvh.classify(p);
    ASSERT_EQ(side, std::lround(w) == 1 ? Side::kInside : Side::kOutside) << trial;
    inside += side == Side::kInside;
  }
  EXPECT_GT(inside, 40);
  EXPECT_LT(inside, 360);
}

}  // namespace
}  // namespace tetmesh::locate
