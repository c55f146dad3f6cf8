#include "geometry/triangle_intersection.hpp"

#include <gtest/gtest.h>

#include <array>

namespace tetmesh::geometry {
namespace {

using P = std::array<double, 3>;

bool meet(const P& a0, const P& a1, const P& a2, const P& b0, const P& b1, const P& b2) {
  const double* a[3] = {a0.data(), a1.data(), a2.data()};
  const double* b[3] = {b0.data(), b1.data(), b2.data()};
  const bool ab = triangles_intersect(a, b), ba = triangles_intersect(b, a);
  EXPECT_EQ(ab, ba);
  return ab;
}

bool improper(const std::array<P, 3>& a, std::array<int32_t, 3> ia, const std::array<P, 3>& b,
              std::array<int32_t, 3> ib) {
  const double* pa[3] = {a[0].data(), a[1].data(), a[2].data()};
  const double* pb[3] = {b[0].data(), b[1].data(), b[2].data()};
  const bool ab = triangles_improperly_intersect(pa, ia.data(), pb, ib.data());
  EXPECT_EQ(ab, triangles_improperly_intersect(pb, ib.data(), pa, ia.data()));
  return ab;
}

TEST(TriangleIntersection, SeparatedCrossingTouchingAndCoplanar) {
  const P o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0};
  // Parallel, apart.
  EXPECT_FALSE(meet(o, x, y, P{0, 0, 1}, P{1, 0, 1}, P{0, 1, 1}));
  // Piercing: a vertical triangle through the middle.
  EXPECT_TRUE(meet(o, x, y, P{0.2, 0.2, -1}, P{0.2, 0.2, 1}, P{0.3, 0.1, 0}));
  // Touching at one point: a vertex of b on the interior of a; on an edge of a.
  EXPECT_TRUE(meet(o, x, y, P{0.2, 0.2, 0}, P{0.2, 0.2, 1}, P{0.3, 0.4, 1}));
  EXPECT_TRUE(meet(o, x, y, P{0.5, 0.5, 0}, P{0.5, 0.5, 1}, P{0.9, 0.9, 1}));
  // Just off the hypotenuse by a hair: no contact.
  EXPECT_FALSE(meet(o, x, y, P{0.5, 0.5000000000000001, 0}, P{0.5, 0.6, 1}, P{0.9, 0.9, 1}));
  // Coplanar: overlapping, disjoint, nested, edge touching.
  EXPECT_TRUE(meet(o, x, y, P{0.5, 0.1, 0}, P{1.5, 0.1, 0}, P{0.5, 1, 0}));
  EXPECT_FALSE(meet(o, x, y, P{2, 0, 0}, P{3, 0, 0}, P{2, 1, 0}));
  EXPECT_TRUE(meet(o, x, y, P{0.1, 0.1, 0}, P{0.2, 0.1, 0}, P{0.1, 0.2, 0}));
  EXPECT_TRUE(meet(o, x, y, P{1, 0, 0}, P{2, 0, 0}, P{1.5, -1, 0}));
  // Crossing edges of a star of David pair, coplanar, no vertex inside the other.
  EXPECT_TRUE(
      meet(P{0, 0, 0}, P{2, 0, 0}, P{1, 1.8, 0}, P{0, 1.2, 0}, P{2, 1.2, 0}, P{1, -0.6, 0}));
}

TEST(TriangleIntersection, NeighboursSharingAnEdgeOrAVertex) {
  const P u{0, 0, 0}, v{1, 0, 0}, c{0, 1, 0};
  // Shared edge, folded to the other side (fine) and up (fine) and folded over (bad).
  EXPECT_FALSE(improper({u, v, c}, {0, 1, 2}, {v, u, P{0.5, -1, 0}}, {1, 0, 3}));
  EXPECT_FALSE(improper({u, v, c}, {0, 1, 2}, {v, u, P{0.5, 0.5, 1}}, {1, 0, 3}));
  EXPECT_TRUE(improper({u, v, c}, {0, 1, 2}, {v, u, P{0.5, 0.3, 0}}, {1, 0, 3}));
  // Duplicate triangle.
  EXPECT_TRUE(improper({u, v, c}, {0, 1, 2}, {c, v, u}, {2, 1, 0}));
  // Shared vertex: apart, coplanar apart, coplanar overlapping, bent through the other.
  EXPECT_FALSE(improper({u, v, c}, {0, 1, 2}, {u, P{-1, 0, 1}, P{0, -1, 1}}, {0, 3, 4}));
  EXPECT_FALSE(improper({u, v, c}, {0, 1, 2}, {u, P{-1, 0, 0}, P{0, -1, 0}}, {0, 3, 4}));
  EXPECT_TRUE(improper({u, v, c}, {0, 1, 2}, {u, P{1, 1, 0}, P{2, 1, 0}}, {0, 3, 4}));
  EXPECT_TRUE(improper({u, v, c}, {0, 1, 2}, {u, P{1, 1, 1}, P{1, 1, -1}}, {0, 3, 4}));
  // Shared vertex with an edge lying along the other's edge (collinear overlap).
  EXPECT_TRUE(improper({u, v, c}, {0, 1, 2}, {u, P{0.5, 0, 0}, P{0.5, 0, 1}}, {0, 3, 4}));
  // Different ids at the same position: touching counts.
  EXPECT_TRUE(improper({u, v, c}, {0, 1, 2}, {P{0, 0, 0}, P{-1, 0, 1}, P{0, -1, 1}}, {5, 3, 4}));
}

}  // namespace
}  // namespace tetmesh::geometry
