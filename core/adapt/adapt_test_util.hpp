// Test support of core/adapt: grid meshes with tagged sides, an analytic graded sizing, and
// the invariants every adaptation step must keep.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

#include "mesh/mesh_builders.hpp"
#include "mesh/tet_mesh.hpp"
#include "quality/quality.hpp"
#include "sizing/sizing_field.hpp"

namespace tetmesh::adapt_test {

// h(x) = h0 + slope * x[axis]: graded along one axis, with hgrad = 1 + |slope|.
class LinearSizing final : public sizing::SizingField {
 public:
  LinearSizing(double h0, double slope, int axis, double extent)
      : h0_(h0), slope_(slope), axis_(axis), extent_(extent) {}
  double size_at(const double p[3]) const override { return h0_ + slope_ * p[axis_]; }
  double hmin() const override { return std::min(h0_, h0_ + slope_ * extent_); }
  double hmax() const override { return std::max(h0_, h0_ + slope_ * extent_); }
  double hgrad() const override { return 1.0 + std::fabs(slope_); }

 private:
  double h0_, slope_;
  int axis_;
  double extent_;
};

// An n^3 grid of unit cubes (jittered inside), its sides tagged 1..6 (x-, x+, y-, y+, z-,
// z+); with two_regions, the tets with centroid x < n/2 get region 1, the others 2.
inline TetMesh tagged_box(int n, double jitter, bool two_regions = false) {
  MeshArrays a = structured_box_mesh(n, n, n, jitter);
  if (two_regions) {
    for (size_t t = 0; t < a.tet_refs.size(); ++t) {
      double cx = 0;
      for (int i = 0; i < 4; ++i) cx += 0.25 * a.xyz[3 * a.tets[4 * t + i]];
      a.tet_refs[t] = cx < 0.5 * n ? 1 : 2;
    }
  }
  TetMesh m = TetMesh::from_arrays(a.xyz, a.tets, a.tet_refs);
  std::vector<int32_t> tris, tags;
  m.boundary_faces(tris, tags);
  std::vector<int32_t> side_tags(tags.size());
  for (size_t i = 0; i < tags.size(); ++i) {
    side_tags[i] = 0;
    for (int k = 0; k < 3 && side_tags[i] == 0; ++k) {
      bool low = true, high = true;
      for (int j = 0; j < 3; ++j) {
        low = low && m.node(tris[3 * i + j])[k] == 0.0;
        high = high && m.node(tris[3 * i + j])[k] == double(n);
      }
      if (low) side_tags[i] = 2 * k + 1;
      if (high) side_tags[i] = 2 * k + 2;
    }
    if (side_tags[i] == 0) side_tags[i] = 7;  // the region interface
  }
  m.set_boundary_triangles(tris, side_tags);
  return m;
}

inline double triangle_area(const TetMesh& m, const int32_t* tri) {
  const double *a = m.node(tri[0]), *b = m.node(tri[1]), *c = m.node(tri[2]);
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2],
               z = u[0] * v[1] - u[1] * v[0];
  return 0.5 * std::sqrt(x * x + y * y + z * z);
}

// Boundary area per tag.
inline std::map<int32_t, double> area_by_tag(const TetMesh& m) {
  std::vector<int32_t> tris, tags;
  m.boundary_faces(tris, tags);
  std::map<int32_t, double> area;
  for (size_t i = 0; i < tags.size(); ++i) area[tags[i]] += triangle_area(m, &tris[3 * i]);
  return area;
}

// Volume per region.
inline std::map<int32_t, double> volume_by_region(const TetMesh& m) {
  std::map<int32_t, double> volume;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t)
    if (m.tet_alive(t)) volume[m.region(t)] += m.tet_volume(t);
  return volume;
}

inline void expect_maps_near(const std::map<int32_t, double>& a, const std::map<int32_t, double>& b,
                             double rel) {
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [key, value] : a) {
    ASSERT_TRUE(b.count(key)) << "key " << key;
    EXPECT_NEAR(b.at(key), value, rel * std::max(1.0, std::fabs(value))) << "key " << key;
  }
}

// The live tets whose WCN is above `bound`, in slot order.
inline std::vector<int32_t> tets_above(const TetMesh& m, double bound) {
  std::vector<int32_t> out;
  for (int32_t t = 0; t < m.tet_slot_count(); ++t)
    if (m.tet_alive(t) && quality::tet_wcn(m, t) > bound) out.push_back(t);
  return out;
}

// The mesh consistent, no tet inverted, every live tet of positive volume.
inline void expect_valid(const TetMesh& m) {
  const MeshCheck c = m.check();
  ASSERT_TRUE(c.ok) << c.message;
  EXPECT_EQ(m.inverted_count(), 0);
  for (int32_t t = 0; t < m.tet_slot_count(); ++t)
    if (m.tet_alive(t)) {
      EXPECT_GT(m.tet_volume(t), 0);
    }
}

}  // namespace tetmesh::adapt_test
