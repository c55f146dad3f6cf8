/* Pointers that are not live handles or option sets are refused without being followed
 * (the library's registry of live pointers, docs/c-abi.md), from every entry point that takes
 * one; destroying them is a harmless no-op. Run under ASan (-DTETMESH_SANITIZERS=address,
 * undefined): before the registry, a stale handle was a heap-use-after-free, destroying an
 * option set twice aborted in glibc ("double free detected") and a garbage pointer was
 * accepted as options. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "tetmesh.h"

#define NOT_LIVE "not a live tetmesh handle"
#define NOT_OPTIONS "not a live option set"

/* Every entry point that takes a handle, on `h`: all refused with INVALID_ARGUMENT. */
static void expect_all_rejected(tetmesh_t* h) {
  tetmesh_t* copy = NULL;
  int64_t n = 0, m = 0;
  double xyz[3], cost = 0;
  int32_t ids[4] = {0, 0, 0, 0};
  int base = 0;
  tetmesh_quality_stats q;
  q.struct_size = sizeof q;
  CHECK_FAILS_WITH(tetmesh_get_sizes(h, &n, &m), TETMESH_ERROR_INVALID_ARGUMENT, NOT_LIVE);
  CHECK_FAILS_WITH(tetmesh_get_nodes(h, 1, xyz), TETMESH_ERROR_INVALID_ARGUMENT, NOT_LIVE);
  CHECK_FAILS_WITH(tetmesh_get_tets(h, 1, ids, NULL), TETMESH_ERROR_INVALID_ARGUMENT, NOT_LIVE);
  CHECK_FAILS_WITH(tetmesh_get_boundary(h, 1, ids, NULL), TETMESH_ERROR_INVALID_ARGUMENT, NOT_LIVE);
  CHECK_FAILS_WITH(tetmesh_get_fixed_nodes(h, 1, ids), TETMESH_ERROR_INVALID_ARGUMENT, NOT_LIVE);
  CHECK_FAILS_WITH(tetmesh_cost(h, 0, NULL, &cost), TETMESH_ERROR_INVALID_ARGUMENT, NOT_LIVE);
  CHECK_FAILS_WITH(tetmesh_tet_measure(h, TETMESH_MEASURE_WCN, 1, xyz),
                   TETMESH_ERROR_INVALID_ARGUMENT, NOT_LIVE);
  CHECK_FAILS_WITH(tetmesh_quality(h, &q), TETMESH_ERROR_INVALID_ARGUMENT, NOT_LIVE);
  CHECK_FAILS_WITH(tetmesh_check(h, NULL), TETMESH_ERROR_INVALID_ARGUMENT, NOT_LIVE);
  CHECK_FAILS_WITH(tetmesh_clone(h, &copy), TETMESH_ERROR_INVALID_ARGUMENT, NOT_LIVE);
  CHECK(copy == NULL);
  CHECK_FAILS_WITH(tetmesh_set_fixed_nodes(h, 1, ids), TETMESH_ERROR_INVALID_ARGUMENT, NOT_LIVE);
  CHECK_FAILS_WITH(tetmesh_set_boundary(h, 1, ids, NULL), TETMESH_ERROR_INVALID_ARGUMENT, NOT_LIVE);
  CHECK_FAILS_WITH(tetmesh_set_index_base(h, 1), TETMESH_ERROR_INVALID_ARGUMENT, NOT_LIVE);
  CHECK_FAILS_WITH(tetmesh_get_index_base(h, &base), TETMESH_ERROR_INVALID_ARGUMENT, NOT_LIVE);
  CHECK_FAILS_WITH(tetmesh_get_boundary_sizes(h, &n), TETMESH_ERROR_INVALID_ARGUMENT, NOT_LIVE);
  CHECK_FAILS_WITH(tetmesh_get_fixed_node_count(h, &n), TETMESH_ERROR_INVALID_ARGUMENT, NOT_LIVE);
  CHECK_FAILS_WITH(tetmesh_set_log_callback(h, NULL, NULL, 0), TETMESH_ERROR_INVALID_ARGUMENT,
                   NOT_LIVE);
  CHECK_FAILS_WITH(tetmesh_optimize(h, NULL, NULL, NULL, NULL), TETMESH_ERROR_INVALID_ARGUMENT,
                   NOT_LIVE);
  CHECK_FAILS_WITH(tetmesh_write(h, "never-written.mesh"), TETMESH_ERROR_INVALID_ARGUMENT,
                   NOT_LIVE);
}

static void expect_options_rejected(tetmesh_options_t* o) {
  double v = 0;
  CHECK_FAILS_WITH(tetmesh_options_set_int(o, "cycles", 3), TETMESH_ERROR_INVALID_ARGUMENT,
                   NOT_OPTIONS);
  CHECK_FAILS_WITH(tetmesh_options_set_real(o, "threshold", 0.3), TETMESH_ERROR_INVALID_ARGUMENT,
                   NOT_OPTIONS);
  CHECK_FAILS_WITH(tetmesh_options_get_real(o, "cycles", &v), TETMESH_ERROR_INVALID_ARGUMENT,
                   NOT_OPTIONS);
}

static tetmesh_t* one_tet(void) {
  static const double xyz[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  static const int32_t tet[4] = {0, 1, 2, 3};
  tetmesh_t* h = NULL;
  CHECK_OK(tetmesh_create(&h, 0, 4, xyz, 1, tet, NULL));
  return h;
}

/* Zeroed memory that never came from the library: refused, never written. */
static void test_garbage_pointer_is_refused(void) {
  static uint64_t fake_storage[1024]; /* larger than any handle or option set */
  size_t i;
  tetmesh_t* fake = (tetmesh_t*)(void*)fake_storage;
  tetmesh_t* mesh = one_tet();
  expect_all_rejected(fake);
  tetmesh_destroy(fake); /* ignored */
  expect_options_rejected((tetmesh_options_t*)(void*)fake_storage);
  tetmesh_options_destroy((tetmesh_options_t*)(void*)fake_storage); /* ignored */
  /* a live mesh handle is not an option set */
  CHECK_FAILS_WITH(tetmesh_optimize(mesh, (const tetmesh_options_t*)(void*)mesh, NULL, NULL, NULL),
                   TETMESH_ERROR_INVALID_ARGUMENT, NOT_OPTIONS);
  tetmesh_destroy(mesh);
  for (i = 0; i < sizeof fake_storage / sizeof fake_storage[0]; ++i)
    if (fake_storage[i] != 0) break;
  CHECK(i == sizeof fake_storage / sizeof fake_storage[0]); /* nothing written */
}

/* A destroyed handle: every call refused without reading the freed memory (ASan would
 * report the heap-use-after-free), destroying it again is a no-op. */
static void test_stale_handle_is_refused(void) {
  tetmesh_t* h = one_tet();
  tetmesh_destroy(h);
  expect_all_rejected(h);
  tetmesh_destroy(h); /* double destroy: no-op, says why */
  CHECK(strstr(tetmesh_last_error(), "tetmesh_destroy") != NULL);
}

/* Destroying an option set twice, and using it after destroy. */
static void test_options_double_destroy_is_harmless(void) {
  tetmesh_options_t* o = NULL;
  tetmesh_t* h = one_tet();
  CHECK_OK(tetmesh_options_create(&o));
  CHECK_OK(tetmesh_options_set_int(o, "cycles", 2));
  CHECK_OK(tetmesh_optimize(h, o, NULL, NULL, NULL));
  tetmesh_options_destroy(o);
  tetmesh_options_destroy(o); /* glibc "double free detected" before */
  CHECK(strstr(tetmesh_last_error(), "tetmesh_options_destroy") != NULL);
  expect_options_rejected(o);
  CHECK_FAILS_WITH(tetmesh_optimize(h, o, NULL, NULL, NULL), TETMESH_ERROR_INVALID_ARGUMENT,
                   NOT_OPTIONS);
  tetmesh_destroy(h);
}

int main(void) {
  test_garbage_pointer_is_refused();
  test_stale_handle_is_refused();
  test_options_double_destroy_is_harmless();
  return check_summary("handle_validation_test");
}
