// Test support for core/insertion: local Delaunay check and random points.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "geometry/predicates.hpp"
#include "mesh/tet_mesh.hpp"

namespace tetmesh::insertion_test {

// Empty if every interior (untagged) face is locally Delaunay under the perturbed insphere:
// the apex across the face is outside the tet's circumsphere.
inline std::string first_non_delaunay_face(const TetMesh& m) {
  for (int32_t t = 0; t < m.tet_slot_count(); ++t) {
    if (!m.tet_alive(t)) continue;
    const int32_t* n = m.tet(t);
    for (int f = 0; f < 4; ++f) {
      const int32_t nb = m.neighbor(t, f);
      if (nb < 0 || m.face_is_boundary(t, f)) continue;
      const int32_t apex = m.tet(nb >> 2)[nb & 3];
      if (geometry::insphere(m.node(n[0]), m.node(n[1]), m.node(n[2]), m.node(n[3]),
                             m.node(apex)) >= 0)
        return "tet " + std::to_string(t) + " face " + std::to_string(f) + " apex " +
               std::to_string(apex);
    }
  }
  return {};
}

inline std::vector<double> random_points(size_t n, uint32_t seed, double lo = 0, double hi = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<double> xyz(3 * n);
  for (double& x : xyz) x = u(rng);
  return xyz;
}

}  // namespace tetmesh::insertion_test
