/* tests/grid_mesh.h as a small shared library, so that the Python tests build their grids with
 * the same generator (same algorithm, same seeded jitter) as the C and C++ tests. Test-only: it
 * is never installed and is not part of libtetmesh. */
#include <string.h>

#include "grid_mesh.h"

#if defined(__GNUC__) || defined(__clang__)
#define GRID_EXPORT __attribute__((visibility("default")))
#else
#define GRID_EXPORT
#endif

/* Fills xyz (3 * (nx+1)(ny+1)(nz+1) doubles) and tets (4 * 6 nx ny nz ids, base 0). Returns 0,
 * or -1 when the jitter inverted a tet or memory ran out (the buffers are then untouched). */
GRID_EXPORT int grid_mesh_box_into(int nx, int ny, int nz, double jitter, uint32_t seed,
                                   double* xyz, int32_t* tets) {
  grid_mesh g;
  if (grid_mesh_make_box(&g, nx, ny, nz, jitter, seed) != 0) return -1;
  memcpy(xyz, g.xyz, sizeof(double) * 3 * (size_t)g.nnodes);
  memcpy(tets, g.tets, sizeof(int32_t) * 4 * (size_t)g.ntets);
  grid_mesh_free(&g);
  return 0;
}
