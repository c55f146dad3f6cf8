/* tetmesh_set_log_callback and tetmesh_version_compatible from a C99 program: levels are
 * filtered by max_level, NULL turns logging off, the default is silent, bad arguments are
 * rejected with a message, clones keep the sink; the version check accepts this header and
 * rejects a newer minor or major. */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "grid_mesh.h"
#include "tetmesh.h"

typedef struct log_sink {
  int count;
  int by_level[4];
  int bad_level;   /* calls with a level outside [ERROR, DEBUG] */
  int cycle_lines; /* debug lines starting with "cycle " */
  int empty;       /* NULL or empty messages */
} log_sink;

static void collect(int level, const char* message, void* user_data) {
  log_sink* sink = (log_sink*)user_data;
  ++sink->count;
  if (level < TETMESH_LOG_ERROR || level > TETMESH_LOG_DEBUG)
    ++sink->bad_level;
  else
    ++sink->by_level[level];
  if (!message || !message[0]) {
    ++sink->empty;
    return;
  }
  if (level == TETMESH_LOG_DEBUG && strncmp(message, "cycle ", 6) == 0) ++sink->cycle_lines;
}

static tetmesh_t* make_mesh(void) {
  grid_mesh g;
  tetmesh_t* mesh = NULL;
  if (grid_mesh_make(&g, 4, 0.4, 12345u) != 0) return NULL;
  if (tetmesh_create(&mesh, 0, g.nnodes, g.xyz, g.ntets, g.tets, NULL) != TETMESH_OK) mesh = NULL;
  grid_mesh_free(&g);
  return mesh;
}

/* Optimizes with the given options, no report and no progress callback. */
static tetmesh_status run(tetmesh_t* mesh, tetmesh_options_t* options) {
  return tetmesh_optimize(mesh, options, NULL, NULL, NULL);
}

int main(void) {
  tetmesh_t* base = make_mesh();
  tetmesh_t* mesh = NULL;
  tetmesh_options_t* options = NULL;
  log_sink sink;
  tetmesh_status st;

  CHECK(base != NULL);
  if (!base) return 1;
  CHECK(tetmesh_options_create(&options) == TETMESH_OK);
  CHECK(tetmesh_options_set_int(options, "cycles", 3) == TETMESH_OK);
  /* Never stop for lack of improvement, so the cycles run and log their debug lines. */
  CHECK(tetmesh_options_set_real(options, "min_improvement", 0.0) == TETMESH_OK);
  CHECK(tetmesh_options_set_real(options, "threshold", 0.0) == TETMESH_OK);

  /* INFO: the start and end lines, no debug ones. */
  memset(&sink, 0, sizeof sink);
  CHECK(tetmesh_clone(base, &mesh) == TETMESH_OK);
  CHECK(tetmesh_set_log_callback(mesh, collect, &sink, TETMESH_LOG_INFO) == TETMESH_OK);
  st = run(mesh, options);
  CHECK(st >= 0);
  CHECK(sink.count >= 2);
  CHECK(sink.by_level[TETMESH_LOG_INFO] >= 2);
  CHECK(sink.by_level[TETMESH_LOG_DEBUG] == 0);
  CHECK(sink.bad_level == 0);
  CHECK(sink.empty == 0);
  tetmesh_destroy(mesh);
  mesh = NULL;

  /* DEBUG: the per-cycle lines too. */
  memset(&sink, 0, sizeof sink);
  CHECK(tetmesh_clone(base, &mesh) == TETMESH_OK);
  CHECK(tetmesh_set_log_callback(mesh, collect, &sink, TETMESH_LOG_DEBUG) == TETMESH_OK);
  {
    tetmesh_report report;
    memset(&report, 0, sizeof report);
    report.struct_size = sizeof report;
    st = tetmesh_optimize(mesh, options, &report, NULL, NULL);
    CHECK(st >= 0);
    CHECK(report.cycles_run >= 1);
    CHECK(sink.cycle_lines >= 1);
    CHECK(sink.cycle_lines <= report.cycles_run);
  }
  CHECK(sink.by_level[TETMESH_LOG_INFO] >= 2);
  CHECK(sink.by_level[TETMESH_LOG_DEBUG] >= 1);
  CHECK(sink.bad_level == 0);
  CHECK(sink.empty == 0);

  /* ERROR: nothing of the above (a good run logs no error). */
  memset(&sink, 0, sizeof sink);
  {
    tetmesh_t* again = NULL;
    CHECK(tetmesh_clone(base, &again) == TETMESH_OK);
    CHECK(tetmesh_set_log_callback(again, collect, &sink, TETMESH_LOG_ERROR) == TETMESH_OK);
    CHECK(run(again, options) >= 0);
    CHECK(sink.count == sink.by_level[TETMESH_LOG_ERROR]);
    CHECK(sink.by_level[TETMESH_LOG_INFO] == 0 && sink.by_level[TETMESH_LOG_DEBUG] == 0);
    tetmesh_destroy(again);
  }

  /* A clone keeps the sink. */
  memset(&sink, 0, sizeof sink);
  {
    tetmesh_t* copy = NULL;
    tetmesh_t* fresh = NULL;
    CHECK(tetmesh_clone(base, &fresh) == TETMESH_OK);
    CHECK(tetmesh_set_log_callback(fresh, collect, &sink, TETMESH_LOG_INFO) == TETMESH_OK);
    CHECK(tetmesh_clone(fresh, &copy) == TETMESH_OK);
    tetmesh_destroy(fresh);
    CHECK(run(copy, options) >= 0);
    CHECK(sink.by_level[TETMESH_LOG_INFO] >= 2);
    CHECK(sink.by_level[TETMESH_LOG_DEBUG] == 0);
    tetmesh_destroy(copy);
  }

  /* NULL removes the sink: nothing is called. */
  memset(&sink, 0, sizeof sink);
  CHECK(tetmesh_set_log_callback(mesh, NULL, &sink, TETMESH_LOG_DEBUG) == TETMESH_OK);
  CHECK(run(mesh, options) >= 0);
  CHECK(sink.count == 0);
  tetmesh_destroy(mesh);
  mesh = NULL;

  /* Default (never set): silent. base has never had a sink; the sink counts anything that
   * could reach it through a stale pointer. */
  memset(&sink, 0, sizeof sink);
  CHECK(run(base, options) >= 0);
  CHECK(sink.count == 0);

  /* Bad arguments: rejected with a message, the previous setting kept. */
  memset(&sink, 0, sizeof sink);
  CHECK(tetmesh_clone(base, &mesh) == TETMESH_OK);
  CHECK(tetmesh_set_log_callback(mesh, collect, &sink, TETMESH_LOG_INFO) == TETMESH_OK);
  st = tetmesh_set_log_callback(mesh, collect, &sink, -1);
  CHECK(st == TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(tetmesh_last_error(), "tetmesh_set_log_callback") != NULL);
  CHECK(strstr(tetmesh_last_error(), "max_level") != NULL);
  st = tetmesh_set_log_callback(mesh, collect, &sink, 99);
  CHECK(st == TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(tetmesh_last_error(), "99") != NULL);
  st = tetmesh_set_log_callback(mesh, NULL, NULL, 99);
  CHECK(st == TETMESH_ERROR_INVALID_ARGUMENT);
  st = tetmesh_set_log_callback(NULL, collect, &sink, TETMESH_LOG_INFO);
  CHECK(st == TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(tetmesh_last_error(), "mesh is NULL") != NULL);
  CHECK(run(mesh, options) >= 0);
  CHECK(sink.by_level[TETMESH_LOG_INFO] >= 2); /* still the INFO sink set before */
  CHECK(sink.by_level[TETMESH_LOG_DEBUG] == 0);
  tetmesh_destroy(mesh);
  mesh = NULL;

  /* Version. */
  CHECK(tetmesh_version_compatible(TETMESH_VERSION_NUMBER) == 1);
  CHECK(TETMESH_VERSION_IS_COMPATIBLE() == 1);
  CHECK(tetmesh_version_compatible(tetmesh_version()) == 1);
  CHECK(tetmesh_version_compatible(TETMESH_VERSION_NUMBER + 100) == 0);   /* newer minor */
  CHECK(tetmesh_version_compatible(TETMESH_VERSION_NUMBER + 10000) == 0); /* newer major */
  CHECK(tetmesh_version_compatible(TETMESH_VERSION_NUMBER + 1) == 0);     /* newer patch */
  CHECK(tetmesh_version_compatible(-1) == 0);
  /* An older minor is refused at every major, like find_package's SameMinorVersion and the
   * SOVERSION MAJOR.MINOR (before 0.2 the package accepted what this refused). */
  if (TETMESH_VERSION_MINOR > 0)
    CHECK(tetmesh_version_compatible(TETMESH_VERSION_NUMBER - 100) == 0);
  if (TETMESH_VERSION_PATCH > 0)
    CHECK(tetmesh_version_compatible(TETMESH_VERSION_NUMBER - 1) == 1); /* older patch */

  tetmesh_options_destroy(options);
  tetmesh_destroy(base);
  return check_summary("log_version_test");
}
