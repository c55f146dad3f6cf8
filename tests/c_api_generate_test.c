/* Mesh generation through the C API (tetmesh_generate, tetmesh_generate_file) from C99: both
 * meshers on a cube built here and on a small surface of tests/data, the boundary kept with
 * its tags, the enclosed volume, base 1, bad surfaces naming triangles, argument errors,
 * cancellation, holes/regions setters, the default sizing of a file and the WCN bound. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "tetmesh.h"

/* The cube [0, 2]^3: 8 nodes and 12 outward triangles, 0-based; tags 1..6, one a face. */
static const double kCubeXyz[24] = {0, 0, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0,
                                    0, 0, 2, 2, 0, 2, 2, 2, 2, 0, 2, 2};
static const int32_t kCubeTri[36] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                     1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
static const int32_t kCubeTags[12] = {1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6};

static void sort3(int32_t* v) {
  int32_t t;
  if (v[0] > v[1]) t = v[0], v[0] = v[1], v[1] = t;
  if (v[1] > v[2]) t = v[1], v[1] = v[2], v[2] = t;
  if (v[0] > v[1]) t = v[0], v[0] = v[1], v[1] = t;
}

/* Every input triangle is a boundary triangle of the mesh with its tag, nothing else is, the
 * first nodes are the input nodes bit for bit, the volumes sum to `volume`. */
static void check_generated(tetmesh_t* m, int base, int64_t nv, const double* xyz, int64_t ntri,
                            const int32_t* tri, const int32_t* tags, double volume) {
  int64_t nnodes = 0, ntets = 0, nb = 0, bad = 0, i, j;
  double* nodes;
  double* vol;
  int32_t* btri;
  int32_t* btag;
  double sum = 0;
  tetmesh_quality_stats q;
  CHECK_OK(tetmesh_check(m, &bad));
  CHECK_OK(tetmesh_get_sizes(m, &nnodes, &ntets));
  CHECK(nnodes >= nv && ntets > 0);
  CHECK_OK(tetmesh_get_boundary_sizes(m, &nb));
  CHECK(nb == ntri);
  nodes = (double*)malloc(sizeof(double) * 3 * (size_t)nnodes);
  vol = (double*)malloc(sizeof(double) * (size_t)ntets);
  btri = (int32_t*)malloc(sizeof(int32_t) * 3 * (size_t)(nb > 0 ? nb : 1));
  btag = (int32_t*)malloc(sizeof(int32_t) * (size_t)(nb > 0 ? nb : 1));
  CHECK_OK(tetmesh_get_nodes(m, nnodes, nodes));
  CHECK(memcmp(nodes, xyz, sizeof(double) * 3 * (size_t)nv) == 0);
  CHECK_OK(tetmesh_tet_measure(m, TETMESH_MEASURE_VOLUME, ntets, vol));
  for (i = 0; i < ntets; ++i) {
    CHECK(vol[i] > 0);
    sum += vol[i];
  }
  CHECK(fabs(sum - volume) <= 1e-10 * volume);
  CHECK_OK(tetmesh_get_boundary(m, nb, btri, btag));
  for (i = 0; i < ntri && nb == ntri; ++i) {
    int32_t want[3];
    int found = 0;
    memcpy(want, tri + 3 * i, sizeof want);
    sort3(want);
    for (j = 0; j < nb && !found; ++j) {
      int32_t got[3];
      memcpy(got, btri + 3 * j, sizeof got);
      sort3(got);
      if (got[0] == want[0] && got[1] == want[1] && got[2] == want[2]) {
        found = 1;
        CHECK(btag[j] == (tags ? tags[i] : 0));
      }
    }
    CHECK(found);
  }
  memset(&q, 0, sizeof q);
  q.struct_size = sizeof q;
  CHECK_OK(tetmesh_quality(m, &q));
  CHECK(q.inverted == 0);
  (void)base;
  free(nodes);
  free(vol);
  free(btri);
  free(btag);
}

struct progress_log {
  int calls, bad_fraction, cancel_after;
  char last_stage[64];
};

static int record_progress(const tetmesh_progress* p, void* user_data) {
  struct progress_log* log = (struct progress_log*)user_data;
  ++log->calls;
  if (!(p->fraction >= 0 && p->fraction <= 1) || p->stage == NULL) ++log->bad_fraction;
  if (p->stage) {
    strncpy(log->last_stage, p->stage, sizeof log->last_stage - 1);
    log->last_stage[sizeof log->last_stage - 1] = '\0';
  }
  return log->cancel_after > 0 && log->calls >= log->cancel_after;
}

/* 1 when the mesher is built in (TetGen may be left out of a build). */
static int generate_cube(int mesher, int base) {
  tetmesh_options_t* o = NULL;
  tetmesh_t* m = NULL;
  tetmesh_generate_report r;
  struct progress_log log;
  int32_t tri[36];
  int i, index_base = 0;
  tetmesh_status s;
  for (i = 0; i < 36; ++i) tri[i] = kCubeTri[i] + base;
  memset(&log, 0, sizeof log);
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  CHECK_OK(tetmesh_options_create(&o));
  CHECK_OK(tetmesh_options_set_int(o, "mesher", mesher));
  s = tetmesh_generate(base, 8, kCubeXyz, 12, tri, kCubeTags, NULL, o, &r, record_progress, &log,
                       &m);
  tetmesh_options_destroy(o);
  if (mesher == 1 && s == TETMESH_ERROR_UNSUPPORTED) {
    printf("c_api_generate_test: TetGen not built in, its cases skipped\n");
    CHECK(m == NULL);
    return 0;
  }
  CHECK_OK(s);
  if (s != TETMESH_OK) return 1;
  CHECK_OK(tetmesh_get_index_base(m, &index_base));
  CHECK(index_base == base);
  check_generated(m, base, 8, kCubeXyz, 12, tri, kCubeTags, 8.0);
  CHECK(r.surface_nodes == 8 && r.surface_triangles == 12);
  CHECK(r.tets > 0 && r.nodes >= 8);
  CHECK(r.max_wcn >= 1 && fabs(r.volume - 8.0) <= 1e-10 * 8.0);
  CHECK(r.seconds >= 0);
  CHECK(log.calls > 0 && log.bad_fraction == 0);
  tetmesh_destroy(m);
  return 1;
}

static void test_cancel_and_errors(void) {
  tetmesh_t* m = NULL;
  tetmesh_sizing_t* sz = NULL;
  tetmesh_options_t* o = NULL;
  tetmesh_generate_report r;
  struct progress_log log;
  int32_t tri[36];
  double nan_xyz[24];
  double holes[6] = {0.1, 0.1, 0.1, 5, 5, 5};
  int32_t refs[2] = {3, 4};
  memset(&log, 0, sizeof log);
  log.cancel_after = 1;
  CHECK_FAILS(tetmesh_generate(0, 8, kCubeXyz, 12, kCubeTri, NULL, NULL, NULL, NULL,
                               record_progress, &log, &m),
              TETMESH_CANCELLED);
  CHECK(m == NULL && log.calls == 1);

  /* An open surface: the last triangle left out. */
  m = (tetmesh_t*)&log; /* must be reset to NULL */
  CHECK_FAILS_WITH(
      tetmesh_generate(0, 8, kCubeXyz, 11, kCubeTri, NULL, NULL, NULL, NULL, NULL, NULL, &m),
      TETMESH_ERROR_INVALID_MESH, "triangle");
  CHECK(m == NULL);
  /* Inconsistent orientation: one triangle flipped. */
  memcpy(tri, kCubeTri, sizeof tri);
  tri[1] = kCubeTri[2];
  tri[2] = kCubeTri[1];
  CHECK_FAILS(tetmesh_generate(0, 8, kCubeXyz, 12, tri, NULL, NULL, NULL, NULL, NULL, NULL, &m),
              TETMESH_ERROR_INVALID_MESH);
  /* A degenerate triangle (repeated node). */
  memcpy(tri, kCubeTri, sizeof tri);
  tri[2] = tri[1];
  CHECK_FAILS(tetmesh_generate(0, 8, kCubeXyz, 12, tri, NULL, NULL, NULL, NULL, NULL, NULL, &m),
              TETMESH_ERROR_INVALID_MESH);

  /* Arguments. */
  CHECK_FAILS_WITH(
      tetmesh_generate(2, 8, kCubeXyz, 12, kCubeTri, NULL, NULL, NULL, NULL, NULL, NULL, &m),
      TETMESH_ERROR_INVALID_ARGUMENT, "index_base");
  CHECK_FAILS_WITH(
      tetmesh_generate(0, 8, NULL, 12, kCubeTri, NULL, NULL, NULL, NULL, NULL, NULL, &m),
      TETMESH_ERROR_INVALID_ARGUMENT, "xyz is NULL");
  CHECK_FAILS_WITH(
      tetmesh_generate(0, 8, kCubeXyz, 12, kCubeTri, NULL, NULL, NULL, NULL, NULL, NULL, NULL),
      TETMESH_ERROR_INVALID_ARGUMENT, "out is NULL");
  memcpy(tri, kCubeTri, sizeof tri);
  tri[3 * 5 + 1] = 8;
  CHECK_FAILS_WITH(
      tetmesh_generate(0, 8, kCubeXyz, 12, tri, NULL, NULL, NULL, NULL, NULL, NULL, &m),
      TETMESH_ERROR_INVALID_ARGUMENT, "triangle 5 node 1 = 8");
  memcpy(nan_xyz, kCubeXyz, sizeof nan_xyz);
  nan_xyz[7] = NAN;
  CHECK_FAILS_WITH(
      tetmesh_generate(0, 8, nan_xyz, 12, kCubeTri, NULL, NULL, NULL, NULL, NULL, NULL, &m),
      TETMESH_ERROR_INVALID_ARGUMENT, "point 2");
  memset(&r, 0, sizeof r);
  CHECK_FAILS_WITH(
      tetmesh_generate(0, 8, kCubeXyz, 12, kCubeTri, NULL, NULL, NULL, &r, NULL, NULL, &m),
      TETMESH_ERROR_INVALID_ARGUMENT, "struct_size");
  /* A stale sizing handle and a stale option set. */
  CHECK_OK(tetmesh_sizing_create_uniform(0.5, NULL, &sz));
  tetmesh_sizing_destroy(sz);
  CHECK_FAILS_WITH(
      tetmesh_generate(0, 8, kCubeXyz, 12, kCubeTri, NULL, sz, NULL, NULL, NULL, NULL, &m),
      TETMESH_ERROR_INVALID_ARGUMENT, "sizing is not a live");
  CHECK_OK(tetmesh_options_create(&o));
  tetmesh_options_destroy(o);
  CHECK_FAILS_WITH(
      tetmesh_generate(0, 8, kCubeXyz, 12, kCubeTri, NULL, NULL, o, NULL, NULL, NULL, &m),
      TETMESH_ERROR_INVALID_ARGUMENT, "options is not a live");
  CHECK(m == NULL);

  /* Option keys and the hole/region setters. */
  CHECK_OK(tetmesh_options_create(&o));
  CHECK_FAILS_WITH(tetmesh_options_set_int(o, "mesher", 2), TETMESH_ERROR_INVALID_ARGUMENT,
                   "mesher");
  CHECK_FAILS(tetmesh_options_set_real(o, "feature_angle", 181), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_OK(tetmesh_options_set_real(o, "feature_angle", 45));
  CHECK_OK(tetmesh_options_set_int(o, "generate_optimize", 0));
  CHECK_OK(tetmesh_options_set_holes(o, 2, holes));
  CHECK_OK(tetmesh_options_set_holes(o, 0, NULL));
  CHECK_FAILS_WITH(tetmesh_options_set_holes(o, -1, holes), TETMESH_ERROR_INVALID_ARGUMENT,
                   "n = -1");
  CHECK_FAILS_WITH(tetmesh_options_set_holes(o, 1, NULL), TETMESH_ERROR_INVALID_ARGUMENT, "xyz");
  CHECK_OK(tetmesh_options_set_regions(o, 2, holes, refs));
  CHECK_FAILS_WITH(tetmesh_options_set_regions(o, 1, holes, NULL), TETMESH_ERROR_INVALID_ARGUMENT,
                   "refs");
  CHECK_FAILS(tetmesh_options_set_holes(NULL, 0, NULL), TETMESH_ERROR_INVALID_ARGUMENT);
  tetmesh_options_destroy(o);
}

/* A region point gives every tet of the cube its ref; the cube unoptimized. */
static void test_region_ref(void) {
  tetmesh_options_t* o = NULL;
  tetmesh_t* m = NULL;
  double point[3] = {1, 1, 1};
  int32_t ref = 7;
  int64_t nn = 0, nt = 0, i;
  double* region;
  CHECK_OK(tetmesh_options_create(&o));
  CHECK_OK(tetmesh_options_set_regions(o, 1, point, &ref));
  CHECK_OK(tetmesh_options_set_int(o, "generate_optimize", 0));
  CHECK_OK(
      tetmesh_generate(0, 8, kCubeXyz, 12, kCubeTri, kCubeTags, NULL, o, NULL, NULL, NULL, &m));
  tetmesh_options_destroy(o);
  if (!m) return;
  CHECK_OK(tetmesh_get_sizes(m, &nn, &nt));
  region = (double*)malloc(sizeof(double) * (size_t)nt);
  CHECK_OK(tetmesh_tet_measure(m, TETMESH_MEASURE_REGION, nt, region));
  for (i = 0; i < nt; ++i) CHECK(region[i] == 7);
  free(region);
  tetmesh_destroy(m);
}

/* Writes the cube as an OFF file; 1 on success. */
static int write_cube_off(const char* path) {
  FILE* f = fopen(path, "w");
  int i;
  if (!f) return 0;
  fprintf(f, "OFF\n8 12 0\n");
  for (i = 0; i < 8; ++i)
    fprintf(f, "%g %g %g\n", kCubeXyz[3 * i], kCubeXyz[3 * i + 1], kCubeXyz[3 * i + 2]);
  for (i = 0; i < 12; ++i)
    fprintf(f, "3 %d %d %d\n", kCubeTri[3 * i], kCubeTri[3 * i + 1], kCubeTri[3 * i + 2]);
  return fclose(f) == 0;
}

/* tetmesh_generate_file on `surface` with the mesher, a .tags file written here and the
 * file's own sizing field; the tags come back on the boundary. */
static void generate_file_with_tags(const char* surface, int mesher, const char* out_dir) {
  char tags[1024];
  tetmesh_t* m = NULL;
  tetmesh_sizing_t* sz = NULL;
  tetmesh_options_t* o = NULL;
  tetmesh_generate_report r;
  int64_t nb = 0, i, nn = 0, nt = 0, bad = 0;
  int32_t *btri, *btag;
  int count[4] = {0, 0, 0, 0};
  double h = 0, centre[3] = {0, 0, 0};
  FILE* f;
  tetmesh_status s;
  CHECK_OK(tetmesh_options_create(&o));
  CHECK_OK(tetmesh_options_set_int(o, "mesher", mesher));
  s = tetmesh_generate_file(surface, NULL, NULL, o, NULL, NULL, NULL, &m);
  if (mesher == 1 && s == TETMESH_ERROR_UNSUPPORTED) {
    tetmesh_options_destroy(o);
    return;
  }
  CHECK_OK(s);
  if (!m) {
    tetmesh_options_destroy(o);
    return;
  }
  CHECK_OK(tetmesh_get_boundary_sizes(m, &nb));
  CHECK(nb > 0);
  tetmesh_destroy(m);
  m = NULL;
  snprintf(tags, sizeof tags, "%s/generate_%d.tags", out_dir, mesher);
  f = fopen(tags, "w");
  CHECK(f != NULL);
  if (!f) return;
  for (i = 0; i < nb; ++i) fprintf(f, "%d\n", (int)(i % 3 + 1));
  fclose(f);
  CHECK_OK(tetmesh_sizing_create_surface_file(surface, NULL, &sz));
  CHECK_OK(tetmesh_sizing_evaluate(sz, 1, centre, &h));
  CHECK(h > 0);
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  CHECK_OK(tetmesh_generate_file(surface, tags, sz, o, &r, NULL, NULL, &m));
  tetmesh_sizing_destroy(sz);
  tetmesh_options_destroy(o);
  if (!m) return;
  CHECK_OK(tetmesh_check(m, &bad));
  CHECK(r.surface_triangles == nb);
  CHECK_OK(tetmesh_get_sizes(m, &nn, &nt));
  CHECK(r.tets == nt && r.nodes == nn);
  btri = (int32_t*)malloc(sizeof(int32_t) * 3 * (size_t)nb);
  btag = (int32_t*)malloc(sizeof(int32_t) * (size_t)nb);
  CHECK_OK(tetmesh_get_boundary(m, nb, btri, btag));
  for (i = 0; i < nb; ++i)
    if (btag[i] >= 1 && btag[i] <= 3) ++count[btag[i]];
  /* every tag of the file is kept: as many triangles of each tag as written */
  CHECK(count[1] == (nb + 2) / 3 && count[2] == (nb + 1) / 3 && count[3] == nb / 3);
  free(btri);
  free(btag);
  tetmesh_destroy(m);
}

/* Files: the cube written here (seed mesher), tests/data S00 (TetGen, when built in), and
 * errors naming the file. */
static void test_file(const char* out_dir, const char* data_dir) {
  char cube[1024], part1[1024], bad_tags[1024];
  tetmesh_t* m = NULL;
  tetmesh_sizing_t* sz = NULL;
  FILE* f;
  snprintf(cube, sizeof cube, "%s/generate_cube.off", out_dir);
  snprintf(part1, sizeof part1, "%s/surfaces/S00_netgen_part1/netgen_part1.off", data_dir);
  snprintf(bad_tags, sizeof bad_tags, "%s/generate_short.tags", out_dir);
  CHECK(write_cube_off(cube));
  generate_file_with_tags(cube, 0, out_dir);
  generate_file_with_tags(part1, 1, out_dir);
  f = fopen(bad_tags, "w");
  if (f) {
    fprintf(f, "1\n2\n");
    fclose(f);
  }
  CHECK_FAILS_WITH(tetmesh_generate_file(cube, bad_tags, NULL, NULL, NULL, NULL, NULL, &m),
                   TETMESH_ERROR_INVALID_MESH, "generate_short.tags");
  CHECK_FAILS_WITH(
      tetmesh_generate_file("no_such_surface.off", NULL, NULL, NULL, NULL, NULL, NULL, &m),
      TETMESH_ERROR_IO, "no_such_surface.off");
  CHECK_FAILS_WITH(tetmesh_sizing_create_surface_file("no_such_surface.off", NULL, &sz),
                   TETMESH_ERROR_IO, "no_such_surface.off");
  CHECK(m == NULL && sz == NULL);
}

static void test_wcn_bound(void) {
  /* A regular tet's faces: the bound is 1. The cube's right isosceles triangles: above. */
  const double reg[12] = {1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1};
  const int32_t reg_tri[12] = {1, 2, 3, 1, 4, 2, 1, 3, 4, 2, 4, 3}; /* base 1 */
  double bound = 0;
  int64_t worst = -5;
  CHECK_OK(tetmesh_surface_wcn_bound(1, 4, reg, 4, reg_tri, &bound, &worst));
  CHECK(fabs(bound - 1) < 1e-9 && worst >= 1 && worst <= 4);
  CHECK_OK(tetmesh_surface_wcn_bound(0, 8, kCubeXyz, 12, kCubeTri, &bound, NULL));
  CHECK(bound > 1.01 && bound < 2);
  CHECK_FAILS_WITH(tetmesh_surface_wcn_bound(0, 8, kCubeXyz, 12, kCubeTri, NULL, NULL),
                   TETMESH_ERROR_INVALID_ARGUMENT, "bound");
  CHECK_FAILS_WITH(tetmesh_surface_wcn_bound(1, 4, reg, 4, kCubeTri, &bound, NULL),
                   TETMESH_ERROR_INVALID_ARGUMENT, "triangle 1 node 1 = 0");
}

/* An options handle passes only the keys set on it: one made for generate_seed alone gives
 * the same mesh as no options (it brought the optimizer's lexicographic final run back). */
static void test_options_override_only_keys_set(void) {
  tetmesh_t *by_null = NULL, *by_seed = NULL;
  tetmesh_options_t* o = NULL;
  tetmesh_sizing_t* h = NULL;
  int64_t n1 = 0, t1 = 0, n2 = 0, t2 = 0;
  CHECK_OK(tetmesh_sizing_create_uniform(0.5, NULL, &h));
  CHECK_OK(tetmesh_generate(0, 8, kCubeXyz, 12, kCubeTri, kCubeTags, h, NULL, NULL, NULL, NULL,
                            &by_null));
  CHECK_OK(tetmesh_options_create(&o));
  CHECK_OK(tetmesh_options_set_int(o, "generate_seed", 1));
  CHECK_OK(
      tetmesh_generate(0, 8, kCubeXyz, 12, kCubeTri, kCubeTags, h, o, NULL, NULL, NULL, &by_seed));
  CHECK_OK(tetmesh_get_sizes(by_null, &n1, &t1));
  CHECK_OK(tetmesh_get_sizes(by_seed, &n2, &t2));
  CHECK(n1 == n2 && t1 == t2);
  if (n1 == n2 && t1 == t2) {
    double* x1 = (double*)malloc(sizeof(double) * 3 * (size_t)n1);
    double* x2 = (double*)malloc(sizeof(double) * 3 * (size_t)n2);
    int32_t* e1 = (int32_t*)malloc(sizeof(int32_t) * 4 * (size_t)t1);
    int32_t* e2 = (int32_t*)malloc(sizeof(int32_t) * 4 * (size_t)t2);
    CHECK_OK(tetmesh_get_nodes(by_null, n1, x1));
    CHECK_OK(tetmesh_get_nodes(by_seed, n2, x2));
    CHECK_OK(tetmesh_get_tets(by_null, t1, e1, NULL));
    CHECK_OK(tetmesh_get_tets(by_seed, t2, e2, NULL));
    CHECK(memcmp(x1, x2, sizeof(double) * 3 * (size_t)n1) == 0);
    CHECK(memcmp(e1, e2, sizeof(int32_t) * 4 * (size_t)t1) == 0);
    free(x1);
    free(x2);
    free(e1);
    free(e2);
  }
  tetmesh_destroy(by_seed);
  tetmesh_destroy(by_null);
  tetmesh_options_destroy(o);
  tetmesh_sizing_destroy(h);
}

/* S00's needle tets end at the surface's bound through apex moves (seed mesher): the C report
 * carries their count and stage time (appended fields). */
static void test_apex_moves_reported(const char* data_dir) {
  char part1[1024];
  tetmesh_t* m = NULL;
  tetmesh_generate_report r;
  snprintf(part1, sizeof part1, "%s/surfaces/S00_netgen_part1/netgen_part1.off", data_dir);
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  CHECK_OK(tetmesh_generate_file(part1, NULL, NULL, NULL, &r, NULL, NULL, &m));
  CHECK(r.apex_moves > 0);
  CHECK(r.seconds_apex_moves > 0 && r.seconds_apex_moves <= r.seconds);
  CHECK(r.max_wcn > 50.0 && r.max_wcn < 50.46); /* the bound is 50.45917 */
  tetmesh_destroy(m);
}

int main(int argc, char** argv) {
  const char* out_dir = argc > 1 ? argv[1] : ".";
  const char* data_dir = argc > 2 ? argv[2] : "tests/data";
  generate_cube(0, 0);
  generate_cube(0, 1);
  if (generate_cube(1, 0)) generate_cube(1, 1);
  test_cancel_and_errors();
  test_region_ref();
  test_file(out_dir, data_dir);
  test_apex_moves_reported(data_dir);
  test_wcn_bound();
  test_options_override_only_keys_set();
  return check_summary("c_api_generate_test");
}
