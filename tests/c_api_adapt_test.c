/* The adaptation entry points of the C API from a C99 program: tetmesh_adapt on a grid with
 * uniform, nodal and callback sizings, the node and tet origins of the result, size
 * conformity, and the errors (bad sizes, wrong counts, a failing callback). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "grid_mesh.h"
#include "tetmesh.h"

/* A 3x3x3 grid of unit cubes in index base `base`. */
static tetmesh_t* make_grid(int base) {
  grid_mesh g;
  tetmesh_t* h = NULL;
  int64_t i;
  if (grid_mesh_make_box(&g, 3, 3, 3, 0.1, 1) != 0) return NULL;
  for (i = 0; i < 4 * g.ntets; ++i) g.tets[i] += base;
  CHECK_OK(tetmesh_create(&h, base, g.nnodes, g.xyz, g.ntets, g.tets, NULL));
  grid_mesh_free(&g);
  return h;
}

static void constant_size(int64_t n, const double* xyz, double* h, void* user_data) {
  int64_t i;
  (void)xyz;
  ++*(int*)user_data;
  for (i = 0; i < n; ++i) h[i] = 0.6;
}

static void bad_size(int64_t n, const double* xyz, double* h, void* user_data) {
  int64_t i;
  (void)xyz;
  (void)user_data;
  for (i = 0; i < n; ++i) h[i] = i == n / 2 ? -1.0 : 1.0;
}

static int count_passes(const tetmesh_progress* p, void* user_data) {
  CHECK(p->struct_size == sizeof(tetmesh_progress));
  CHECK(strcmp(p->stage, "adapt") == 0);
  ++*(int*)user_data;
  return 0;
}

/* Origins are in range, and a tet with an origin has its input tet's nodes. */
static void check_origins(const tetmesh_t* in, const tetmesh_t* out, int base) {
  int64_t nin, tin, nout, tout, i, k, new_nodes = 0, kept_tets = 0;
  int64_t *node_origin, *tet_origin;
  int32_t *tets_in, *tets_out;
  CHECK_OK(tetmesh_get_sizes(in, &nin, &tin));
  CHECK_OK(tetmesh_get_sizes(out, &nout, &tout));
  node_origin = (int64_t*)malloc(sizeof(int64_t) * (size_t)nout);
  tet_origin = (int64_t*)malloc(sizeof(int64_t) * (size_t)tout);
  tets_in = (int32_t*)malloc(sizeof(int32_t) * 4 * (size_t)tin);
  tets_out = (int32_t*)malloc(sizeof(int32_t) * 4 * (size_t)tout);
  CHECK_FAILS_WITH(tetmesh_get_node_origin(out, nout - 1, node_origin),
                   TETMESH_ERROR_BUFFER_TOO_SMALL, "capacity");
  CHECK_OK(tetmesh_get_node_origin(out, nout, node_origin));
  CHECK_OK(tetmesh_get_tet_origin(out, tout, tet_origin));
  CHECK_OK(tetmesh_get_tets(in, tin, tets_in, NULL));
  CHECK_OK(tetmesh_get_tets(out, tout, tets_out, NULL));
  for (i = 0; i < nout; ++i) {
    CHECK(node_origin[i] == -1 || (node_origin[i] >= base && node_origin[i] < nin + base));
    new_nodes += node_origin[i] == -1;
  }
  CHECK(new_nodes > 0);
  for (i = 0; i < tout; ++i) {
    int64_t o = tet_origin[i];
    CHECK(o == -1 || (o >= base && o < tin + base));
    if (o < 0) continue;
    ++kept_tets;
    for (k = 0; k < 4; ++k) {
      const int64_t mapped = node_origin[tets_out[4 * i + k] - base];
      const int32_t* t = &tets_in[4 * (o - base)];
      CHECK(mapped == t[0] || mapped == t[1] || mapped == t[2] || mapped == t[3]);
    }
  }
  (void)kept_tets;
  free(node_origin);
  free(tet_origin);
  free(tets_in);
  free(tets_out);
}

static void test_uniform_adapt(int base) {
  tetmesh_t *in = make_grid(base), *out = NULL;
  tetmesh_sizing_t* s = NULL;
  tetmesh_adapt_report r;
  tetmesh_ratio_stats before, after;
  int64_t nin, tin, n2, t2, bad = 0;
  int passes = 0;
  tetmesh_status st;
  CHECK_OK(tetmesh_get_sizes(in, &nin, &tin));
  CHECK_OK(tetmesh_sizing_create_uniform(0.5, NULL, &s));
  CHECK_OK(tetmesh_size_conformity(in, s, &before));
  CHECK(before.edges > 0);
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  st = tetmesh_adapt(in, s, NULL, &r, count_passes, &passes, &out);
  CHECK(st == TETMESH_OK || st == TETMESH_STOPPED_EARLY);
  CHECK(out != NULL);
  CHECK_OK(tetmesh_check(out, &bad));
  CHECK(r.struct_size == sizeof r);
  CHECK(r.splits > 0);
  CHECK(r.passes >= 1 && passes == r.passes);
  CHECK(r.inverted_after == 0);
  CHECK(r.stop_reason >= TETMESH_ADAPT_CONVERGED && r.stop_reason <= TETMESH_ADAPT_CANCELLED);
  CHECK(r.after.within > r.before.within);
  CHECK(r.tets_before == tin);
  CHECK_OK(tetmesh_get_sizes(out, &n2, &t2));
  CHECK(r.tets_after == t2 && r.nodes_after == n2);
  CHECK_OK(tetmesh_size_conformity(out, s, &after));
  CHECK(fabs(after.within - r.after.within) < 1e-12);
  CHECK(after.within > before.within);
  /* The input handle is untouched. */
  CHECK_OK(tetmesh_get_sizes(in, &n2, &t2));
  CHECK(n2 == nin && t2 == tin);
  check_origins(in, out, base);
  tetmesh_destroy(out);
  tetmesh_sizing_destroy(s);
  tetmesh_destroy(in);
}

static void test_nodal_and_callback(void) {
  tetmesh_t *in = make_grid(0), *out = NULL;
  tetmesh_sizing_t *nodal = NULL, *cb = NULL, *bad = NULL;
  tetmesh_options_t* o = NULL;
  int64_t nin, tin, i;
  double *h, x[3] = {1.5, 1.5, 1.5}, hx = 0;
  int calls = 0;
  tetmesh_status st;
  CHECK_OK(tetmesh_get_sizes(in, &nin, &tin));
  h = (double*)malloc(sizeof(double) * (size_t)nin);
  for (i = 0; i < nin; ++i) h[i] = 0.7;
  CHECK_FAILS_WITH(tetmesh_sizing_create_nodal(in, nin - 1, h, NULL, &nodal),
                   TETMESH_ERROR_INVALID_ARGUMENT, "node count");
  h[5] = 0.0;
  CHECK_FAILS_WITH(tetmesh_sizing_create_nodal(in, nin, h, NULL, &nodal),
                   TETMESH_ERROR_INVALID_ARGUMENT, "node 5");
  h[5] = NAN;
  CHECK_FAILS(tetmesh_sizing_create_nodal(in, nin, h, NULL, &nodal),
              TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK(nodal == NULL);
  h[5] = 0.7;
  CHECK_OK(tetmesh_options_create(&o));
  CHECK_OK(tetmesh_options_set_real(o, "hgrad", 1.5));
  CHECK_OK(tetmesh_options_set_int(o, "adapt_passes", 4));
  CHECK_OK(tetmesh_options_set_real(o, "hausd", 0.01));
  CHECK_OK(tetmesh_sizing_create_nodal(in, nin, h, o, &nodal));
  CHECK_OK(tetmesh_sizing_evaluate(nodal, 1, x, &hx));
  CHECK(fabs(hx - 0.7) < 1e-5);
  st = tetmesh_adapt(in, nodal, o, NULL, NULL, NULL, &out);
  CHECK(st == TETMESH_OK || st == TETMESH_STOPPED_EARLY);
  CHECK_OK(tetmesh_check(out, NULL));
  tetmesh_destroy(out);
  out = NULL;

  CHECK_FAILS_WITH(tetmesh_sizing_create_callback(NULL, NULL, NULL, &cb),
                   TETMESH_ERROR_INVALID_ARGUMENT, "fn is NULL");
  CHECK_OK(tetmesh_sizing_create_callback(constant_size, &calls, NULL, &cb));
  st = tetmesh_adapt(in, cb, o, NULL, NULL, NULL, &out);
  CHECK(st == TETMESH_OK || st == TETMESH_STOPPED_EARLY);
  CHECK(calls > 0);
  CHECK_OK(tetmesh_check(out, NULL));
  tetmesh_destroy(out);
  out = NULL;

  CHECK_OK(tetmesh_sizing_create_callback(bad_size, NULL, NULL, &bad));
  CHECK_FAILS_WITH(tetmesh_adapt(in, bad, NULL, NULL, NULL, NULL, &out),
                   TETMESH_ERROR_INVALID_ARGUMENT, "returned h = -1");
  CHECK(out == NULL);
  CHECK_FAILS_WITH(tetmesh_adapt(in, NULL, NULL, NULL, NULL, NULL, &out),
                   TETMESH_ERROR_INVALID_ARGUMENT, "sizing is NULL");
  CHECK_FAILS_WITH(tetmesh_adapt(in, cb, NULL, NULL, NULL, NULL, NULL),
                   TETMESH_ERROR_INVALID_ARGUMENT, "out is NULL");
  CHECK_FAILS_WITH(tetmesh_size_conformity(in, cb, NULL), TETMESH_ERROR_INVALID_ARGUMENT,
                   "stats is NULL");
  tetmesh_sizing_destroy(bad);
  tetmesh_sizing_destroy(cb);
  tetmesh_sizing_destroy(nodal);
  tetmesh_options_destroy(o);
  free(h);
  tetmesh_destroy(in);
}

/* Writes a Medit .sol with n scalar values h. */
static int write_sol(const char* path, int64_t n, double h) {
  FILE* f = fopen(path, "w");
  int64_t i;
  if (!f) return 0;
  fprintf(f, "MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n%lld\n1 1\n", (long long)n);
  for (i = 0; i < n; ++i) fprintf(f, "%.17g\n", h);
  fprintf(f, "End\n");
  fclose(f);
  return 1;
}

static void test_nodal_sol(void) {
  tetmesh_t* in = make_grid(0);
  tetmesh_sizing_t* s = NULL;
  int64_t nin, tin;
  double x[3] = {1.0, 2.0, 0.5}, hx = 0;
  CHECK_OK(tetmesh_get_sizes(in, &nin, &tin));
  CHECK(write_sol("c_api_adapt_sizes.sol", nin, 0.8));
  CHECK_OK(tetmesh_sizing_create_nodal_sol(in, "c_api_adapt_sizes.sol", NULL, &s));
  CHECK_OK(tetmesh_sizing_evaluate(s, 1, x, &hx));
  CHECK(fabs(hx - 0.8) < 1e-5);
  tetmesh_sizing_destroy(s);
  CHECK(write_sol("c_api_adapt_short.sol", nin - 2, 0.8));
  CHECK_FAILS_WITH(tetmesh_sizing_create_nodal_sol(in, "c_api_adapt_short.sol", NULL, &s),
                   TETMESH_ERROR_IO, "c_api_adapt_short.sol");
  CHECK_FAILS_WITH(tetmesh_sizing_create_nodal_sol(in, "no_such_file.sol", NULL, &s),
                   TETMESH_ERROR_IO, "no_such_file.sol");
  CHECK(write_sol("c_api_adapt_zero.sol", nin, 0.0));
  CHECK_FAILS_WITH(tetmesh_sizing_create_nodal_sol(in, "c_api_adapt_zero.sol", NULL, &s),
                   TETMESH_ERROR_INVALID_ARGUMENT, "node 0");
  tetmesh_destroy(in);
}

static int cancel_at_once(const tetmesh_progress* p, void* user_data) {
  (void)p;
  (void)user_data;
  return 1;
}

static void test_cancel(void) {
  tetmesh_t *in = make_grid(0), *out = NULL;
  tetmesh_sizing_t* s = NULL;
  tetmesh_adapt_report r;
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  CHECK_OK(tetmesh_sizing_create_uniform(0.3, NULL, &s));
  CHECK_FAILS(tetmesh_adapt(in, s, NULL, &r, cancel_at_once, NULL, &out), TETMESH_CANCELLED);
  CHECK(out != NULL);
  CHECK(r.stop_reason == TETMESH_ADAPT_CANCELLED && r.passes == 1);
  CHECK_OK(tetmesh_check(out, NULL));
  tetmesh_destroy(out);
  tetmesh_sizing_destroy(s);
  tetmesh_destroy(in);
}

/* Two adapted handles with the same nodes and tets, bit for bit. */
static int same_mesh(const tetmesh_t* a, const tetmesh_t* b) {
  int64_t na, ta, nb, tb;
  int same;
  double *xa, *xb;
  int32_t *ea, *eb;
  CHECK_OK(tetmesh_get_sizes(a, &na, &ta));
  CHECK_OK(tetmesh_get_sizes(b, &nb, &tb));
  if (na != nb || ta != tb) return 0;
  xa = malloc(sizeof(double) * 3 * (size_t)na);
  xb = malloc(sizeof(double) * 3 * (size_t)nb);
  ea = malloc(sizeof(int32_t) * 4 * (size_t)ta);
  eb = malloc(sizeof(int32_t) * 4 * (size_t)tb);
  CHECK_OK(tetmesh_get_nodes(a, na, xa));
  CHECK_OK(tetmesh_get_nodes(b, nb, xb));
  CHECK_OK(tetmesh_get_tets(a, ta, ea, NULL));
  CHECK_OK(tetmesh_get_tets(b, tb, eb, NULL));
  same = memcmp(xa, xb, sizeof(double) * 3 * (size_t)na) == 0 &&
         memcmp(ea, eb, sizeof(int32_t) * 4 * (size_t)ta) == 0;
  free(xa);
  free(xb);
  free(ea);
  free(eb);
  return same;
}

/* An options handle made only to pass hausd must not replace adapt's own final-optimizer
 * defaults by the optimizer's (it did: a lexicographic run without boundary flips). */
static void test_options_override_only_keys_set(void) {
  tetmesh_t *in = make_grid(0), *by_null = NULL, *by_hausd = NULL, *by_objective = NULL;
  tetmesh_sizing_t* s = NULL;
  tetmesh_options_t* o = NULL;
  tetmesh_status st;
  CHECK_OK(tetmesh_sizing_create_uniform(0.5, NULL, &s));
  st = tetmesh_adapt(in, s, NULL, NULL, NULL, NULL, &by_null);
  CHECK(st == TETMESH_OK || st == TETMESH_STOPPED_EARLY);
  CHECK_OK(tetmesh_options_create(&o));
  CHECK_OK(tetmesh_options_set_real(o, "hausd", 0.0));
  st = tetmesh_adapt(in, s, o, NULL, NULL, NULL, &by_hausd);
  CHECK(st == TETMESH_OK || st == TETMESH_STOPPED_EARLY);
  CHECK(by_null != NULL && by_hausd != NULL);
  if (by_null && by_hausd) CHECK(same_mesh(by_null, by_hausd));
  /* A key the caller sets does reach the final run, and the result stays valid. */
  CHECK_OK(tetmesh_options_set_int(o, "objective", 0));
  st = tetmesh_adapt(in, s, o, NULL, NULL, NULL, &by_objective);
  CHECK(st == TETMESH_OK || st == TETMESH_STOPPED_EARLY);
  CHECK(by_objective != NULL);
  if (by_objective) CHECK_OK(tetmesh_check(by_objective, NULL));
  /* A failed set leaves the handle as it was: the unknown key is not recorded. */
  CHECK(tetmesh_options_set_int(o, "no_such_key", 1) == TETMESH_ERROR_INVALID_ARGUMENT);
  tetmesh_destroy(by_objective);
  tetmesh_destroy(by_hausd);
  tetmesh_destroy(by_null);
  tetmesh_options_destroy(o);
  tetmesh_sizing_destroy(s);
  tetmesh_destroy(in);
}

int main(void) {
  test_uniform_adapt(0);
  test_uniform_adapt(1);
  test_nodal_and_callback();
  test_cancel();
  test_nodal_sol();
  test_options_override_only_keys_set();
  return check_summary("c_api_adapt_test");
}
