/* Calls on something that is not a live handle (here: zeroed memory that never came from
 * tetmesh_create) get TETMESH_ERROR_INVALID_ARGUMENT and a message from every entry point
 * that takes a handle, and tetmesh_destroy ignores it. (A handle used after tetmesh_destroy
 * is caught the same way as long as its memory still reads back, but reading freed memory
 * is undefined behaviour, so no test can rely on it.) */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "tetmesh.h"

static int failures = 0;

static void expect_rejected(tetmesh_status s, const char* call) {
  const char* m = tetmesh_last_error();
  if (s != TETMESH_ERROR_INVALID_ARGUMENT || !m || !strstr(m, "not a live tetmesh handle")) {
    fprintf(stderr, "%s returned %d, message '%s'\n", call, (int)s, m ? m : "(null)");
    ++failures;
  }
}

int main(void) {
  static uint64_t fake_storage[1024]; /* zeroed, aligned, larger than any handle */
  tetmesh_t* fake = (tetmesh_t*)(void*)fake_storage;
  tetmesh_t* copy = NULL;
  int64_t n = 0, m = 0;
  double xyz[3], cost = 0;
  int32_t ids[4] = {0, 0, 0, 0};
  int base = 0;
  tetmesh_quality_stats q;
  q.struct_size = sizeof q;
  expect_rejected(tetmesh_get_sizes(fake, &n, &m), "get_sizes");
  expect_rejected(tetmesh_get_nodes(fake, xyz), "get_nodes");
  expect_rejected(tetmesh_get_tets(fake, ids, NULL), "get_tets");
  expect_rejected(tetmesh_cost(fake, NULL, &cost), "cost");
  expect_rejected(tetmesh_quality(fake, &q), "quality");
  expect_rejected(tetmesh_check(fake, NULL), "check");
  expect_rejected(tetmesh_clone(fake, &copy), "clone");
  expect_rejected(tetmesh_set_fixed_nodes(fake, 1, ids), "set_fixed_nodes");
  expect_rejected(tetmesh_set_boundary(fake, 1, ids, NULL), "set_boundary");
  expect_rejected(tetmesh_set_index_base(fake, 1), "set_index_base");
  expect_rejected(tetmesh_get_index_base(fake, &base), "get_index_base");
  expect_rejected(tetmesh_set_log_callback(fake, NULL, NULL, 0), "set_log_callback");
  expect_rejected(tetmesh_optimize(fake, NULL, NULL, NULL, NULL), "optimize");
  expect_rejected(tetmesh_write(fake, "never-written.mesh"), "write");
  tetmesh_destroy(fake); /* ignored: not a live handle */
  if (copy != NULL) ++failures;
  for (size_t i = 0; i < sizeof fake_storage / sizeof fake_storage[0]; ++i)
    if (fake_storage[i] != 0) {
      fprintf(stderr, "a rejected call wrote into the fake handle\n");
      ++failures;
      break;
    }
  if (failures == 0) printf("handle_validation_test: all calls rejected\n");
  return failures == 0 ? 0 : 1;
}
