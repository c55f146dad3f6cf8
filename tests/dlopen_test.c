/* The ABI through dlopen/dlsym, the way ctypes, Julia ccall and plugin hosts use it.
 *
 * The test executable is also linked against libtetmesh normally. dlopen of the same path
 * would hand back that already loaded copy, so the library is first copied to a fresh
 * temporary path: dlopen(copy, RTLD_NOW | RTLD_LOCAL) then maps a second, independent copy
 * (different inode), whose entry points are found by name with dlsym only. The test checks
 *  - every entry point used resolves, with a function pointer type spelled from the header's
 *    prototype (each typedef is checked against the real prototype at compile time),
 *  - tetmesh_version() of the loaded copy equals TETMESH_VERSION_NUMBER of the header,
 *  - a jittered grid optimized through the dlsym'd functions gives bit-identical node
 *    coordinates, tets, region refs, max cost and report counters to the same optimization
 *    through the linked library, and that the optimization did change the mesh,
 *  - errors stay per copy and per call: a bad call through the copy sets the copy's message.
 *
 * usage: dlopen_test PATH_TO_LIBTETMESH_SO */
#define _POSIX_C_SOURCE 200809L /* mkdtemp, dlfcn under -std=c99 */
#include <dlfcn.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "grid_mesh.h"
#include "tetmesh.h"

/* Function pointer types from the header's prototypes. */
typedef int (*fn_version)(void);
typedef const char* (*fn_last_error)(void);
typedef const char* (*fn_status_string)(tetmesh_status);
typedef tetmesh_status (*fn_create)(tetmesh_t**, int, int64_t, const double*, int64_t,
                                    const int32_t*, const int32_t*);
typedef void (*fn_destroy)(tetmesh_t*);
typedef tetmesh_status (*fn_options_create)(tetmesh_options_t**);
typedef void (*fn_options_destroy)(tetmesh_options_t*);
typedef tetmesh_status (*fn_options_set_int)(tetmesh_options_t*, const char*, int64_t);
typedef tetmesh_status (*fn_options_set_real)(tetmesh_options_t*, const char*, double);
typedef tetmesh_status (*fn_optimize)(tetmesh_t*, const tetmesh_options_t*, tetmesh_report*,
                                      tetmesh_progress_fn, void*);
typedef tetmesh_status (*fn_cost)(const tetmesh_t*, double*, double*);
typedef tetmesh_status (*fn_get_sizes)(const tetmesh_t*, int64_t*, int64_t*);
typedef tetmesh_status (*fn_get_nodes)(const tetmesh_t*, double*);
typedef tetmesh_status (*fn_get_tets)(const tetmesh_t*, int32_t*, int32_t*);

/* One table of entry points: filled from the linked library (to check the typedefs against
 * the prototypes: a mismatch is an incompatible-pointer error under -Werror) or by dlsym. */
typedef struct api {
  fn_version version;
  fn_last_error last_error;
  fn_status_string status_string;
  fn_create create;
  fn_destroy destroy;
  fn_options_create options_create;
  fn_options_destroy options_destroy;
  fn_options_set_int options_set_int;
  fn_options_set_real options_set_real;
  fn_optimize optimize;
  fn_cost cost;
  fn_get_sizes get_sizes;
  fn_get_nodes get_nodes;
  fn_get_tets get_tets;
} api;

static const api linked = {tetmesh_version,
                           tetmesh_last_error,
                           tetmesh_status_string,
                           tetmesh_create,
                           tetmesh_destroy,
                           tetmesh_options_create,
                           tetmesh_options_destroy,
                           tetmesh_options_set_int,
                           tetmesh_options_set_real,
                           tetmesh_optimize,
                           tetmesh_cost,
                           tetmesh_get_sizes,
                           tetmesh_get_nodes,
                           tetmesh_get_tets};

static int g_failures = 0;

#define CHECK(cond)                                                            \
  do {                                                                         \
    if (!(cond)) {                                                             \
      ++g_failures;                                                            \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
    }                                                                          \
  } while (0)

/* ISO C has no conversion from void* to a function pointer; POSIX guarantees the
 * representation, so copy the bits. */
static int resolve(void* lib, const char* name, void* fn_ptr, size_t size) {
  void* sym;
  dlerror();
  sym = dlsym(lib, name);
  if (sym == NULL) {
    const char* e = dlerror();
    fprintf(stderr, "dlsym(%s): %s\n", name, e ? e : "NULL symbol");
    ++g_failures;
    return -1;
  }
  if (size != sizeof sym) {
    fprintf(stderr, "function and object pointers differ in size\n");
    ++g_failures;
    return -1;
  }
  memcpy(fn_ptr, &sym, size);
  return 0;
}

#define RESOLVE(lib, table, field) \
  resolve((lib), "tetmesh_" #field, (void*)&(table)->field, sizeof((table)->field))

static int load_api(void* lib, api* a) {
  int bad = 0;
  memset(a, 0, sizeof *a);
  bad |= RESOLVE(lib, a, version);
  bad |= RESOLVE(lib, a, last_error);
  bad |= RESOLVE(lib, a, status_string);
  bad |= RESOLVE(lib, a, create);
  bad |= RESOLVE(lib, a, destroy);
  bad |= RESOLVE(lib, a, options_create);
  bad |= RESOLVE(lib, a, options_destroy);
  bad |= RESOLVE(lib, a, options_set_int);
  bad |= RESOLVE(lib, a, options_set_real);
  bad |= RESOLVE(lib, a, optimize);
  bad |= RESOLVE(lib, a, cost);
  bad |= RESOLVE(lib, a, get_sizes);
  bad |= RESOLVE(lib, a, get_nodes);
  bad |= RESOLVE(lib, a, get_tets);
  return bad;
}

/* Everything an optimization run produces that is compared bit for bit. */
typedef struct result {
  int status;
  int64_t nnodes, ntets;
  double* xyz;
  int32_t *tets, *refs;
  double max_cost;
  tetmesh_report report;
} result;

static void free_result(result* r) {
  free(r->xyz);
  free(r->tets);
  free(r->refs);
}

/* Optimizes the grid through the given entry points; 0 on success. */
static int run(const api* a, const grid_mesh* g, result* r) {
  tetmesh_t* h = NULL;
  tetmesh_options_t* o = NULL;
  tetmesh_status st;
  memset(r, 0, sizeof *r);
  st = a->create(&h, 0, g->nnodes, g->xyz, g->ntets, g->tets, NULL);
  if (st != TETMESH_OK) {
    fprintf(stderr, "create: %s: %s\n", a->status_string(st), a->last_error());
    return -1;
  }
  if (a->options_create(&o) != TETMESH_OK || a->options_set_int(o, "cycles", 4) != TETMESH_OK ||
      a->options_set_int(o, "sweeps", 2) != TETMESH_OK ||
      a->options_set_real(o, "threshold", 0.2) != TETMESH_OK) {
    fprintf(stderr, "options: %s\n", a->last_error());
    a->options_destroy(o);
    a->destroy(h);
    return -1;
  }
  r->report.struct_size = sizeof r->report;
  r->status = a->optimize(h, o, &r->report, NULL, NULL);
  r->report.seconds = 0; /* the only field that may differ between runs */
  a->options_destroy(o);
  if (r->status < 0 || a->get_sizes(h, &r->nnodes, &r->ntets) != TETMESH_OK) {
    fprintf(stderr, "optimize: %s: %s\n", a->status_string((tetmesh_status)r->status),
            a->last_error());
    a->destroy(h);
    return -1;
  }
  r->xyz = (double*)malloc(sizeof(double) * 3 * (size_t)r->nnodes);
  r->tets = (int32_t*)malloc(sizeof(int32_t) * 4 * (size_t)r->ntets);
  r->refs = (int32_t*)malloc(sizeof(int32_t) * (size_t)r->ntets);
  st = (r->xyz && r->tets && r->refs) ? a->get_nodes(h, r->xyz) : TETMESH_ERROR_OUT_OF_MEMORY;
  if (st == TETMESH_OK) st = a->get_tets(h, r->tets, r->refs);
  if (st == TETMESH_OK) st = a->cost(h, NULL, &r->max_cost);
  a->destroy(h);
  return st == TETMESH_OK ? 0 : -1;
}

static int same_result(const result* x, const result* y) {
  return x->status == y->status && x->nnodes == y->nnodes && x->ntets == y->ntets &&
         memcmp(x->xyz, y->xyz, sizeof(double) * 3 * (size_t)x->nnodes) == 0 &&
         memcmp(x->tets, y->tets, sizeof(int32_t) * 4 * (size_t)x->ntets) == 0 &&
         memcmp(x->refs, y->refs, sizeof(int32_t) * (size_t)x->ntets) == 0 &&
         memcmp(&x->max_cost, &y->max_cost, sizeof x->max_cost) == 0 &&
         x->report.flips_2_3 == y->report.flips_2_3 && x->report.flips_3_2 == y->report.flips_3_2 &&
         x->report.flips_4_4 == y->report.flips_4_4 &&
         x->report.edge_removals == y->report.edge_removals &&
         x->report.boundary_flips == y->report.boundary_flips &&
         x->report.node_moves == y->report.node_moves &&
         x->report.cycles_run == y->report.cycles_run &&
         x->report.stop_reason == y->report.stop_reason &&
         memcmp(&x->report.final_max_cost, &y->report.final_max_cost, sizeof(double)) == 0 &&
         memcmp(&x->report.final_max_wcn, &y->report.final_max_wcn, sizeof(double)) == 0;
}

static int copy_file(const char* from, const char* to) {
  char buf[1 << 16];
  size_t n;
  int ok = 1;
  FILE* in = fopen(from, "rb");
  FILE* out = in ? fopen(to, "wb") : NULL;
  if (!in || !out) {
    if (in) fclose(in);
    return -1;
  }
  while ((n = fread(buf, 1, sizeof buf, in)) > 0)
    if (fwrite(buf, 1, n, out) != n) ok = 0;
  if (ferror(in)) ok = 0;
  fclose(in);
  if (fclose(out) != 0) ok = 0;
  return ok ? 0 : -1;
}

int main(int argc, char** argv) {
  char dir[] = "/tmp/tetmesh_dlopen_XXXXXX";
  char path[sizeof dir + 32];
  void* lib;
  api loaded;
  grid_mesh g;
  result via_link, via_dlsym;

  if (argc < 2) {
    fprintf(stderr, "usage: dlopen_test PATH_TO_LIBTETMESH_SO\n");
    return 2;
  }
  if (!mkdtemp(dir)) {
    perror("mkdtemp");
    return 1;
  }
  snprintf(path, sizeof path, "%s/libtetmesh_copy.so", dir);
  if (copy_file(argv[1], path) != 0) {
    fprintf(stderr, "cannot copy %s to %s\n", argv[1], path);
    rmdir(dir);
    return 1;
  }
  lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    fprintf(stderr, "dlopen(%s): %s\n", path, dlerror());
    unlink(path);
    rmdir(dir);
    return 1;
  }
  {
    /* A real second copy: its tetmesh_version is not the linked one's. */
    void* sym = dlsym(lib, "tetmesh_version");
    void* mine;
    fn_version v = tetmesh_version;
    memcpy(&mine, &v, sizeof mine);
    CHECK(sym != NULL && sym != mine);
  }
  if (load_api(lib, &loaded) != 0) {
    dlclose(lib);
    unlink(path);
    rmdir(dir);
    return 1;
  }

  CHECK(loaded.version() == TETMESH_VERSION_NUMBER);
  CHECK(loaded.version() / 10000 == TETMESH_VERSION_MAJOR);
  CHECK(loaded.version() / 100 % 100 == TETMESH_VERSION_MINOR);
  CHECK(loaded.version() % 100 == TETMESH_VERSION_PATCH);
  CHECK(linked.version() == loaded.version());

  /* An error through the copy: documented status and a message from the copy. */
  {
    tetmesh_t* h = NULL;
    CHECK(loaded.create(&h, 0, 0, NULL, 0, NULL, NULL) == TETMESH_ERROR_INVALID_ARGUMENT);
    CHECK(h == NULL);
    CHECK(loaded.last_error()[0] != '\0');
    CHECK(strcmp(loaded.status_string(TETMESH_ERROR_INVALID_ARGUMENT),
                 linked.status_string(TETMESH_ERROR_INVALID_ARGUMENT)) == 0);
  }

  CHECK(grid_mesh_make(&g, 4, 0.45, 2024u) == 0);
  if (g.xyz) {
    CHECK(run(&linked, &g, &via_link) == 0);
    CHECK(run(&loaded, &g, &via_dlsym) == 0);
    CHECK(via_link.nnodes == g.nnodes);
    CHECK(same_result(&via_link, &via_dlsym));
    /* The optimization did something, so the comparison means something. */
    CHECK(via_link.report.final_max_cost < via_link.report.initial_max_cost);
    CHECK(via_link.xyz && memcmp(via_link.xyz, g.xyz, sizeof(double) * 3 * (size_t)g.nnodes) != 0);
    printf(
        "dlopen_test: %lld nodes, %lld tets, max cost %.6f -> %.6f, %lld node moves, "
        "%lld flips, identical through dlsym\n",
        (long long)via_link.nnodes, (long long)via_link.ntets, via_link.report.initial_max_cost,
        via_link.report.final_max_cost, (long long)via_link.report.node_moves,
        (long long)(via_link.report.flips_2_3 + via_link.report.flips_3_2 +
                    via_link.report.flips_4_4 + via_link.report.edge_removals));
    free_result(&via_link);
    free_result(&via_dlsym);
    grid_mesh_free(&g);
  }

  CHECK(dlclose(lib) == 0);
  unlink(path);
  rmdir(dir);
  if (g_failures)
    fprintf(stderr, "dlopen_test: %d failures\n", g_failures);
  else
    printf("dlopen_test: ok\n");
  return g_failures ? 1 : 0;
}
