#include "locate/mesh_locator.hpp"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "common/geometry.hpp"
#include "mesh/mesh_builders.hpp"

namespace tetmesh::locate {
namespace {

double point_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
  return norm(p - (a + t * ab));
}

// Brute-force distance from p to triangle (a, b, c): the plane when the projection falls
// inside, else the nearest edge.
double point_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = cross(b - a, c - a);
  const double len = norm(n);
  const Vec3 u = (1.0 / len) * n;
  const double h = dot(p - a, u);
  const Vec3 q = p - h * u;
  const double s0 = dot(cross(b - a, q - a), n), s1 = dot(cross(c - b, q - b), n),
               s2 = dot(cross(a - c, q - c), n);
  if (s0 >= 0 && s1 >= 0 && s2 >= 0) return std::fabs(h);
  return std::min({point_segment(p, a, b), point_segment(p, b, c), point_segment(p, c, a)});
}

struct Oracle {
  bool inside = false;
  double distance = 0;
};

// Every tet and every hull face of the mesh, the slow way.
Oracle brute_force(const TetMesh& mesh, const double* p) {
  Oracle o;
  for (int32_t t = 0; t < mesh.tet_slot_count(); ++t) {
    const int32_t* v = mesh.tet(t);
    const double total =
        orient3d(mesh.node(v[0]), mesh.node(v[1]), mesh.node(v[2]), mesh.node(v[3]));
    double lowest = 1;
    for (int j = 0; j < 4; ++j) {
      const double* x[4] = {mesh.node(v[0]), mesh.node(v[1]), mesh.node(v[2]), mesh.node(v[3])};
      x[j] = p;
      lowest = std::min(lowest, orient3d(x[0], x[1], x[2], x[3]) / total);
    }
    if (lowest >= -MeshLocator::kTolerance) o.inside = true;
  }
  if (o.inside) return o;
  o.distance = std::numeric_limits<double>::infinity();
  for (int32_t t = 0; t < mesh.tet_slot_count(); ++t)
    for (int f = 0; f < 4; ++f) {
      if (mesh.neighbor(t, f) >= 0) continue;
      const int32_t* v = mesh.tet(t);
      o.distance =
          std::min(o.distance, point_triangle(load(p), load(mesh.node(v[kLocalFaceNodes[f][0]])),
                                              load(mesh.node(v[kLocalFaceNodes[f][1]])),
                                              load(mesh.node(v[kLocalFaceNodes[f][2]]))));
    }
  return o;
}

// The grid with the tets whose centroid has x > 0.5 and y > 0.5 removed: an L-shaped,
// non-convex domain, so that walks meet the hull before the point.
TetMesh l_shape(int n) {
  const MeshArrays g = structured_box_mesh(n, n, n, 0.2, 3);
  std::vector<int32_t> tets, id(g.xyz.size() / 3, -1);
  std::vector<double> xyz;
  for (size_t t = 0; t < g.tets.size() / 4; ++t) {
    double c[3] = {0, 0, 0};
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 3; ++k) c[k] += 0.25 * g.xyz[3 * g.tets[4 * t + j] + k] / n;
    if (c[0] > 0.5 && c[1] > 0.5) continue;
    for (int j = 0; j < 4; ++j) {
      int32_t& v = id[g.tets[4 * t + j]];
      if (v < 0) {
        v = static_cast<int32_t>(xyz.size() / 3);
        for (int k = 0; k < 3; ++k) xyz.push_back(g.xyz[3 * g.tets[4 * t + j] + k] / n);
      }
      tets.push_back(v);
    }
  }
  return TetMesh::from_arrays(xyz, tets, {});
}

void expect_matches_oracle(const TetMesh& mesh, const double* p, const Location& loc,
                           const char* what) {
  SCOPED_TRACE(what);
  const Oracle o = brute_force(mesh, p);
  ASSERT_GE(loc.tet, 0);
  ASSERT_LT(loc.tet, mesh.live_tet_count());
  double q[3] = {0, 0, 0}, sum = 0;
  for (int j = 0; j < 4; ++j) {
    EXPECT_GE(loc.bary[j], -1e-9);
    sum += loc.bary[j];
    for (int k = 0; k < 3; ++k) q[k] += loc.bary[j] * mesh.node(mesh.tet(loc.tet)[j])[k];
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  const double gap = norm(load(q) - load(p));
  if (o.inside) {
    EXPECT_EQ(loc.distance, 0.0) << p[0] << " " << p[1] << " " << p[2];
    EXPECT_LT(gap, 1e-12);
  } else {
    EXPECT_NEAR(loc.distance, o.distance, 1e-12) << p[0] << " " << p[1] << " " << p[2];
    EXPECT_NEAR(gap, o.distance, 1e-12);  // the point returned is a nearest hull point
  }
}

TEST(MeshLocator, RandomPointsInsideAndOutsideMatchTheBruteForceOracle) {
  const TetMesh mesh = l_shape(4);
  const MeshLocator locator(mesh);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.4, 1.4);
  std::vector<double> pts;
  for (int i = 0; i < 600; ++i) pts.insert(pts.end(), {u(rng), u(rng), u(rng)});
  for (size_t i = 0; i < pts.size() / 3; ++i)
    expect_matches_oracle(mesh, &pts[3 * i], locator.locate(&pts[3 * i]), "locate");
  for (const LocateStrategy s : {LocateStrategy::kAuto, LocateStrategy::kInOrder,
                                 LocateStrategy::kBvhOnly, LocateStrategy::kWalkFirst}) {
    std::vector<Location> out(pts.size() / 3);
    locator.locate_many(out.size(), pts.data(), out.data(), s);
    for (size_t i = 0; i < out.size(); ++i)
      expect_matches_oracle(mesh, &pts[3 * i], out[i], "locate_many");
  }
}

TEST(MeshLocator, NodesEdgesAndFacesAreInside) {
  const TetMesh mesh = l_shape(3);
  const MeshLocator locator(mesh);
  std::vector<double> pts;
  for (int32_t t = 0; t < mesh.tet_slot_count(); t += 3) {
    const int32_t* v = mesh.tet(t);
    const Vec3 a = load(mesh.node(v[0])), b = load(mesh.node(v[1])), c = load(mesh.node(v[2]));
    const Vec3 edge = 0.5 * (a + b), face = (1.0 / 3) * (a + b + c);
    pts.insert(pts.end(), {a.x, a.y, a.z, edge.x, edge.y, edge.z, face.x, face.y, face.z});
  }
  std::vector<Location> out(pts.size() / 3);
  locator.locate_many(out.size(), pts.data(), out.data());
  int32_t hint = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    expect_matches_oracle(mesh, &pts[3 * i], out[i], "node, edge or face point");
    EXPECT_EQ(out[i].distance, 0.0);
    const Location walked = locator.locate(&pts[3 * i], hint);
    expect_matches_oracle(mesh, &pts[3 * i], walked, "walk from a far hint");
    hint = (hint + 17) % mesh.live_tet_count();
  }
}

// Guards the transfer's cost: a batch inside a convex mesh is found by walks alone (the
// first from the middle tet), so the tet BVH, most of a locator's cost, is never built.
TEST(MeshLocator, BatchInsideAConvexMeshNeedsNoBvh) {
  const MeshArrays g = structured_box_mesh(12, 12, 12, 0.2, 7);
  const TetMesh mesh = TetMesh::from_arrays(g.xyz, g.tets, {});
  const MeshLocator locator(mesh);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 12.0);
  std::vector<double> pts;
  for (int i = 0; i < 2000; ++i) pts.insert(pts.end(), {u(rng), u(rng), u(rng)});
  std::vector<Location> out(pts.size() / 3);
  locator.locate_many(out.size(), pts.data(), out.data());
  for (size_t i = 0; i < out.size(); i += 37)
    expect_matches_oracle(mesh, &pts[3 * i], out[i], "convex batch");
  for (const Location& l : out) EXPECT_EQ(l.distance, 0.0);
  EXPECT_FALSE(locator.tet_bvh_built());
  // A point outside still gets its nearest hull point (and builds the BVH to know it).
  const double outside[3] = {13.5, 6.0, 6.0};
  Location far;
  locator.locate_many(1, outside, &far);
  expect_matches_oracle(mesh, outside, far, "outside after walks");
  EXPECT_TRUE(locator.tet_bvh_built());
}

// Guards determinism: a sorted batch runs in parallel runs, and its answers (tets and
// barycentrics, inside and outside points alike) must not depend on the thread count.
TEST(MeshLocator, LargeBatchAnswersDoNotDependOnTheThreadCount) {
  const TetMesh mesh = l_shape(6);
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-0.2, 1.2);
  std::vector<double> pts;
  for (size_t i = 0; i < 3 * MeshLocator::kRunLength; ++i)
    pts.insert(pts.end(), {u(rng), u(rng), u(rng)});
  const size_t n = pts.size() / 3;
  std::vector<Location> serial(n), parallel(n);
  {
    const MeshLocator locator(mesh);
    tbb::task_arena one_thread(1);
    one_thread.execute([&] { locator.locate_many(n, pts.data(), serial.data()); });
  }
  const MeshLocator locator(mesh);
  locator.locate_many(n, pts.data(), parallel.data());
  for (size_t i = 0; i < n; ++i) {
    ASSERT_EQ(serial[i].tet, parallel[i].tet) << "point " << i;
    ASSERT_EQ(serial[i].bary, parallel[i].bary) << "point " << i;
    ASSERT_EQ(serial[i].distance, parallel[i].distance) << "point " << i;
  }
  for (size_t i = 0; i < n; i += 211)
    expect_matches_oracle(mesh, &pts[3 * i], parallel[i], "batch");
}

TEST(MeshLocator, OutsidePointsGetTheNearestHullPointOnFacesEdgesAndCorners) {
  const TetMesh mesh = l_shape(3);
  const MeshLocator locator(mesh);
  // Beyond a face, an edge, a corner, and in the notch of the L (nearest to the re-entrant
  // edge or its faces).
  const double pts[][3] = {{1.3, 0.2, 0.5}, {1.2, -0.3, 0.5}, {-0.2, -0.2, -0.2},
                           {0.8, 0.9, 0.5}, {0.55, 0.6, 1.2}, {0.7, 0.55, -0.1}};
  for (const auto& p : pts) expect_matches_oracle(mesh, p, locator.locate(p), "outside");
}

TEST(MeshLocator, TaggedSurfacesKeepTheirTags) {
  TetMesh mesh =
      TetMesh::from_arrays(structured_box_mesh(2, 2, 2).xyz, structured_box_mesh(2, 2, 2).tets, {});
  const MeshLocator locator(mesh, true);
  EXPECT_TRUE(locator.has_tag(kDefaultBoundaryTag));
  EXPECT_FALSE(locator.has_tag(7));
  const double p[3] = {1.0, 1.0, 2.5};  // above the top face z = 2
  const SurfaceLocation s = locator.nearest_on_tag(kDefaultBoundaryTag, p);
  EXPECT_NEAR(s.distance, 0.5, 1e-14);
  double q[3] = {0, 0, 0};
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k) q[k] += s.bary[j] * mesh.node(s.nodes[j])[k];
  EXPECT_NEAR(q[0], 1.0, 1e-14);
  EXPECT_NEAR(q[2], 2.0, 1e-14);
}

}  // namespace
}  // namespace tetmesh::locate
