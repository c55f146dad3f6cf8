#include "transfer/field_transfer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "common/geometry.hpp"
#include "mesh/mesh_builders.hpp"

namespace tetmesh::transfer {
namespace {

// An n^3 grid of the unit cube, interior nodes jittered; the faces on z = 1 tagged 5.
TetMesh unit_cube(int n, uint32_t seed) {
  MeshArrays g = structured_box_mesh(n, n, n, 0.2, seed);
  for (double& x : g.xyz) x /= n;
  TetMesh mesh = TetMesh::from_arrays(g.xyz, g.tets, {});
  std::vector<int32_t> top;
  for (int32_t t = 0; t < mesh.tet_slot_count(); ++t)
    for (int f = 0; f < 4; ++f) {
      if (mesh.neighbor(t, f) >= 0) continue;
      bool on_top = true;
      for (const int j : kLocalFaceNodes[f]) on_top = on_top && mesh.node(mesh.tet(t)[j])[2] == 1.0;
      if (on_top)
        for (const int j : kLocalFaceNodes[f]) top.push_back(mesh.tet(t)[j]);
    }
  mesh.set_boundary_triangles(top, std::vector<int32_t>(top.size() / 3, 5));
  return mesh;
}

void linear(const double* p, double* f) {
  f[0] = 1 + 2 * p[0] - 3 * p[1] + 0.5 * p[2];
  f[1] = -4 * p[0] + p[2];
}

TEST(FieldTransfer, NodalTransferIsExactForLinearFields) {
  const TetMesh from = unit_cube(3, 2), to = unit_cube(5, 9);
  std::vector<double> src(2 * from.node_count()), dst(2 * to.node_count());
  for (int32_t v = 0; v < from.node_count(); ++v) linear(from.node(v), &src[2 * v]);
  const locate::MeshLocator old(from, true);
  EXPECT_EQ(transfer_nodal(old, to, 2, src.data(), dst.data()), 0);
  for (int32_t v = 0; v < to.node_count(); ++v) {
    double f[2];
    linear(to.node(v), f);
    EXPECT_NEAR(dst[2 * v], f[0], 1e-12) << v;
    EXPECT_NEAR(dst[2 * v + 1], f[1], 1e-12) << v;
  }
}

TEST(FieldTransfer, CoincidingNodesCopyTheirValuesExactly) {
  const TetMesh from = unit_cube(2, 4), to = unit_cube(4, 6);  // every corner of `from` is in `to`
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> src(from.node_count()), dst(to.node_count());
  for (double& s : src) s = u(rng);  // not linear: only a copy gives these values back
  const locate::MeshLocator old(from, true);
  transfer_nodal(old, to, 1, src.data(), dst.data());
  int copied = 0;
  for (int32_t w = 0; w < to.node_count(); ++w)
    for (int32_t v = 0; v < from.node_count(); ++v) {
      const double *a = from.node(v), *b = to.node(w);
      if (a[0] == b[0] && a[1] == b[1] && a[2] == b[2]) {
        EXPECT_EQ(dst[w], src[v]);
        ++copied;
      }
    }
  EXPECT_GE(copied, 8);
}

TEST(FieldTransfer, NodesOutsideAreClampedToTheNearestHullPointAndCounted) {
  const TetMesh from = unit_cube(3, 2);
  MeshArrays g = structured_box_mesh(2, 2, 2);
  for (double& x : g.xyz) x = x / 2 * 1.2 - 0.1;  // [-0.1, 1.1]^3: the hull nodes stick out
  const TetMesh to = TetMesh::from_arrays(g.xyz, g.tets, {});
  std::vector<double> src(from.node_count()), dst(to.node_count());
  for (int32_t v = 0; v < from.node_count(); ++v) src[v] = from.node(v)[0];  // f = x
  const locate::MeshLocator old(from, true);
  const int64_t outside = transfer_nodal(old, to, 1, src.data(), dst.data());
  EXPECT_EQ(outside, to.node_count() - 1);  // all but the centre node
  for (int32_t v = 0; v < to.node_count(); ++v)
    EXPECT_NEAR(dst[v], std::clamp(to.node(v)[0], 0.0, 1.0), 1e-12) << v;
}

// Regression: boundary nodes of a smaller mesh inside the old one were projected onto the old
// boundary of their tag instead of being interpolated where they are.
TEST(FieldTransfer, BoundaryNodesInsideTheOldMeshAreInterpolatedWhereTheyAre) {
  const TetMesh from = unit_cube(3, 2);
  MeshArrays g = structured_box_mesh(2, 2, 2);
  for (double& x : g.xyz) x = 0.25 + x / 4;  // [0.25, 0.75]^3, all boundary tags 0
  const TetMesh to = TetMesh::from_arrays(g.xyz, g.tets, {});
  std::vector<double> src(2 * from.node_count()), dst(2 * to.node_count());
  for (int32_t v = 0; v < from.node_count(); ++v) linear(from.node(v), &src[2 * v]);
  const locate::MeshLocator old(from, true);
  EXPECT_EQ(transfer_nodal(old, to, 2, src.data(), dst.data()), 0);
  for (int32_t v = 0; v < to.node_count(); ++v) {
    double f[2];
    linear(to.node(v), f);
    EXPECT_NEAR(dst[2 * v], f[0], 1e-12) << v;
  }
}

// Outside the old mesh a boundary node is clamped onto the old boundary with its own tag.
TEST(FieldTransfer, BoundaryNodesOutsideGoToTheOldBoundaryWithTheirTag) {
  const TetMesh from = unit_cube(2, 2);  // top z = 1 tagged 5, the rest 0
  // One tet above the old top, all its faces tagged 5: the sides of the old cube (tag 0) are
  // nearer to its apex than the old top is, but they carry another tag.
  TetMesh to = TetMesh::from_arrays({0.5, 0.5, 1.2, 0.9, 0.5, 1.2, 0.5, 0.9, 1.2, 0.5, 0.5, 1.6},
                                    {0, 2, 1, 3}, {});
  to.set_boundary_triangles({0, 1, 2, 0, 1, 3, 1, 2, 3, 0, 2, 3}, {5, 5, 5, 5});
  std::vector<double> src(from.node_count()), dst(to.node_count());
  for (int32_t v = 0; v < from.node_count(); ++v) src[v] = from.node(v)[2] + from.node(v)[0];
  const locate::MeshLocator old(from, true);
  EXPECT_EQ(transfer_nodal(old, to, 1, src.data(), dst.data()), 4);
  for (int32_t v = 0; v < to.node_count(); ++v)
    EXPECT_NEAR(dst[v], 1.0 + to.node(v)[0], 1e-12) << v;  // clamped to z = 1
}

TEST(FieldTransfer, CellValuesComeFromTheOldTetHoldingTheCentroid) {
  const TetMesh from = unit_cube(3, 2), to = unit_cube(4, 7);
  const locate::MeshLocator old(from, true);
  std::vector<double> src(2 * from.live_tet_count()), dst(2 * to.live_tet_count());
  for (size_t i = 0; i < src.size(); ++i) src[i] = static_cast<double>(i);
  transfer_cell(old, to, 2, src.data(), dst.data());
  for (int32_t t = 0; t < to.live_tet_count(); ++t) {
    double c[3] = {0, 0, 0};
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 3; ++k) c[k] += 0.25 * to.node(to.tet(t)[j])[k];
    const int32_t s = static_cast<int32_t>(dst[2 * t] / 2);
    ASSERT_EQ(dst[2 * t + 1], 2.0 * s + 1);
    // The centroid lies in old tet s (within the barycentric tolerance).
    const int32_t* v = from.tet(s);
    const double* x[4] = {from.node(v[0]), from.node(v[1]), from.node(v[2]), from.node(v[3])};
    const double total = orient3d(x[0], x[1], x[2], x[3]);
    for (int j = 0; j < 4; ++j) {
      const double* y[4] = {x[0], x[1], x[2], x[3]};
      y[j] = c;
      EXPECT_GE(orient3d(y[0], y[1], y[2], y[3]) / total, -1e-12) << t;
    }
  }
}

}  // namespace
}  // namespace tetmesh::transfer
