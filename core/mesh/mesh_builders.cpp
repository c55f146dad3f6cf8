// The C++ face of the tests' one grid generator (tests/grid_mesh.h, plain C): the engine's
// unit tests and the C tests build their grids with the same code.
#include "mesh/mesh_builders.hpp"

#include <string>

#include "common/status.hpp"
#include "grid_mesh.h"

namespace tetmesh {

MeshArrays structured_box_mesh(int nx, int ny, int nz, double jitter, uint32_t seed) {
  grid_mesh g;
  // grid_mesh moves a coordinate by at most half its jitter; ours moves it by up to `jitter`.
  // Above ~0.25 some seeds invert a tet: take the next seed then (deterministic).
  uint32_t s = seed;
  while (grid_mesh_make_box(&g, nx, ny, nz, 2 * jitter, s) != 0)
    if (++s - seed > 64)
      fail(Status::kInvalidArgument, "structured_box_mesh: jitter " + std::to_string(jitter) +
                                         " inverts a tet for every seed tried (or out of memory)");
  MeshArrays m;
  m.xyz.assign(g.xyz, g.xyz + 3 * g.nnodes);
  m.tets.assign(g.tets, g.tets + 4 * g.ntets);
  m.tet_refs.assign(static_cast<size_t>(g.ntets), 0);
  grid_mesh_free(&g);
  return m;
}

}  // namespace tetmesh
