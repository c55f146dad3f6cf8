/* ABI 0.2 guards from C99: array getters take a capacity in items and answer
 * TETMESH_ERROR_BUFFER_TOO_SMALL (needed size in the message, nothing written) instead of
 * overflowing; every enum the caller passes is an int, range-checked before any cast (run under
 * UBSan: tetmesh_tet_measure(h, 99, ...) was undefined behaviour); status strings know every
 * status. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "grid_mesh.h"
#include "tetmesh.h"

#define SENTINEL_I 0x5a5a5a5a
#define SENTINEL_D -12345.0

static tetmesh_t* grid_handle(int n, int base) {
  grid_mesh g;
  tetmesh_t* h = NULL;
  int64_t i;
  if (grid_mesh_make(&g, n, 0.3, 777u) != 0) return NULL;
  for (i = 0; i < 4 * g.ntets; ++i) g.tets[i] += base;
  CHECK_OK(tetmesh_create(&h, base, g.nnodes, g.xyz, g.ntets, g.tets, NULL));
  grid_mesh_free(&g);
  return h;
}

static int all_int(const int32_t* a, size_t n, int32_t v) {
  size_t i;
  for (i = 0; i < n; ++i)
    if (a[i] != v) return 0;
  return 1;
}

static int all_double(const double* a, size_t n, double v) {
  size_t i;
  for (i = 0; i < n; ++i)
    if (a[i] != v) return 0;
  return 1;
}

static void fill_int(int32_t* a, size_t n) {
  size_t i;
  for (i = 0; i < n; ++i) a[i] = SENTINEL_I;
}

static void fill_double(double* a, size_t n) {
  size_t i;
  for (i = 0; i < n; ++i) a[i] = SENTINEL_D;
}

/* capacity < needed: BUFFER_TOO_SMALL naming the needed size, nothing written; equal or larger:
 * ok; negative: invalid argument. */
static void test_getters_refuse_small_buffers(void) {
  tetmesh_t* h = grid_handle(3, 1);
  int64_t nn = 0, nt = 0, ntri = 0, nfixed = 0;
  char expect[128];
  double* xyz;
  int32_t *tets, *refs, *tris, *tags;
  double* values;
  double max_cost = SENTINEL_D;
  const int32_t fixed[3] = {1, 5, 9};
  int32_t fixed_back[4];
  if (!h) return;
  CHECK_OK(tetmesh_get_sizes(h, &nn, &nt));
  CHECK_OK(tetmesh_get_boundary_sizes(h, &ntri));
  xyz = malloc(sizeof(double) * 3 * (size_t)(nn + 1));
  tets = malloc(sizeof(int32_t) * 4 * (size_t)(nt + 1));
  refs = malloc(sizeof(int32_t) * (size_t)(nt + 1));
  tris = malloc(sizeof(int32_t) * 3 * (size_t)(ntri + 1));
  tags = malloc(sizeof(int32_t) * (size_t)(ntri + 1));
  values = malloc(sizeof(double) * (size_t)(nt + 1));

  fill_double(xyz, 3 * (size_t)(nn + 1));
  snprintf(expect, sizeof expect,
           "tetmesh_get_nodes: capacity = %lld nodes is too small, the mesh has %lld nodes",
           (long long)(nn - 1), (long long)nn);
  CHECK_FAILS_WITH(tetmesh_get_nodes(h, nn - 1, xyz), TETMESH_ERROR_BUFFER_TOO_SMALL, expect);
  CHECK(all_double(xyz, 3 * (size_t)(nn + 1), SENTINEL_D));
  CHECK_OK(tetmesh_get_nodes(h, nn, xyz));
  CHECK(xyz[3 * nn] == SENTINEL_D); /* not one past */
  CHECK_OK(tetmesh_get_nodes(h, nn + 1, xyz));
  CHECK_FAILS_WITH(tetmesh_get_nodes(h, -1, xyz), TETMESH_ERROR_INVALID_ARGUMENT, "capacity = -1");

  fill_int(tets, 4 * (size_t)(nt + 1));
  fill_int(refs, (size_t)(nt + 1));
  snprintf(expect, sizeof expect,
           "tetmesh_get_tets: capacity = 10 tets is too small, the mesh has %lld tets",
           (long long)nt);
  CHECK_FAILS_WITH(tetmesh_get_tets(h, 10, tets, refs), TETMESH_ERROR_BUFFER_TOO_SMALL, expect);
  CHECK(all_int(tets, 4 * (size_t)(nt + 1), SENTINEL_I) &&
        all_int(refs, (size_t)(nt + 1), SENTINEL_I));
  CHECK_OK(tetmesh_get_tets(h, nt, tets, refs));
  CHECK(tets[4 * nt] == SENTINEL_I && refs[nt] == SENTINEL_I);
  CHECK_FAILS(tetmesh_get_tets(h, -5, tets, NULL), TETMESH_ERROR_INVALID_ARGUMENT);

  fill_int(tris, 3 * (size_t)(ntri + 1));
  snprintf(expect, sizeof expect,
           "capacity = %lld triangles is too small, the mesh has %lld triangles",
           (long long)(ntri - 1), (long long)ntri);
  CHECK_FAILS_WITH(tetmesh_get_boundary(h, ntri - 1, tris, tags), TETMESH_ERROR_BUFFER_TOO_SMALL,
                   expect);
  CHECK(all_int(tris, 3 * (size_t)(ntri + 1), SENTINEL_I));
  CHECK_OK(tetmesh_get_boundary(h, ntri, tris, NULL));
  CHECK(tris[3 * ntri] == SENTINEL_I);

  CHECK_OK(tetmesh_set_fixed_nodes(h, 3, fixed));
  CHECK_OK(tetmesh_get_fixed_node_count(h, &nfixed));
  CHECK(nfixed == 3);
  fill_int(fixed_back, 4);
  CHECK_FAILS_WITH(tetmesh_get_fixed_nodes(h, 2, fixed_back), TETMESH_ERROR_BUFFER_TOO_SMALL,
                   "capacity = 2 nodes is too small, the mesh has 3 nodes");
  CHECK(all_int(fixed_back, 4, SENTINEL_I));
  CHECK_OK(tetmesh_get_fixed_nodes(h, 3, fixed_back));
  CHECK(fixed_back[0] == 1 && fixed_back[1] == 5 && fixed_back[2] == 9 &&
        fixed_back[3] == SENTINEL_I);

  fill_double(values, (size_t)(nt + 1));
  CHECK_FAILS_WITH(tetmesh_cost(h, nt - 1, values, &max_cost), TETMESH_ERROR_BUFFER_TOO_SMALL,
                   "tetmesh_cost: capacity");
  CHECK(all_double(values, (size_t)(nt + 1), SENTINEL_D) && max_cost == SENTINEL_D);
  CHECK_OK(tetmesh_cost(h, 0, NULL, &max_cost)); /* no per-tet array: capacity ignored */
  CHECK_OK(tetmesh_cost(h, -1, NULL, &max_cost));
  CHECK_OK(tetmesh_cost(h, nt, values, &max_cost));
  CHECK(values[nt] == SENTINEL_D && max_cost > 0 && max_cost < 1);
  fill_double(values, (size_t)(nt + 1));
  CHECK_FAILS_WITH(tetmesh_tet_measure(h, TETMESH_MEASURE_VOLUME, 0, values),
                   TETMESH_ERROR_BUFFER_TOO_SMALL, "tetmesh_tet_measure: capacity = 0 tets");
  CHECK(all_double(values, (size_t)(nt + 1), SENTINEL_D));
  CHECK_OK(tetmesh_tet_measure(h, TETMESH_MEASURE_VOLUME, nt, values));
  CHECK(values[0] > 0 && values[nt] == SENTINEL_D);
  free(xyz);
  free(tets);
  free(refs);
  free(tris);
  free(tags);
  free(values);
  tetmesh_destroy(h);
}

/* The tet count changes on optimize: a buffer sized before is checked against the count after
 * (before 0.2 the copy overflowed silently with status 0). */
static void test_buffer_sized_before_optimize_is_checked(void) {
  tetmesh_t* h = grid_handle(4, 0);
  tetmesh_options_t* o = NULL;
  int64_t nn = 0, nt0 = 0, nt1 = 0;
  int32_t* tets;
  tetmesh_status st;
  if (!h) return;
  CHECK_OK(tetmesh_get_sizes(h, &nn, &nt0));
  tets = malloc(sizeof(int32_t) * 4 * (size_t)nt0);
  CHECK_OK(tetmesh_options_create(&o));
  CHECK_OK(tetmesh_options_set_real(o, "threshold", 0.05));
  st = tetmesh_optimize(h, o, NULL, NULL, NULL);
  CHECK(st == TETMESH_OK || st == TETMESH_STOPPED_EARLY);
  CHECK_OK(tetmesh_get_sizes(h, &nn, &nt1));
  if (nt1 > nt0)
    CHECK_FAILS(tetmesh_get_tets(h, nt0, tets, NULL), TETMESH_ERROR_BUFFER_TOO_SMALL);
  else
    CHECK_OK(tetmesh_get_tets(h, nt0, tets, NULL));
  CHECK_FAILS(tetmesh_get_tets(h, nt1 - 1, tets, NULL), TETMESH_ERROR_BUFFER_TOO_SMALL);
  CHECK_OK(tetmesh_check(h, NULL));
  free(tets);
  tetmesh_options_destroy(o);
  tetmesh_destroy(h);
}

/* Enums arrive as int and are range-checked before the cast (UBSan aborted on 99 before). */
static void test_enums_out_of_range_are_refused(void) {
  tetmesh_t* h = grid_handle(1, 0);
  double v[6];
  int bad[4] = {99, -1, TETMESH_MEASURE_REGION + 1, INT32_MIN};
  int i;
  if (!h) return;
  for (i = 0; i < 4; ++i) {
    fill_double(v, 6);
    CHECK_FAILS_WITH(tetmesh_tet_measure(h, bad[i], 6, v), TETMESH_ERROR_INVALID_ARGUMENT,
                     "is out of range [0, 6] (a tetmesh_measure)");
    CHECK(all_double(v, 6, SENTINEL_D));
  }
  for (i = TETMESH_MEASURE_WCN; i <= TETMESH_MEASURE_REGION; ++i)
    CHECK_OK(tetmesh_tet_measure(h, i, 6, v));
  CHECK(strcmp(tetmesh_status_string(99), "unknown status") == 0);
  CHECK(strcmp(tetmesh_status_string(-9), "unknown status") == 0);
  CHECK(strcmp(tetmesh_status_string(INT32_MIN), "unknown status") == 0);
  CHECK(strcmp(tetmesh_status_string(TETMESH_ERROR_BUFFER_TOO_SMALL), "buffer too small") == 0);
  CHECK(strcmp(tetmesh_status_string(TETMESH_ERROR_INTERNAL), "internal error") == 0);
  CHECK(strcmp(tetmesh_status_string(TETMESH_STOPPED_EARLY), "stopped early") == 0);
  CHECK(strcmp(tetmesh_stop_reason_string(99), "unknown") == 0);
  CHECK(strcmp(tetmesh_stop_reason_string(-1), "unknown") == 0);
  CHECK(strcmp(tetmesh_stop_reason_string(TETMESH_STOP_CYCLE_LIMIT), "cycle_limit") == 0);
  CHECK_FAILS(tetmesh_set_log_callback(h, NULL, NULL, 99), TETMESH_ERROR_INVALID_ARGUMENT);
  tetmesh_destroy(h);
}

int main(void) {
  test_getters_refuse_small_buffers();
  test_buffer_sized_before_optimize_is_checked();
  test_enums_out_of_range_are_refused();
  return check_summary("c_api_buffers_test");
}
