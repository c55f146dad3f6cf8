/* The sizing handles of the C API (tetmesh_sizing_*) from a C99 program: uniform, surface and
 * .vdb fields, the .vdb round trip, argument errors, stale handles and evaluation of one
 * handle from several threads at once. */
#define _POSIX_C_SOURCE 200809L /* pthreads under -std=c99 */
#include <math.h>
#include <pthread.h>
#include <stdio.h>

#include "tetmesh.h"

static pthread_mutex_t g_check_mutex = PTHREAD_MUTEX_INITIALIZER;
#define CHECK_LOCK() pthread_mutex_lock(&g_check_mutex)
#define CHECK_UNLOCK() pthread_mutex_unlock(&g_check_mutex)
#include "check.h"

/* The surface of the cube [0, 2]^3, 8 nodes and 12 outward triangles, 0-based. */
static const double kCubeXyz[24] = {0, 0, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0,
                                    0, 0, 2, 2, 0, 2, 2, 2, 2, 0, 2, 2};
static const int32_t kCubeTri[36] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                     1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};

#define NPTS 64
static double g_points[3 * NPTS];

static void make_points(void) {
  int i;
  for (i = 0; i < NPTS; ++i) { /* inside, on and outside the cube */
    g_points[3 * i] = -1.0 + 4.0 * (i % 4) / 3.0;
    g_points[3 * i + 1] = -1.0 + 4.0 * ((i / 4) % 4) / 3.0;
    g_points[3 * i + 2] = -1.0 + 4.0 * (i / 16) / 3.0;
  }
}

static void test_uniform(void) {
  tetmesh_sizing_t* s = NULL;
  double h[NPTS];
  int i;
  CHECK_OK(tetmesh_sizing_create_uniform(0.25, NULL, &s));
  CHECK_OK(tetmesh_sizing_evaluate(s, NPTS, g_points, h));
  for (i = 0; i < NPTS; ++i) CHECK(h[i] == 0.25);
  CHECK_OK(tetmesh_sizing_evaluate(s, 0, NULL, NULL));
  CHECK_FAILS_WITH(tetmesh_sizing_evaluate(s, -1, g_points, h), TETMESH_ERROR_INVALID_ARGUMENT,
                   "n = -1");
  CHECK_FAILS_WITH(tetmesh_sizing_evaluate(s, 1, NULL, h), TETMESH_ERROR_INVALID_ARGUMENT, "xyz");
  CHECK_FAILS_WITH(tetmesh_sizing_evaluate(s, 1, g_points, NULL), TETMESH_ERROR_INVALID_ARGUMENT,
                   "h is NULL");
  CHECK_FAILS(tetmesh_sizing_write_vdb(s, "uniform.vdb"), TETMESH_ERROR_UNSUPPORTED);
  tetmesh_sizing_destroy(s);
}

static void test_surface_and_vdb(const char* out_dir) {
  tetmesh_sizing_t *s = NULL, *back = NULL, *s1 = NULL;
  tetmesh_options_t* o = NULL;
  double h[NPTS], h_back[NPTS], h1[NPTS];
  int32_t tri1[36];
  char path[1024];
  int i;
  CHECK_OK(tetmesh_options_create(&o));
  CHECK_OK(tetmesh_options_set_real(o, "hmin", 0.5));
  CHECK_OK(tetmesh_options_set_real(o, "hmax", 1.5));
  CHECK_OK(tetmesh_options_set_real(o, "hgrad", 1.5));
  CHECK_OK(tetmesh_sizing_create_surface(0, 8, kCubeXyz, 12, kCubeTri, o, &s));
  CHECK_OK(tetmesh_sizing_evaluate(s, NPTS, g_points, h));
  for (i = 0; i < NPTS; ++i) CHECK(h[i] >= 0.5 - 1e-6 && h[i] <= 1.5 + 1e-6);
  /* 1-based triangles give the same field. */
  for (i = 0; i < 36; ++i) tri1[i] = kCubeTri[i] + 1;
  CHECK_OK(tetmesh_sizing_create_surface(1, 8, kCubeXyz, 12, tri1, o, &s1));
  CHECK_OK(tetmesh_sizing_evaluate(s1, NPTS, g_points, h1));
  for (i = 0; i < NPTS; ++i) CHECK(h1[i] == h[i]);
  /* The .vdb round trip gives the same values. */
  snprintf(path, sizeof path, "%s/c_api_sizing_cube.vdb", out_dir);
  CHECK_OK(tetmesh_sizing_write_vdb(s, path));
  CHECK_OK(tetmesh_sizing_create_vdb(path, o, &back));
  CHECK_OK(tetmesh_sizing_evaluate(back, NPTS, g_points, h_back));
  for (i = 0; i < NPTS; ++i) CHECK(fabs(h_back[i] - h[i]) <= 1e-6 * h[i]);
  tetmesh_sizing_destroy(back);
  tetmesh_sizing_destroy(s1);
  tetmesh_sizing_destroy(s);
  tetmesh_options_destroy(o);
}

static void test_errors(const char* out_dir) {
  tetmesh_sizing_t* s = (tetmesh_sizing_t*)&g_points; /* overwritten with NULL on failure */
  tetmesh_options_t* o = NULL;
  int32_t bad_tri[36];
  double bad_xyz[24];
  char path[1024];
  FILE* f;
  int i;
  CHECK_FAILS_WITH(tetmesh_sizing_create_uniform(0.0, NULL, &s), TETMESH_ERROR_INVALID_ARGUMENT,
                   "h = ");
  CHECK(s == NULL);
  /* %g, not std::to_string's fixed "-1.000000". */
  CHECK_FAILS_WITH(tetmesh_sizing_create_uniform(-1.0, NULL, &s), TETMESH_ERROR_INVALID_ARGUMENT,
                   "h = -1 must be");
  CHECK_FAILS(tetmesh_sizing_create_uniform(NAN, NULL, &s), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_FAILS_WITH(tetmesh_sizing_create_uniform(1.0, NULL, NULL), TETMESH_ERROR_INVALID_ARGUMENT,
                   "out is NULL");
  /* Options: out of bounds, and hmin > hmax. */
  CHECK_OK(tetmesh_options_create(&o));
  CHECK_FAILS_WITH(tetmesh_options_set_real(o, "hgrad", 0.5), TETMESH_ERROR_INVALID_ARGUMENT,
                   "hgrad");
  CHECK_FAILS(tetmesh_options_set_real(o, "hmin", -1.0), TETMESH_ERROR_INVALID_ARGUMENT);
  CHECK_OK(tetmesh_options_set_real(o, "hmin", 2.0));
  CHECK_OK(tetmesh_options_set_real(o, "hmax", 1.0));
  CHECK_FAILS_WITH(tetmesh_sizing_create_surface(0, 8, kCubeXyz, 12, kCubeTri, o, &s),
                   TETMESH_ERROR_INVALID_ARGUMENT, "hmin");
  tetmesh_options_destroy(o);
  /* A destroyed option set. */
  CHECK_FAILS_WITH(tetmesh_sizing_create_uniform(1.0, o, &s), TETMESH_ERROR_INVALID_ARGUMENT,
                   "options is not a live");
  /* Bad surfaces. */
  for (i = 0; i < 36; ++i) bad_tri[i] = kCubeTri[i];
  bad_tri[7] = 8;
  CHECK_FAILS_WITH(tetmesh_sizing_create_surface(0, 8, kCubeXyz, 12, bad_tri, NULL, &s),
                   TETMESH_ERROR_INVALID_ARGUMENT, "triangle 2");
  bad_tri[7] = bad_tri[6];
  CHECK_FAILS_WITH(tetmesh_sizing_create_surface(0, 8, kCubeXyz, 12, bad_tri, NULL, &s),
                   TETMESH_ERROR_INVALID_ARGUMENT, "repeats a node");
  for (i = 0; i < 24; ++i) bad_xyz[i] = kCubeXyz[i];
  bad_xyz[13] = NAN;
  CHECK_FAILS_WITH(tetmesh_sizing_create_surface(0, 8, bad_xyz, 12, kCubeTri, NULL, &s),
                   TETMESH_ERROR_INVALID_ARGUMENT, "node 4");
  CHECK_FAILS_WITH(tetmesh_sizing_create_surface(2, 8, kCubeXyz, 12, kCubeTri, NULL, &s),
                   TETMESH_ERROR_INVALID_ARGUMENT, "index_base");
  CHECK_FAILS_WITH(tetmesh_sizing_create_surface(0, 8, kCubeXyz, 0, kCubeTri, NULL, &s),
                   TETMESH_ERROR_INVALID_ARGUMENT, "ntri");
  CHECK_FAILS_WITH(tetmesh_sizing_create_surface(0, 8, NULL, 12, kCubeTri, NULL, &s),
                   TETMESH_ERROR_INVALID_ARGUMENT, "xyz is NULL");
  CHECK_FAILS_WITH(tetmesh_sizing_create_surface(0, 8, kCubeXyz, 12, NULL, NULL, &s),
                   TETMESH_ERROR_INVALID_ARGUMENT, "tri is NULL");
  /* Unreadable and bad .vdb files are named. */
  snprintf(path, sizeof path, "%s/no_such_sizing.vdb", out_dir);
  CHECK_FAILS_WITH(tetmesh_sizing_create_vdb(path, NULL, &s), TETMESH_ERROR_IO, "no_such_sizing");
  snprintf(path, sizeof path, "%s/c_api_sizing_garbage.vdb", out_dir);
  f = fopen(path, "wb");
  CHECK(f != NULL);
  if (f) {
    fputs("not a vdb file", f);
    fclose(f);
  }
  CHECK_FAILS_WITH(tetmesh_sizing_create_vdb(path, NULL, &s), TETMESH_ERROR_IO,
                   "c_api_sizing_garbage");
  CHECK_FAILS_WITH(tetmesh_sizing_create_vdb(NULL, NULL, &s), TETMESH_ERROR_INVALID_ARGUMENT,
                   "path is NULL");
  CHECK(s == NULL);
  /* NULL and stale handles. */
  tetmesh_sizing_destroy(NULL);
  CHECK_FAILS_WITH(tetmesh_sizing_evaluate(NULL, 1, g_points, bad_xyz),
                   TETMESH_ERROR_INVALID_ARGUMENT, "sizing is NULL");
  CHECK_OK(tetmesh_sizing_create_uniform(1.0, NULL, &s));
  tetmesh_sizing_destroy(s);
  CHECK_FAILS_WITH(tetmesh_sizing_evaluate(s, 1, g_points, bad_xyz), TETMESH_ERROR_INVALID_ARGUMENT,
                   "not a live sizing");
  CHECK_FAILS(tetmesh_sizing_write_vdb(s, path), TETMESH_ERROR_INVALID_ARGUMENT);
  tetmesh_sizing_destroy(s); /* a second destroy is a no-op */
}

struct job {
  const tetmesh_sizing_t* sizing;
  double h[NPTS];
  tetmesh_status status;
};

static void* evaluate_job(void* arg) {
  struct job* j = (struct job*)arg;
  int round;
  for (round = 0; round < 50 && j->status == TETMESH_OK; ++round)
    j->status = tetmesh_sizing_evaluate(j->sizing, NPTS, g_points, j->h);
  return NULL;
}

static void test_threads(void) {
  tetmesh_sizing_t* s = NULL;
  double h[NPTS];
  struct job jobs[4];
  pthread_t threads[4];
  int i, k;
  CHECK_OK(tetmesh_sizing_create_surface(0, 8, kCubeXyz, 12, kCubeTri, NULL, &s));
  CHECK_OK(tetmesh_sizing_evaluate(s, NPTS, g_points, h));
  for (i = 0; i < 4; ++i) {
    jobs[i].sizing = s;
    jobs[i].status = TETMESH_OK;
    CHECK(pthread_create(&threads[i], NULL, evaluate_job, &jobs[i]) == 0);
  }
  for (i = 0; i < 4; ++i) CHECK(pthread_join(threads[i], NULL) == 0);
  for (i = 0; i < 4; ++i) {
    CHECK(jobs[i].status == TETMESH_OK);
    for (k = 0; k < NPTS; ++k) CHECK(jobs[i].h[k] == h[k]);
  }
  tetmesh_sizing_destroy(s);
}

/* The default field of the bunny surface (tests/data, read with a minimal OFF reader): positive
 * and finite at the nodes, at most max(bbox diagonal / 5, longest edge) there, and no smaller
 * far away than at any node (it grows away from the surface). */
static void test_bunny(const char* data_dir) {
  char path[1024];
  FILE* f;
  long nv = 0, nf = 0, ne = 0, i, k, ok = 1;
  double *xyz, *h, lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  double diag = 0, longest = 0, hmax_node = 0, far[3], h_far = 0;
  int32_t* tri;
  tetmesh_sizing_t* s = NULL;
  snprintf(path, sizeof path, "%s/surfaces/S02_npm_bunny/npm_bunny.off", data_dir);
  f = fopen(path, "r");
  CHECK(f != NULL);
  if (!f) return;
  CHECK(fscanf(f, "OFF %ld %ld %ld", &nv, &nf, &ne) == 3 && nv > 3 && nf > 3);
  xyz = (double*)malloc(sizeof(double) * 3 * (size_t)nv);
  h = (double*)malloc(sizeof(double) * (size_t)nv);
  tri = (int32_t*)malloc(sizeof(int32_t) * 3 * (size_t)nf);
  for (i = 0; i < 3 * nv && ok; ++i) ok = fscanf(f, "%lf", &xyz[i]) == 1;
  for (i = 0; i < nf && ok; ++i) {
    int n = 0, a = 0, b = 0, c = 0;
    ok = fscanf(f, "%d %d %d %d", &n, &a, &b, &c) == 4 && n == 3;
    tri[3 * i] = a;
    tri[3 * i + 1] = b;
    tri[3 * i + 2] = c;
  }
  fclose(f);
  CHECK(ok);
  for (i = 0; i < nv; ++i)
    for (k = 0; k < 3; ++k) {
      if (xyz[3 * i + k] < lo[k]) lo[k] = xyz[3 * i + k];
      if (xyz[3 * i + k] > hi[k]) hi[k] = xyz[3 * i + k];
    }
  for (k = 0; k < 3; ++k) diag += (hi[k] - lo[k]) * (hi[k] - lo[k]);
  diag = sqrt(diag);
  for (i = 0; i < 3 * nf; ++i) {
    const double* p = &xyz[3 * tri[i]];
    const double* q = &xyz[3 * tri[i % 3 == 2 ? i - 2 : i + 1]];
    const double d = sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                          (p[2] - q[2]) * (p[2] - q[2]));
    if (d > longest) longest = d;
  }
  CHECK_OK(tetmesh_sizing_create_surface(0, nv, xyz, nf, tri, NULL, &s));
  CHECK_OK(tetmesh_sizing_evaluate(s, nv, xyz, h));
  for (i = 0; i < nv; ++i) {
    CHECK(isfinite(h[i]) && h[i] > 0);
    CHECK(h[i] <= (diag / 5 > longest ? diag / 5 : longest) * (1 + 1e-6));
    if (h[i] > hmax_node) hmax_node = h[i];
  }
  for (k = 0; k < 3; ++k) far[k] = hi[k] + 10 * diag;
  CHECK_OK(tetmesh_sizing_evaluate(s, 1, far, &h_far));
  CHECK(h_far >= hmax_node);
  tetmesh_sizing_destroy(s);
  free(tri);
  free(h);
  free(xyz);
}

int main(int argc, char** argv) {
  const char* out_dir = argc > 1 ? argv[1] : ".";
  const char* data_dir = argc > 2 ? argv[2] : "tests/data";
  make_points();
  test_bunny(data_dir);
  test_uniform();
  test_surface_and_vdb(out_dir);
  test_errors(out_dir);
  test_threads();
  return check_summary("c_api_sizing_test");
}
