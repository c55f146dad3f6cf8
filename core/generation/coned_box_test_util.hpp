// Test meshes of the apex stages: boxes whose 12 boundary triangles (tag 3) are coned from one
// interior node, and the tagged boundary as a set to compare before and after.
#pragma once

#include <algorithm>
#include <cstdint>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include "common/geometry.hpp"
#include "mesh/tet_mesh.hpp"

namespace tetmesh::generation::test_util {

// The boundary triangles of a box with corners c = i + 2j + 4k at (length i, j, k).
inline const std::vector<int32_t>& box_triangles() {
  static const std::vector<int32_t> kBoxTriangles = {0, 1, 3, 0, 3, 2, 4, 5, 7, 4, 7, 6,
                                                     0, 1, 5, 0, 5, 4, 2, 3, 7, 2, 7, 6,
                                                     0, 2, 6, 0, 6, 4, 1, 3, 7, 1, 7, 5};
  return kBoxTriangles;
}

inline std::vector<double> box_corners(double length) {
  std::vector<double> xyz;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) xyz.insert(xyz.end(), {length * i, 1.0 * j, 1.0 * k});
  return xyz;
}

// The box's tets given, its boundary triangles tagged 3.
inline TetMesh tagged_box_mesh(std::vector<double> xyz, std::vector<int32_t> tets) {
  TetMesh m = TetMesh::from_arrays(std::move(xyz), std::move(tets), {});
  m.set_boundary_triangles(box_triangles(), std::vector<int32_t>(12, 3));
  return m;
}

// A box (length, 1, 1) coned from one interior node at `inner`: 12 tets, one boundary face
// each, all sharing the one movable node 8.
inline TetMesh coned_box(double length, const double inner[3]) {
  std::vector<double> xyz = box_corners(length);
  xyz.insert(xyz.end(), inner, inner + 3);
  const std::vector<int32_t>& tris = box_triangles();
  std::vector<int32_t> tets;
  for (size_t f = 0; f < 12; ++f) {
    int32_t n[4] = {tris[3 * f], tris[3 * f + 1], tris[3 * f + 2], 8};
    if (tet_volume(&xyz[3 * n[0]], &xyz[3 * n[1]], &xyz[3 * n[2]], &xyz[3 * n[3]]) < 0)
      std::swap(n[1], n[2]);
    tets.insert(tets.end(), n, n + 4);
  }
  return tagged_box_mesh(std::move(xyz), std::move(tets));
}

// Boundary triangles (sorted nodes) with their tags.
using TaggedTriangle = std::tuple<int32_t, int32_t, int32_t, int32_t>;

inline std::set<TaggedTriangle> tagged_boundary(const TetMesh& m) {
  std::vector<int32_t> tris, tags;
  m.boundary_faces(tris, tags);
  std::set<TaggedTriangle> out;
  for (size_t i = 0; i < tags.size(); ++i) {
    int32_t n[3] = {tris[3 * i], tris[3 * i + 1], tris[3 * i + 2]};
    std::sort(n, n + 3);
    out.insert({n[0], n[1], n[2], tags[i]});
  }
  return out;
}

}  // namespace tetmesh::generation::test_util
