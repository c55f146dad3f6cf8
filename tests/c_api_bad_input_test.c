/* Bad input to the solver-loop entry points gets a clear error (issue 8, "Done means"), one
 * group a case, through the C API only:
 *  - a size <= 0, NaN or infinite (nodal, uniform and callback sizings);
 *  - a nodal sizing that does not cover the mesh being adapted;
 *  - a field array of the wrong length: the transfer functions take the source's length
 *    (src_count) and the destination's capacity (dst_capacity), so a count that disagrees
 *    with the meshes is refused; what cannot be checked is a caller whose array is shorter
 *    than the count it passes (C has no array lengths);
 *  - a displacement that would move a fixed node through the boundary.
 * Every refused call leaves its outputs and the mesh as they were. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "grid_mesh.h"
#include "tetmesh.h"

/* An n^3 grid of unit cubes (no jitter), index base 0. */
static tetmesh_t* make_cube(int n) {
  grid_mesh g = {0, 0, NULL, NULL};
  tetmesh_t* mesh = NULL;
  CHECK(grid_mesh_make(&g, n, 0.0, 1) == 0);
  CHECK_OK(tetmesh_create(&mesh, 0, g.nnodes, g.xyz, g.ntets, g.tets, NULL));
  grid_mesh_free(&g);
  return mesh;
}

static int64_t node_count(const tetmesh_t* mesh) {
  int64_t nnodes = 0, ntets = 0;
  CHECK_OK(tetmesh_get_sizes(mesh, &nnodes, &ntets));
  return nnodes;
}

static void nan_size(int64_t n, const double* xyz, double* h, void* user_data) {
  int64_t i;
  (void)xyz;
  (void)user_data;
  for (i = 0; i < n; ++i) h[i] = i == 0 ? NAN : 0.8;
}

static void test_bad_sizes(void) {
  tetmesh_t *mesh = make_cube(2), *out = NULL;
  tetmesh_sizing_t *s = NULL, *cb = NULL;
  const int64_t n = node_count(mesh);
  double* h = (double*)malloc(sizeof(double) * (size_t)n);
  const double bad[4] = {0.0, -0.5, NAN, INFINITY};
  int64_t i;
  int b;
  for (b = 0; b < 4; ++b) {
    for (i = 0; i < n; ++i) h[i] = 0.8;
    h[7] = bad[b];
    CHECK_FAILS_WITH(tetmesh_sizing_create_nodal(mesh, n, h, NULL, &s),
                     TETMESH_ERROR_INVALID_ARGUMENT, "node 7");
    CHECK(s == NULL);
    CHECK_FAILS(tetmesh_sizing_create_uniform(bad[b], NULL, &s), TETMESH_ERROR_INVALID_ARGUMENT);
    CHECK(s == NULL);
  }
  CHECK_OK(tetmesh_sizing_create_callback(nan_size, NULL, NULL, &cb));
  CHECK_FAILS_WITH(tetmesh_adapt(mesh, cb, NULL, NULL, NULL, NULL, &out),
                   TETMESH_ERROR_INVALID_ARGUMENT, "nan");
  CHECK(out == NULL);
  tetmesh_sizing_destroy(cb);
  free(h);
  tetmesh_destroy(mesh);
}

/* Nodal sizes given on [0,2]^3 do not cover a mesh of [0,3]^3; they do cover their own mesh. */
static void test_sizing_not_covering(void) {
  tetmesh_t *small = make_cube(2), *big = make_cube(3), *out = NULL;
  tetmesh_sizing_t* s = NULL;
  const int64_t n = node_count(small);
  double* h = (double*)malloc(sizeof(double) * (size_t)n);
  int64_t i;
  tetmesh_status st;
  for (i = 0; i < n; ++i) h[i] = 0.9;
  CHECK_OK(tetmesh_sizing_create_nodal(small, n, h, NULL, &s));
  CHECK_FAILS_WITH(tetmesh_adapt(big, s, NULL, NULL, NULL, NULL, &out),
                   TETMESH_ERROR_INVALID_ARGUMENT, "sizing does not cover the mesh: node ");
  CHECK(strstr(tetmesh_last_error(), "outside the box [0, 2]") != NULL);
  CHECK(out == NULL);
  st = tetmesh_adapt(small, s, NULL, NULL, NULL, NULL, &out);
  CHECK(st == TETMESH_OK || st == TETMESH_STOPPED_EARLY);
  CHECK_OK(tetmesh_check(out, NULL));
  tetmesh_destroy(out);
  tetmesh_sizing_destroy(s);
  free(h);
  tetmesh_destroy(big);
  tetmesh_destroy(small);
}

/* Wrong lengths of nodal and cell field arrays, by the counts the functions take. */
static void test_field_lengths(void) {
  tetmesh_t *from = make_cube(2), *to = make_cube(3);
  int64_t nf = 0, tf = 0, nt = 0, tt = 0, i, outside = -7;
  double *src, *dst, *csrc, *cdst;
  CHECK_OK(tetmesh_get_sizes(from, &nf, &tf));
  CHECK_OK(tetmesh_get_sizes(to, &nt, &tt));
  src = (double*)malloc(sizeof(double) * 3 * (size_t)nf);
  dst = (double*)malloc(sizeof(double) * 3 * (size_t)nt);
  csrc = (double*)malloc(sizeof(double) * 2 * (size_t)tf);
  cdst = (double*)malloc(sizeof(double) * 2 * (size_t)tt);
  for (i = 0; i < 3 * nf; ++i) src[i] = (double)i;
  for (i = 0; i < 3 * nt; ++i) dst[i] = -1;
  for (i = 0; i < 2 * tf; ++i) csrc[i] = (double)i;
  /* src_count: one field too short, one component short, one too long. */
  CHECK_FAILS_WITH(tetmesh_transfer_nodal(from, to, 3, 3 * nf - 3, src, 3 * nt, dst, &outside),
                   TETMESH_ERROR_INVALID_ARGUMENT, "src_count = ");
  CHECK_FAILS_WITH(tetmesh_transfer_nodal(from, to, 3, 3 * nf - 1, src, 3 * nt, dst, &outside),
                   TETMESH_ERROR_INVALID_ARGUMENT, "src_count = ");
  CHECK_FAILS_WITH(tetmesh_transfer_nodal(from, to, 2, 3 * nf, src, 3 * nt, dst, &outside),
                   TETMESH_ERROR_INVALID_ARGUMENT, "src_count = ");
  /* The destination too small by one value; a negative count. */
  CHECK_FAILS_WITH(tetmesh_transfer_nodal(from, to, 3, 3 * nf, src, 3 * nt - 1, dst, &outside),
                   TETMESH_ERROR_BUFFER_TOO_SMALL, "dst_capacity = ");
  CHECK_FAILS(tetmesh_transfer_nodal(from, to, 3, -1, src, 3 * nt, dst, &outside),
              TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS_WITH(tetmesh_transfer_nodal(from, to, -2, 3 * nf, src, 3 * nt, dst, &outside),
                   TETMESH_ERROR_INVALID_ARGUMENT, "ncomp = -2");
  CHECK(outside == -7);
  for (i = 0; i < 3 * nt; ++i) CHECK(dst[i] == -1);
  CHECK_FAILS_WITH(tetmesh_transfer_cell(from, to, 2, 2 * tf - 1, csrc, 2 * tt, cdst),
                   TETMESH_ERROR_INVALID_ARGUMENT, "src_count = ");
  CHECK_FAILS_WITH(tetmesh_transfer_cell(from, to, 2, 2 * tf, csrc, 2 * tt - 1, cdst),
                   TETMESH_ERROR_BUFFER_TOO_SMALL, "dst_capacity = ");
  /* The right counts work, a bigger destination too. */
  CHECK_OK(tetmesh_transfer_nodal(from, to, 3, 3 * nf, src, 3 * nt, dst, &outside));
  CHECK_OK(tetmesh_transfer_cell(from, to, 2, 2 * tf, csrc, 2 * tt, cdst));
  free(src);
  free(dst);
  free(csrc);
  free(cdst);
  tetmesh_destroy(to);
  tetmesh_destroy(from);
}

/* A fixed node pushed out through the box, a fixed interior node too: refused, mesh unchanged.
 * Inside the box the same node may move. */
static void test_displace_through_boundary(void) {
  tetmesh_t* mesh = make_cube(3);
  const int64_t n = node_count(mesh);
  double* xyz = (double*)malloc(sizeof(double) * 3 * (size_t)n);
  double* after = (double*)malloc(sizeof(double) * 3 * (size_t)n);
  double* disp = (double*)calloc(3 * (size_t)n, sizeof(double));
  double achieved = -1;
  int32_t fixed[2] = {-1, -1};
  int64_t i;
  tetmesh_status st;
  CHECK_OK(tetmesh_get_nodes(mesh, n, xyz));
  for (i = 0; i < n; ++i) {
    const double* p = xyz + 3 * i;
    if (p[0] == 2 && p[1] == 1 && p[2] == 1) fixed[0] = (int32_t)i; /* interior */
    if (p[0] == 3 && p[1] == 1 && p[2] == 2) fixed[1] = (int32_t)i; /* on the face x = 3 */
  }
  CHECK(fixed[0] >= 0 && fixed[1] >= 0);
  CHECK_OK(tetmesh_set_fixed_nodes(mesh, 2, fixed));
  disp[3 * fixed[0]] = 2.5; /* x = 4.5: through the face x = 3 */
  CHECK_FAILS_WITH(tetmesh_displace(mesh, n, disp, NULL, &achieved), TETMESH_ERROR_INVALID_ARGUMENT,
                   "would move through the boundary");
  disp[3 * fixed[0]] = 0;
  disp[3 * fixed[1] + 1] = 0.5; /* along its face: fine ... */
  disp[3 * fixed[1]] = -4;      /* ... but not through the opposite face x = 0 */
  CHECK_FAILS_WITH(tetmesh_displace(mesh, n, disp, NULL, &achieved), TETMESH_ERROR_INVALID_ARGUMENT,
                   "would move through the boundary");
  CHECK_OK(tetmesh_get_nodes(mesh, n, after));
  CHECK(memcmp(after, xyz, sizeof(double) * 3 * (size_t)n) == 0);
  memset(disp, 0, sizeof(double) * 3 * (size_t)n);
  disp[3 * fixed[0]] = 0.3;
  st = tetmesh_displace(mesh, n, disp, NULL, &achieved);
  CHECK(st == TETMESH_OK);
  CHECK(achieved == 1.0);
  CHECK_OK(tetmesh_check(mesh, NULL));
  CHECK_OK(tetmesh_get_nodes(mesh, n, after));
  CHECK(after[3 * fixed[0]] == 2.3);
  free(xyz);
  free(after);
  free(disp);
  tetmesh_destroy(mesh);
}

int main(void) {
  test_bad_sizes();
  test_sizing_not_covering();
  test_field_lengths();
  test_displace_through_boundary();
  return check_summary("c_api_bad_input_test");
}
