/* The "Use from C" example of the README, verbatim between the BEGIN/END markers, run by
 * CTest: a solver hands over its arrays, pins a node, optimizes and reads the result back. */
#include <stdio.h>
#include <string.h>

#include "tetmesh.h"

#define EXPECT(cond)                                                     \
  do {                                                                   \
    if (!(cond)) {                                                       \
      fprintf(stderr, "%s:%d: failed: %s\n", __FILE__, __LINE__, #cond); \
      return 1;                                                          \
    }                                                                    \
  } while (0)

int main(void) {
  /* BEGIN README */
  /* An octahedron split into 4 tets around the long axis 0-1 (1-based, as a Fortran code
   * would store it): a 4-4 flip makes it better. */
  double xyz[6 * 3] = {0, 0, -1.5, 0, 0, 1.5, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0};
  int32_t tets[4 * 4] = {1, 2, 3, 4, 1, 2, 4, 5, 1, 2, 5, 6, 1, 2, 6, 3};
  tetmesh_t* mesh = NULL;
  if (tetmesh_create(&mesh, 1, 6, xyz, 4, tets, NULL) != TETMESH_OK) {
    fprintf(stderr, "create: %s\n", tetmesh_last_error());
    return 1;
  }
  int32_t fixed[1] = {3};
  tetmesh_set_fixed_nodes(mesh, 1, fixed);

  tetmesh_options_t* options = NULL;
  tetmesh_options_create(&options);
  tetmesh_options_set_int(options, "cycles", 20);
  tetmesh_options_set_real(options, "threshold", 0.3);

  tetmesh_report report;
  report.struct_size = sizeof report;
  tetmesh_status status = tetmesh_optimize(mesh, options, &report, NULL, NULL);
  if (status < 0) fprintf(stderr, "optimize: %s\n", tetmesh_last_error());
  printf("max WCN %.3f -> %.3f, %lld 4-4 flips, stopped: %s\n", report.initial_max_wcn,
         report.final_max_wcn, (long long)report.flips_4_4,
         tetmesh_stop_reason_string(report.stop_reason));

  int64_t nnodes = 0, ntets = 0;
  tetmesh_get_sizes(mesh, &nnodes, &ntets);
  double new_xyz[6 * 3];
  int32_t new_tets[16 * 4];
  tetmesh_get_nodes(mesh, new_xyz);
  tetmesh_get_tets(mesh, new_tets, NULL);
  tetmesh_options_destroy(options);
  tetmesh_destroy(mesh);
  /* END README */

  EXPECT(status >= 0);
  EXPECT(nnodes == 6 && ntets == 4);
  EXPECT(report.flips_4_4 == 1);
  EXPECT(report.final_max_wcn < report.initial_max_wcn);
  EXPECT(memcmp(&new_xyz[3 * 2], &xyz[3 * 2], 3 * sizeof(double)) == 0); /* node 3 pinned */
  return 0;
}
