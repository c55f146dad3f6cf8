/* The smallest real user of an installed tetmesh: one tet, its cost, the version check.
 * Built twice by tests/install_consume_test.sh (find_package and pkg-config). Exit 0 = ok. */
#include <math.h>
#include <stdio.h>
#include <tetmesh.h>

int main(void) {
  /* The right-angle corner tet: c_W = 0.18350342 (docs/architecture.md, Quality). */
  static const double xyz[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  static const int32_t tet[4] = {0, 1, 2, 3};
  tetmesh_t* mesh = NULL;
  double max_cost = -1, per_tet[1] = {-1};
  int64_t nnodes = 0, ntets = 0;
  tetmesh_status st;
  const int v = tetmesh_version();

  /* Run-time check that the library loaded is the one the header describes. Pre-1.0 every
   * minor release may change the ABI, so the whole number must match (from 1.0 on, same
   * major and at least the header's minor would do). */
  if (v != TETMESH_VERSION_NUMBER) {
    fprintf(stderr, "consumer: tetmesh_version() = %d, header %d\n", v, TETMESH_VERSION_NUMBER);
    return 1;
  }
  st = tetmesh_create(&mesh, 0, 4, xyz, 1, tet, NULL);
  if (st != TETMESH_OK) {
    fprintf(stderr, "consumer: tetmesh_create: %s: %s\n", tetmesh_status_string(st),
            tetmesh_last_error());
    return 1;
  }
  st = tetmesh_cost(mesh, 1, per_tet, &max_cost);
  if (st != TETMESH_OK || fabs(max_cost - 0.18350342) > 1e-7 || per_tet[0] != max_cost) {
    fprintf(stderr, "consumer: tetmesh_cost: %s, max %.9f, per tet %.9f\n",
            tetmesh_status_string(st), max_cost, per_tet[0]);
    tetmesh_destroy(mesh);
    return 1;
  }
  st = tetmesh_get_sizes(mesh, &nnodes, &ntets);
  tetmesh_destroy(mesh);
  if (st != TETMESH_OK || nnodes != 4 || ntets != 1) {
    fprintf(stderr, "consumer: tetmesh_get_sizes: %s\n", tetmesh_status_string(st));
    return 1;
  }
  printf("consumer: tetmesh %d.%d.%d (library %d), one tet, cost %.8f: ok\n", TETMESH_VERSION_MAJOR,
         TETMESH_VERSION_MINOR, TETMESH_VERSION_PATCH, v, max_cost);
  return 0;
}
