#include "mesh/mesh_builders.hpp"

#include <algorithm>
#include <utility>

namespace tetmesh {

MeshArrays structured_box_mesh(int nx, int ny, int nz, double jitter, uint32_t seed) {
  MeshArrays m;
  auto id = [&](int i, int j, int k) {
    return static_cast<int32_t>((k * (ny + 1) + j) * (nx + 1) + i);
  };
  uint32_t state = seed * 2654435761u + 1u;
  auto next_unit = [&state]() {  // xorshift32: deterministic on every platform
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    return static_cast<double>(state) / 4294967296.0;
  };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        double p[3] = {static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)};
        const bool interior = i > 0 && i < nx && j > 0 && j < ny && k > 0 && k < nz;
        for (double& c : p) {
          const double r = next_unit();
          if (interior) c += jitter * (2 * r - 1);
        }
        m.xyz.insert(m.xyz.end(), p, p + 3);
      }
  const int axes[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& order : axes) {
          int c[3] = {i, j, k};
          int32_t t[4];
          t[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[order[s]];
            t[s + 1] = id(c[0], c[1], c[2]);
          }
          // det(e_a, e_a + e_b, e_a + e_b + e_c) is the sign of the axis permutation; decided
          // on the lattice so jitter cannot flip the choice.
          const int inversions =
              (order[0] > order[1]) + (order[0] > order[2]) + (order[1] > order[2]);
          if (inversions % 2) std::swap(t[2], t[3]);
          m.tets.insert(m.tets.end(), t, t + 4);
          m.tet_refs.push_back(0);
        }
  return m;
}

}  // namespace tetmesh
