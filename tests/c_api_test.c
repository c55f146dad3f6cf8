/* The C API used from C99: valid meshes in base 0 and 1, quality, constraints, options,
 * optimize (fixed nodes bit-identical, valid result), files, and bad input of every kind:
 * each failure returns the documented status with a message and leaves the handle as it was.
 *
 * usage: c_api_test [OUTPUT_DIR [DATA_DIR]] */
#define _POSIX_C_SOURCE 200809L /* pthreads under -std=c99 */
#include <math.h>
#include <pthread.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "grid_mesh.h"
#include "tetmesh.h"

/* ---- mesh builders ---- */

typedef struct {
  int64_t nnodes, ntets;
  double* xyz;
  int32_t* tets;
  int32_t* refs;
} Arrays;

static void free_arrays(Arrays* a) {
  free(a->xyz);
  free(a->tets);
  free(a->refs);
  memset(a, 0, sizeof *a);
}

/* The shared jittered grid of grid_mesh.h (seed 12345). Region 1 for cubes with i == 0 when
 * two_regions, else 0. Aborts the test if the grid cannot be made. */
static Arrays grid(int n, double jitter, int two_regions) {
  grid_mesh g;
  Arrays a;
  int64_t p;
  if (grid_mesh_make(&g, n, jitter, 12345u) != 0) {
    fprintf(stderr, "grid(%d, %g): cannot build the mesh\n", n, jitter);
    exit(1);
  }
  a.nnodes = g.nnodes;
  a.ntets = g.ntets;
  a.xyz = g.xyz;
  a.tets = g.tets;
  a.refs = malloc(sizeof(int32_t) * (size_t)a.ntets);
  for (p = 0; p < a.ntets; ++p) a.refs[p] = two_regions && (p / 6) % n == 0 ? 1 : 0;
  return a;
}

static tetmesh_t* make(const Arrays* a, int base) {
  tetmesh_t* h = NULL;
  int32_t* t = malloc(sizeof(int32_t) * 4 * (size_t)a->ntets);
  int64_t i;
  for (i = 0; i < 4 * a->ntets; ++i) t[i] = a->tets[i] + base;
  CHECK_OK(tetmesh_create(&h, base, a->nnodes, a->xyz, a->ntets, t, a->refs));
  free(t);
  return h;
}

/* ---- snapshots: everything observable about a handle, to prove failed calls change nothing */

typedef struct {
  int64_t nnodes, ntets, ntri, nfixed;
  int base;
  double* xyz;
  int32_t *tets, *refs, *tris, *tags, *fixed;
} Snapshot;

static Snapshot snapshot(const tetmesh_t* h) {
  Snapshot s;
  memset(&s, 0, sizeof s);
  CHECK_OK(tetmesh_get_sizes(h, &s.nnodes, &s.ntets));
  CHECK_OK(tetmesh_get_boundary_sizes(h, &s.ntri));
  CHECK_OK(tetmesh_get_fixed_node_count(h, &s.nfixed));
  CHECK_OK(tetmesh_get_index_base(h, &s.base));
  s.xyz = malloc(sizeof(double) * 3 * (size_t)s.nnodes);
  s.tets = malloc(sizeof(int32_t) * 4 * (size_t)s.ntets);
  s.refs = malloc(sizeof(int32_t) * (size_t)s.ntets);
  s.tris = malloc(sizeof(int32_t) * (3 * (size_t)s.ntri + 1));
  s.tags = malloc(sizeof(int32_t) * ((size_t)s.ntri + 1));
  s.fixed = malloc(sizeof(int32_t) * ((size_t)s.nfixed + 1));
  CHECK_OK(tetmesh_get_nodes(h, s.nnodes, s.xyz));
  CHECK_OK(tetmesh_get_tets(h, s.ntets, s.tets, s.refs));
  CHECK_OK(tetmesh_get_boundary(h, s.ntri, s.tris, s.tags));
  CHECK_OK(tetmesh_get_fixed_nodes(h, s.nfixed, s.fixed));
  return s;
}

static void free_snapshot(Snapshot* s) {
  free(s->xyz);
  free(s->tets);
  free(s->refs);
  free(s->tris);
  free(s->tags);
  free(s->fixed);
}

static int same_snapshot(const Snapshot* a, const Snapshot* b) {
  return a->nnodes == b->nnodes && a->ntets == b->ntets && a->ntri == b->ntri &&
         a->nfixed == b->nfixed && a->base == b->base &&
         memcmp(a->xyz, b->xyz, sizeof(double) * 3 * (size_t)a->nnodes) == 0 &&
         memcmp(a->tets, b->tets, sizeof(int32_t) * 4 * (size_t)a->ntets) == 0 &&
         memcmp(a->refs, b->refs, sizeof(int32_t) * (size_t)a->ntets) == 0 &&
         memcmp(a->tris, b->tris, sizeof(int32_t) * 3 * (size_t)a->ntri) == 0 &&
         memcmp(a->tags, b->tags, sizeof(int32_t) * (size_t)a->ntri) == 0 &&
         memcmp(a->fixed, b->fixed, sizeof(int32_t) * (size_t)a->nfixed) == 0;
}

/* Asserts h is observably what `before` recorded. */
static void check_unchanged(const tetmesh_t* h, const Snapshot* before, int line) {
  Snapshot now = snapshot(h);
  ++g_checks;
  if (!same_snapshot(before, &now)) {
    ++g_failures;
    fprintf(stderr, "%s:%d: handle changed by a failed call\n", __FILE__, line);
  }
  free_snapshot(&now);
}

static int near(double a, double b, double tol) { return fabs(a - b) <= tol; }

/* ---- test cases ---- */

static void test_version_and_strings(void) {
  CHECK(tetmesh_version() == TETMESH_VERSION_NUMBER);
  CHECK(TETMESH_VERSION_NUMBER ==
        TETMESH_VERSION_MAJOR * 10000 + TETMESH_VERSION_MINOR * 100 + TETMESH_VERSION_PATCH);
  CHECK(tetmesh_version_compatible(TETMESH_VERSION_NUMBER) == 1);
  CHECK(strcmp(tetmesh_status_string(TETMESH_OK), "ok") == 0);
  CHECK(tetmesh_status_string((tetmesh_status)42) != NULL);
  CHECK(strcmp(tetmesh_stop_reason_string(TETMESH_STOP_CONVERGED), "converged") == 0);
  CHECK(tetmesh_last_error() != NULL);
}

/* The right-angle corner tet: WCN sqrt(1.5), cost 1 - 1/sqrt(1.5) (docs/architecture.md, Quality).
 */
static void test_single_tet(void) {
  const double xyz[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const int32_t tet[4] = {0, 1, 2, 3};
  tetmesh_t* h = NULL;
  double cost[1] = {-1}, max_cost = -1, wcn = 0;
  tetmesh_quality_stats q;
  int64_t bad = 7, ntri = 0;
  CHECK_OK(tetmesh_create(&h, 0, 4, xyz, 1, tet, NULL));
  CHECK(h != NULL);
  CHECK_OK(tetmesh_cost(h, 1, cost, &max_cost));
  CHECK(near(cost[0], 0.18350342, 1e-7) && near(max_cost, cost[0], 0));
  CHECK_OK(tetmesh_tet_measure(h, TETMESH_MEASURE_WCN, 1, &wcn));
  CHECK(near(wcn, 1.22474487, 1e-7));
  memset(&q, 0, sizeof q);
  q.struct_size = sizeof q;
  CHECK_OK(tetmesh_quality(h, &q));
  CHECK(q.struct_size == sizeof q && q.node_count == 4 && q.tet_count == 1 && q.inverted == 0);
  CHECK(near(q.wcn[0], 1.22474487, 1e-7) && near(q.wcn[6], 1.22474487, 1e-7));
  CHECK(near(q.min_dihedral_deg, 54.7356103, 1e-5) && near(q.max_dihedral_deg, 90, 1e-9));
  CHECK(q.wcn_at_least_2 == 0 && near(q.max_cost, 0.18350342, 1e-7));
  CHECK_OK(tetmesh_check(h, &bad));
  CHECK(bad == -1);
  CHECK_OK(tetmesh_get_boundary_sizes(h, &ntri));
  CHECK(ntri == 4);
  q.struct_size = 0; /* forgot to set it */
  CHECK_FAILS(tetmesh_quality(h, &q), TETMESH_ERROR_INVALID_ARGUMENT);
  tetmesh_destroy(h);
}

/* One cube (8 nodes, 6 tets) in base 0 and base 1: arrays come back as given. */
static void test_cube_bases(void) {
  Arrays a = grid(1, 0, 0);
  int base;
  for (base = 0; base <= 1; ++base) {
    tetmesh_t* h = make(&a, base);
    int64_t nn = 0, nt = 0, ntri = 0, i;
    double xyz[24];
    int32_t tets[24], refs[6], tris[36];
    double vol[6], total = 0;
    if (!h) continue;
    CHECK_OK(tetmesh_get_sizes(h, &nn, &nt));
    CHECK(nn == 8 && nt == 6);
    CHECK_OK(tetmesh_get_nodes(h, 8, xyz));
    CHECK(memcmp(xyz, a.xyz, sizeof xyz) == 0);
    CHECK_OK(tetmesh_get_tets(h, 6, tets, refs));
    for (i = 0; i < 24; ++i) CHECK(tets[i] == a.tets[i] + base);
    CHECK_OK(tetmesh_get_tets(h, 6, tets, NULL));
    CHECK_OK(tetmesh_get_boundary_sizes(h, &ntri));
    CHECK(ntri == 12);
    CHECK_OK(tetmesh_get_boundary(h, 12, tris, NULL));
    for (i = 0; i < 36; ++i) CHECK(tris[i] >= base && tris[i] < 8 + base);
    CHECK_OK(tetmesh_tet_measure(h, TETMESH_MEASURE_VOLUME, 6, vol));
    for (i = 0; i < 6; ++i) total += vol[i];
    CHECK(near(total, 1.0, 1e-12));
    /* switching the base renumbers what comes out */
    CHECK_OK(tetmesh_set_index_base(h, 1 - base));
    CHECK_OK(tetmesh_get_tets(h, 6, tets, NULL));
    CHECK(tets[0] == a.tets[0] + 1 - base);
    tetmesh_destroy(h);
  }
  free_arrays(&a);
}

static void test_bad_create(void) {
  const double xyz[18] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0.2, 0.2, 1};
  const int32_t good[4] = {0, 1, 2, 3};
  const int32_t good1[4] = {1, 2, 3, 4};
  const int32_t out_of_range[4] = {0, 1, 2, 6};
  const int32_t negative[4] = {0, -1, 2, 3};
  const int32_t zero_in_base1[4] = {0, 2, 3, 4};
  const int32_t repeated[4] = {0, 1, 1, 3};
  const int32_t inverted[4] = {0, 2, 1, 3};
  /* three positive tets on face (0, 1, 2): apexes 3 and 5 above, 4 below */
  const int32_t three_on_face[12] = {0, 1, 2, 3, 0, 2, 1, 4, 0, 1, 2, 5};
  double bad_xyz[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  tetmesh_t* h = (tetmesh_t*)&g_checks; /* must be reset to NULL on failure */
  CHECK_FAILS(tetmesh_create(NULL, 0, 4, xyz, 1, good, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(tetmesh_last_error(), "out") != NULL);
  CHECK_FAILS(tetmesh_create(&h, 0, 4, NULL, 1, good, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK(h == NULL);
  CHECK(strstr(tetmesh_last_error(), "tetmesh_create: xyz is NULL") != NULL);
  CHECK_FAILS(tetmesh_create(&h, 0, 4, xyz, 1, NULL, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(tetmesh_last_error(), "tets") != NULL);
  CHECK_FAILS(tetmesh_create(&h, 2, 4, xyz, 1, good, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(tetmesh_last_error(), "index_base") != NULL);
  CHECK_FAILS(tetmesh_create(&h, -1, 4, xyz, 1, good, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_create(&h, 0, -4, xyz, 1, good, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(tetmesh_last_error(), "nnodes") != NULL);
  CHECK_FAILS(tetmesh_create(&h, 0, 4, xyz, -1, good, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(tetmesh_last_error(), "ntets") != NULL);
  CHECK_FAILS(tetmesh_create(&h, 0, 4, xyz, 0, good, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_create(&h, 0, (int64_t)INT32_MAX + 1, xyz, 1, good, NULL),
              TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_create(&h, 0, 4, xyz, (int64_t)1 << 40, good, NULL),
              TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_create(&h, 0, 6, xyz, 1, out_of_range, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(tetmesh_last_error(), "tet 0 node 3 = 6 out of range [0, 5]") != NULL);
  CHECK_FAILS(tetmesh_create(&h, 0, 6, xyz, 1, negative, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_create(&h, 1, 6, xyz, 1, zero_in_base1, NULL),
              TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(tetmesh_last_error(), "tet 1 node 1 = 0 out of range [1, 6]") != NULL);
  CHECK_FAILS(tetmesh_create(&h, 1, 4, xyz, 1, good, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_create(&h, 0, 6, xyz, 1, repeated, NULL), TETMESH_ERROR_INVALID_MESH);
  CHECK(strstr(tetmesh_last_error(), "repeats node 1") != NULL);
  /* a single negative tet is a consistently negative mesh: reoriented (see test_reorient) */
  CHECK_OK(tetmesh_create(&h, 0, 6, xyz, 1, inverted, NULL));
  tetmesh_destroy(h);
  h = (tetmesh_t*)&g_checks;
  CHECK_FAILS(tetmesh_create(&h, 0, 6, xyz, 3, three_on_face, NULL), TETMESH_ERROR_INVALID_MESH);
  CHECK(strstr(tetmesh_last_error(), "more than two") != NULL);
  bad_xyz[4] = NAN;
  CHECK_FAILS(tetmesh_create(&h, 0, 4, bad_xyz, 1, good, NULL), TETMESH_ERROR_INVALID_MESH);
  CHECK(strstr(tetmesh_last_error(), "node 1 coordinate 1") != NULL);
  bad_xyz[4] = INFINITY;
  CHECK_FAILS(tetmesh_create(&h, 0, 4, bad_xyz, 1, good, NULL), TETMESH_ERROR_INVALID_MESH);
  bad_xyz[4] = 0;
  bad_xyz[11] = 0; /* node 3 in the plane of the others: zero volume */
  CHECK_FAILS(tetmesh_create(&h, 0, 4, bad_xyz, 1, good, NULL), TETMESH_ERROR_INVALID_MESH);
  CHECK(h == NULL);
  /* the good ones pass, in both bases */
  CHECK_OK(tetmesh_create(&h, 0, 6, xyz, 1, good, NULL));
  tetmesh_destroy(h);
  CHECK_OK(tetmesh_create(&h, 1, 6, xyz, 1, good1, NULL));
  tetmesh_destroy(h);
  CHECK_OK(tetmesh_create(&h, 0, 6, xyz, 2, three_on_face, NULL)); /* two on a face: fine */
  tetmesh_destroy(h);
}

static void test_null_handles(void) {
  int64_t a = 0, b = 0;
  double d = 0;
  int32_t i32[4];
  tetmesh_t* out = NULL;
  tetmesh_quality_stats q;
  q.struct_size = sizeof q;
  tetmesh_destroy(NULL);
  tetmesh_options_destroy(NULL);
  CHECK_FAILS(tetmesh_get_sizes(NULL, &a, &b), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(tetmesh_last_error(), "tetmesh_get_sizes: mesh is NULL") != NULL);
  CHECK_FAILS(tetmesh_get_nodes(NULL, 1, &d), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_get_tets(NULL, 1, i32, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_cost(NULL, 0, NULL, &d), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_quality(NULL, &q), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_check(NULL, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_optimize(NULL, NULL, NULL, NULL, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_set_fixed_nodes(NULL, 0, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_set_boundary(NULL, 0, NULL, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_clone(NULL, &out), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK(out == NULL);
  CHECK_FAILS(tetmesh_write(NULL, "x.mesh"), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_read(NULL, &out), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_read("x.mesh", NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_options_create(NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_options_set_int(NULL, "cycles", 1), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_generate_tetgen(NULL, "pq", &out), TETMESH_ERROR_INVALID_ARGUMENT);
}

static void test_options(void) {
  tetmesh_options_t* o = NULL;
  double v = 0, lo = 0, hi = 0, def = 0;
  int i, n = tetmesh_options_count(), is_int = -1;
  const char *key = NULL, *doc = NULL;
  CHECK_OK(tetmesh_options_create(&o));
  CHECK(n >= 9);
  for (i = 0; i < n; ++i) { /* every listed key reads back its default */
    CHECK_OK(tetmesh_options_info(i, &key, &doc, &is_int));
    CHECK(key != NULL && doc != NULL && (is_int == 0 || is_int == 1));
    CHECK_OK(tetmesh_options_get_real(o, key, &v));
    CHECK_OK(tetmesh_options_get_bounds(key, &lo, &hi, &def));
    CHECK(v == def && lo <= def && def <= hi);
  }
  CHECK_FAILS(tetmesh_options_info(n, &key, NULL, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_options_info(-1, &key, NULL, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_OK(tetmesh_options_get_bounds("beta", &lo, &hi, &def));
  CHECK(lo == 1e-6 && hi == 10 && lo <= def && def <= hi);
  CHECK_OK(tetmesh_options_get_bounds("cycles", NULL, NULL, NULL));
  CHECK_OK(tetmesh_options_set_int(o, "cycles", 3));
  CHECK_OK(tetmesh_options_get_real(o, "cycles", &v));
  CHECK(v == 3);
  CHECK_OK(tetmesh_options_set_real(o, "threshold", 0.25));
  CHECK_OK(tetmesh_options_set_real(o, "sweeps", 2.0)); /* integral real for an int key */
  CHECK_FAILS(tetmesh_options_set_real(o, "threshold", 2.0), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(tetmesh_last_error(), "threshold") != NULL);
  CHECK_FAILS(tetmesh_options_set_real(o, "threshold", NAN), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_options_set_real(o, "beta", 0), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_options_set_real(o, "cycles", 1.5), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_options_set_int(o, "cycles", -1), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_options_set_int(o, "cycles", INT64_MAX), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_options_set_int(o, "no_such_key", 1), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(tetmesh_last_error(), "no_such_key") != NULL);
  CHECK_FAILS(tetmesh_options_set_int(o, NULL, 1), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_options_get_real(o, "nope", &v), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_options_get_real(o, "cycles", NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_options_get_bounds("nope", &lo, &hi, &def), TETMESH_ERROR_INVALID_ARGUMENT);
  /* failed sets left the values alone */
  CHECK_OK(tetmesh_options_get_real(o, "threshold", &v));
  CHECK(v == 0.25);
  CHECK_OK(tetmesh_options_get_real(o, "cycles", &v));
  CHECK(v == 3);
  tetmesh_options_destroy(o);
}

/* Boundary and fixed nodes; every bad call leaves the handle as it was. */
static void test_constraints(void) {
  Arrays a = grid(3, 0.2, 0);
  tetmesh_t* h = make(&a, 1);
  Snapshot s;
  int64_t ntri = 0, nfixed = 0, i;
  int32_t tri[6], tags[2] = {7, 8}, fixed_back[2];
  const int32_t fixed[3] = {22, 43, 22}; /* 1-based interior nodes, one repeated */
  const int32_t bad_fixed[2] = {22, 65};
  const int32_t not_a_face[3] = {1, 2, 64};
  int32_t* all_tris;
  int32_t* all_tags;
  if (!h) return;
  CHECK_OK(tetmesh_get_boundary_sizes(h, &ntri));
  CHECK(ntri == 6 * 9 * 2);
  all_tris = malloc(sizeof(int32_t) * 3 * (size_t)ntri);
  all_tags = malloc(sizeof(int32_t) * (size_t)ntri);
  CHECK_OK(tetmesh_get_boundary(h, ntri, all_tris, all_tags));
  for (i = 0; i < ntri; ++i) CHECK(all_tags[i] == 0);
  /* retag two hull triangles, given in reversed winding */
  tri[0] = all_tris[2], tri[1] = all_tris[1], tri[2] = all_tris[0];
  tri[3] = all_tris[5], tri[4] = all_tris[3], tri[5] = all_tris[4];
  CHECK_OK(tetmesh_set_boundary(h, 2, tri, tags));
  CHECK_OK(tetmesh_get_boundary(h, ntri, all_tris, all_tags));
  {
    int sevens = 0, eights = 0;
    for (i = 0; i < ntri; ++i) sevens += all_tags[i] == 7, eights += all_tags[i] == 8;
    CHECK(sevens == 1 && eights == 1);
  }
  CHECK_OK(tetmesh_set_fixed_nodes(h, 3, fixed));
  CHECK_OK(tetmesh_get_fixed_node_count(h, &nfixed));
  CHECK(nfixed == 2);
  CHECK_OK(tetmesh_get_fixed_nodes(h, 2, fixed_back));
  CHECK(fixed_back[0] == 22 && fixed_back[1] == 43);

  s = snapshot(h);
  CHECK_FAILS(tetmesh_set_fixed_nodes(h, 2, bad_fixed), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(tetmesh_last_error(), "fixed node 2 = 65 out of range [1, 64]") != NULL);
  check_unchanged(h, &s, __LINE__);
  CHECK_FAILS(tetmesh_set_fixed_nodes(h, -1, fixed), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_set_fixed_nodes(h, 1, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(tetmesh_last_error(), "nodes is NULL") != NULL);
  CHECK_FAILS(tetmesh_set_boundary(h, 1, not_a_face, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(tetmesh_last_error(), "not a face") != NULL);
  check_unchanged(h, &s, __LINE__);
  /* the first triangle is fine, the second is not: nothing may be applied */
  tri[3] = 1, tri[4] = 2, tri[5] = 64;
  tags[0] = 99;
  CHECK_FAILS(tetmesh_set_boundary(h, 2, tri, tags), TETMESH_ERROR_INVALID_ARGUMENT);
  check_unchanged(h, &s, __LINE__);
  tri[5] = 0;
  CHECK_FAILS(tetmesh_set_boundary(h, 2, tri, tags), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(tetmesh_last_error(), "triangle 2 node 3 = 0 out of range [1, 64]") != NULL);
  CHECK_FAILS(tetmesh_set_boundary(h, -2, tri, tags), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_set_boundary(h, 1, NULL, tags), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_set_boundary(h, (int64_t)1 << 33, tri, tags), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_set_index_base(h, 5), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS(tetmesh_get_nodes(h, 1000, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  check_unchanged(h, &s, __LINE__);
  CHECK_OK(tetmesh_set_boundary(h, 0, NULL, NULL)); /* nothing to declare: fine */
  CHECK_OK(tetmesh_set_fixed_nodes(h, 0, NULL));    /* clears the set */
  CHECK_OK(tetmesh_get_fixed_node_count(h, &nfixed));
  CHECK(nfixed == 0);
  free_snapshot(&s);
  free(all_tris);
  free(all_tags);
  tetmesh_destroy(h);
  free_arrays(&a);
}

/* Sum of tet volumes. */
static double total_volume(const tetmesh_t* h) {
  int64_t nn = 0, nt = 0, i;
  double* v;
  double sum = 0;
  CHECK_OK(tetmesh_get_sizes(h, &nn, &nt));
  v = malloc(sizeof(double) * (size_t)nt);
  CHECK_OK(tetmesh_tet_measure(h, TETMESH_MEASURE_VOLUME, nt, v));
  for (i = 0; i < nt; ++i) sum += v[i];
  free(v);
  return sum;
}

static int is_hull_node(const double* x, int n) {
  int k;
  for (k = 0; k < 3; ++k)
    if (x[k] == 0 || x[k] == n) return 1;
  return 0;
}

/* A jittered grid gets better; fixed and boundary nodes do not move by a single bit. */
static void test_optimize(void) {
  Arrays a = grid(4, 0.45, 0);
  tetmesh_t* h = make(&a, 0);
  tetmesh_options_t* o = NULL;
  tetmesh_report r;
  tetmesh_quality_stats q0, q1;
  Snapshot before, after;
  const int32_t fixed[2] = {31, 93}; /* interior nodes (1,1,1) and (3,3,3) */
  double cost0 = 0, cost1 = 0;
  int64_t i, bad = 0;
  tetmesh_status st;
  if (!h) return;
  CHECK_OK(tetmesh_set_fixed_nodes(h, 2, fixed));
  CHECK_OK(tetmesh_cost(h, 0, NULL, &cost0));
  memset(&q0, 0, sizeof q0);
  q0.struct_size = sizeof q0;
  q1 = q0;
  CHECK_OK(tetmesh_quality(h, &q0));
  before = snapshot(h);
  CHECK_OK(tetmesh_options_create(&o));
  CHECK_OK(tetmesh_options_set_int(o, "cycles", 4));
  CHECK_OK(tetmesh_options_set_int(o, "sweeps", 3));
  CHECK_OK(tetmesh_options_set_real(o, "threshold", 0.2));

  memset(&r, 0, sizeof r);
  CHECK_FAILS(tetmesh_optimize(h, o, &r, NULL, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  check_unchanged(h, &before, __LINE__);
  r.struct_size = sizeof r;
  st = tetmesh_optimize(h, o, &r, NULL, NULL);
  CHECK(st == TETMESH_OK || st == TETMESH_STOPPED_EARLY);
  if (st < 0) fprintf(stderr, "optimize: %s\n", tetmesh_last_error());
  CHECK(r.struct_size == sizeof r);
  CHECK(st != TETMESH_STOPPED_EARLY || r.stop_reason == TETMESH_STOP_CYCLE_LIMIT);
  CHECK(near(r.initial_max_cost, cost0, 1e-12));
  CHECK(r.final_max_cost <= r.initial_max_cost);
  CHECK(r.final_max_wcn <= r.initial_max_wcn && r.final_max_wcn >= 1);
  CHECK(r.cycles_run >= 0 && r.cycles_run <= 4 && r.seconds >= 0);
  CHECK(r.flips_2_3 >= 0 && r.flips_3_2 >= 0 && r.node_moves > 0);
  CHECK(r.boundary_flips == 0);
  CHECK_OK(tetmesh_check(h, &bad));
  CHECK(bad == -1);
  CHECK_OK(tetmesh_cost(h, 0, NULL, &cost1));
  CHECK(near(cost1, r.final_max_cost, 1e-12) && cost1 < cost0);
  CHECK_OK(tetmesh_quality(h, &q1));
  CHECK(q1.inverted == 0 && q1.max_cost <= q0.max_cost && q1.wcn[6] <= q0.wcn[6]);
  CHECK(q1.node_count == q0.node_count);
  CHECK(near(total_volume(h), 64.0, 1e-9));

  after = snapshot(h);
  CHECK(after.nnodes == before.nnodes && after.nfixed == 2);
  CHECK(memcmp(after.fixed, before.fixed, 2 * sizeof(int32_t)) == 0);
  for (i = 0; i < 2; ++i) /* fixed nodes bit-identical */
    CHECK(memcmp(after.xyz + 3 * fixed[i], before.xyz + 3 * fixed[i], 3 * sizeof(double)) == 0);
  {
    int hull_same = 1, interior_moved = 0;
    for (i = 0; i < after.nnodes; ++i) {
      const int same = memcmp(after.xyz + 3 * i, before.xyz + 3 * i, 3 * sizeof(double)) == 0;
      if (is_hull_node(before.xyz + 3 * i, 4))
        hull_same &= same;
      else
        interior_moved |= !same;
    }
    CHECK(hull_same);
    CHECK(interior_moved);
  }
  /* the boundary triangulation (canonically sorted) is the same */
  CHECK(after.ntri == before.ntri &&
        memcmp(after.tris, before.tris, 3 * sizeof(int32_t) * (size_t)after.ntri) == 0);
  for (i = 0; i < 4 * after.ntets; ++i) CHECK(after.tets[i] >= 0 && after.tets[i] < 125);

  /* a second run with the defaults (NULL options) must not make it worse */
  st = tetmesh_optimize(h, NULL, NULL, NULL, NULL);
  CHECK(st == TETMESH_OK || st == TETMESH_STOPPED_EARLY);
  CHECK_OK(tetmesh_cost(h, 0, NULL, &cost0));
  CHECK(cost0 <= cost1);
  CHECK_OK(tetmesh_check(h, NULL));
  free_snapshot(&before);
  free_snapshot(&after);
  tetmesh_options_destroy(o);
  tetmesh_destroy(h);
  free_arrays(&a);
}

typedef struct {
  int calls, cancel_at, bad_struct;
  double last_fraction;
} ProgressLog;

static int on_progress(const tetmesh_progress* p, void* user) {
  ProgressLog* log = (ProgressLog*)user;
  ++log->calls;
  if (p->struct_size < sizeof *p || p->stage == NULL || p->fraction < 0 || p->fraction > 1 ||
      p->cycles < 0)
    log->bad_struct = 1;
  log->last_fraction = p->fraction;
  return log->cancel_at > 0 && log->calls >= log->cancel_at;
}

static void test_progress_and_cancel(void) {
  Arrays a = grid(4, 0.45, 0);
  tetmesh_t* h = make(&a, 0);
  tetmesh_report r;
  ProgressLog log;
  tetmesh_status st;
  double cost0 = 0, cost1 = 0;
  if (!h) return;
  CHECK_OK(tetmesh_cost(h, 0, NULL, &cost0));
  memset(&log, 0, sizeof log);
  st = tetmesh_optimize(h, NULL, NULL, on_progress, &log);
  CHECK(st == TETMESH_OK || st == TETMESH_STOPPED_EARLY);
  CHECK(log.calls >= 1 && !log.bad_struct);
  tetmesh_destroy(h);

  h = make(&a, 0);
  memset(&log, 0, sizeof log);
  log.cancel_at = 1;
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  CHECK_FAILS(tetmesh_optimize(h, NULL, &r, on_progress, &log), TETMESH_CANCELLED);
  CHECK(log.calls == 1); /* no more calls once it said stop */
  CHECK(r.stop_reason == TETMESH_STOP_CANCELLED);
  CHECK_OK(tetmesh_check(h, NULL)); /* the partial result is valid and no worse */
  CHECK_OK(tetmesh_cost(h, 0, NULL, &cost1));
  CHECK(cost1 <= cost0);
  tetmesh_destroy(h);
  free_arrays(&a);
}

/* An older caller's smaller report: the library writes only what fits. */
static void test_report_struct_size(void) {
  Arrays a = grid(2, 0.3, 0);
  tetmesh_t* h = make(&a, 0);
  union {
    tetmesh_report r;
    unsigned char bytes[sizeof(tetmesh_report)];
  } u;
  const size_t old_size = offsetof(tetmesh_report, initial_max_wcn);
  size_t i;
  int untouched = 1;
  tetmesh_status st;
  if (!h) return;
  memset(u.bytes, 0xAB, sizeof u.bytes);
  u.r.struct_size = old_size;
  st = tetmesh_optimize(h, NULL, &u.r, NULL, NULL);
  CHECK(st == TETMESH_OK || st == TETMESH_STOPPED_EARLY);
  CHECK(u.r.struct_size == old_size);
  CHECK(u.r.initial_max_cost > 0 && u.r.final_max_cost <= u.r.initial_max_cost);
  for (i = old_size; i < sizeof u.bytes; ++i) untouched &= u.bytes[i] == 0xAB;
  CHECK(untouched);
  tetmesh_destroy(h);
  free_arrays(&a);
}

/* Region refs make interface faces boundary; a clone is independent of its source. */
static void test_regions_and_clone(void) {
  Arrays a = grid(3, 0.1, 1);
  tetmesh_t* h = make(&a, 0);
  tetmesh_t* c = NULL;
  int64_t ntri = 0, nfixed = 0, i;
  int32_t* refs;
  int32_t* tets;
  const int32_t fixed[1] = {21};
  Snapshot s;
  if (!h) return;
  CHECK_OK(tetmesh_get_boundary_sizes(h, &ntri));
  CHECK(ntri == 108 + 18); /* hull + the x = 1 interface between regions 1 and 0 */
  refs = malloc(sizeof(int32_t) * (size_t)a.ntets);
  tets = malloc(sizeof(int32_t) * 4 * (size_t)a.ntets);
  CHECK_OK(tetmesh_get_tets(h, a.ntets, tets, refs));
  CHECK(memcmp(refs, a.refs, sizeof(int32_t) * (size_t)a.ntets) == 0);
  s = snapshot(h);
  CHECK_OK(tetmesh_clone(h, &c));
  check_unchanged(c, &s, __LINE__);
  CHECK_OK(tetmesh_set_fixed_nodes(c, 1, fixed));
  CHECK_OK(tetmesh_set_index_base(c, 1));
  check_unchanged(h, &s, __LINE__);
  CHECK_OK(tetmesh_get_fixed_node_count(c, &nfixed));
  CHECK(nfixed == 1);
  CHECK_OK(tetmesh_get_tets(c, a.ntets, tets, NULL));
  for (i = 0; i < 4 * a.ntets; ++i) CHECK(tets[i] == a.tets[i] + 1);
  free_snapshot(&s);
  free(refs);
  free(tets);
  tetmesh_destroy(c);
  tetmesh_destroy(h);
  free_arrays(&a);
}

static int file_contains(const char* path, const char* needle) {
  FILE* f = fopen(path, "rb");
  char* buf;
  long n;
  int found;
  if (!f) return 0;
  fseek(f, 0, SEEK_END);
  n = ftell(f);
  fseek(f, 0, SEEK_SET);
  buf = malloc((size_t)n + 1);
  n = (long)fread(buf, 1, (size_t)n, f);
  buf[n] = '\0';
  fclose(f);
  found = strstr(buf, needle) != NULL;
  free(buf);
  return found;
}

/* Write and read back .mesh/.meshb: geometry, boundary tags and fixed nodes survive. */
static void test_files(const char* dir) {
  Arrays a = grid(2, 0.2, 1);
  tetmesh_t* h = make(&a, 0);
  tetmesh_t* back = (tetmesh_t*)&g_checks;
  const int32_t fixed[1] = {13}; /* the centre node (1,1,1) */
  const char* ext[2] = {"mesh", "meshb"};
  char path[1024];
  Snapshot s;
  int e;
  if (!h) return;
  CHECK_OK(tetmesh_set_fixed_nodes(h, 1, fixed));
  s = snapshot(h);
  for (e = 0; e < 2; ++e) {
    Snapshot t;
    snprintf(path, sizeof path, "%s/c_api_test_out.%s", dir, ext[e]);
    CHECK_OK(tetmesh_write(h, path));
    CHECK_OK(tetmesh_read(path, &back));
    if (!back) continue;
    t = snapshot(back);
    CHECK(t.nnodes == s.nnodes && t.ntets == s.ntets && t.ntri == s.ntri && t.nfixed == 1);
    CHECK(t.fixed[0] == 13 && t.base == 0);
    CHECK(memcmp(t.tets, s.tets, sizeof(int32_t) * 4 * (size_t)s.ntets) == 0);
    CHECK(memcmp(t.refs, s.refs, sizeof(int32_t) * (size_t)s.ntets) == 0);
    CHECK(memcmp(t.tags, s.tags, sizeof(int32_t) * (size_t)s.ntri) == 0);
    {
      int64_t i;
      double worst = 0; /* ASCII may round the last digit; binary must not */
      for (i = 0; i < 3 * s.nnodes; ++i) worst = fmax(worst, fabs(t.xyz[i] - s.xyz[i]));
      CHECK(e == 1 ? worst == 0 : worst < 1e-12);
    }
    free_snapshot(&t);
    tetmesh_destroy(back);
    back = NULL;
  }
  snprintf(path, sizeof path, "%s/c_api_test_out.vtu", dir);
  CHECK_OK(tetmesh_write(h, path));
  CHECK(file_contains(path, "\"wcn\"") && file_contains(path, "\"min_dihedral\"") &&
        file_contains(path, "\"region\""));
  snprintf(path, sizeof path, "%s/c_api_test_out.xyz", dir);
  CHECK_FAILS(tetmesh_write(h, path), TETMESH_ERROR_IO);
  CHECK(strstr(tetmesh_last_error(), "c_api_test_out.xyz") != NULL);
  snprintf(path, sizeof path, "%s/no/such/dir/out.mesh", dir);
  CHECK_FAILS(tetmesh_write(h, path), TETMESH_ERROR_IO);
  check_unchanged(h, &s, __LINE__);
  back = (tetmesh_t*)&g_checks;
  snprintf(path, sizeof path, "%s/does_not_exist.mesh", dir);
  CHECK_FAILS(tetmesh_read(path, &back), TETMESH_ERROR_IO);
  CHECK(back == NULL);
  CHECK(strstr(tetmesh_last_error(), "does_not_exist.mesh") != NULL);
  free_snapshot(&s);
  tetmesh_destroy(h);
  free_arrays(&a);
}

/* TetGen, when the library has it: a valid mesh of the low-resolution bunny. */
static void test_generate(const char* data_dir) {
  char path[1024];
  tetmesh_t* h = NULL;
  tetmesh_status st;
  if (!data_dir) return;
  snprintf(path, sizeof path, "%s/surfaces/S02_npm_bunny/npm_bunny.off", data_dir);
  st = tetmesh_generate_tetgen(path, "pq1.414Y", &h);
  if (st == TETMESH_ERROR_UNSUPPORTED) {
    printf("c_api_test: built without TetGen (%s)\n", tetmesh_last_error());
    CHECK(h == NULL);
    return;
  }
  CHECK(st == TETMESH_OK);
  if (st != TETMESH_OK) fprintf(stderr, "generate: %s\n", tetmesh_last_error());
  if (h) {
    int64_t nn = 0, nt = 0;
    CHECK_OK(tetmesh_get_sizes(h, &nn, &nt));
    CHECK(nn >= 1839 && nt > nn);
    CHECK_OK(tetmesh_check(h, NULL));
    tetmesh_destroy(h);
  }
  snprintf(path, sizeof path, "%s/surfaces/no_such_surface.off", data_dir);
  CHECK_FAILS(tetmesh_generate_tetgen(path, "pq1.414Y", &h), TETMESH_ERROR_IO);
}

/* Different handles on different threads at once; each thread sees only its own errors. */
typedef struct {
  int id, ok;
} ThreadJob;

static void* thread_main(void* arg) {
  ThreadJob* job = (ThreadJob*)arg;
  Arrays a = grid(3, 0.4, 0);
  tetmesh_t* h = NULL;
  int32_t bad = 1000 + job->id;
  char expected[64];
  int round;
  job->ok = tetmesh_create(&h, 0, a.nnodes, a.xyz, a.ntets, a.tets, NULL) == TETMESH_OK;
  snprintf(expected, sizeof expected, "fixed node 0 = %d out of range", (int)bad);
  for (round = 0; round < 3 && job->ok; ++round) {
    const tetmesh_status st = tetmesh_optimize(h, NULL, NULL, NULL, NULL);
    job->ok &= st == TETMESH_OK || st == TETMESH_STOPPED_EARLY;
    job->ok &= tetmesh_set_fixed_nodes(h, 1, &bad) == TETMESH_ERROR_INVALID_ARGUMENT;
    job->ok &= strstr(tetmesh_last_error(), expected) != NULL;
    job->ok &= tetmesh_check(h, NULL) == TETMESH_OK;
  }
  tetmesh_destroy(h);
  free_arrays(&a);
  return NULL;
}

static void test_threads(void) {
  pthread_t threads[4];
  ThreadJob jobs[4];
  int i;
  for (i = 0; i < 4; ++i) {
    jobs[i].id = i;
    jobs[i].ok = 0;
    CHECK(pthread_create(&threads[i], NULL, thread_main, &jobs[i]) == 0);
  }
  for (i = 0; i < 4; ++i) {
    CHECK(pthread_join(threads[i], NULL) == 0);
    CHECK(jobs[i].ok);
  }
}

int main(int argc, char** argv) {
  const char* out_dir = argc > 1 ? argv[1] : ".";
  const char* data_dir = argc > 2 ? argv[2] : NULL;
  test_version_and_strings();
  test_single_tet();
  test_cube_bases();
  test_bad_create();
  test_null_handles();
  test_options();
  test_constraints();
  test_optimize();
  test_progress_and_cancel();
  test_report_struct_size();
  test_regions_and_clone();
  test_files(out_dir);
  test_generate(data_dir);
  test_threads();
  return check_summary("c_api_test");
}
