/* Point location, field transfer, set_nodes and tangled meshes through the C API, in C99:
 * locate against a brute-force oracle on a box (inside, on nodes, faces, outside), the same
 * locator from 4 threads, exact transfer of linear fields, and errors naming the argument. */
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "grid_mesh.h"

#define N 4 /* the box [0, N]^3 */

static double clampd(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

/* Distance from p to the box [0, N]^3 (0 inside). */
static double box_distance(const double* p) {
  double d2 = 0;
  int k;
  for (k = 0; k < 3; ++k) {
    const double e = p[k] - clampd(p[k], 0, N);
    d2 += e * e;
  }
  return sqrt(d2);
}

static uint32_t g_state = 12345u;
static double uniform(double lo, double hi) {
  g_state = g_state * 1664525u + 1013904223u;
  return lo + (hi - lo) * (double)(g_state >> 8) / 16777216.0;
}

/* Checks one answer: bary sums to 1, rebuilds p (inside) or the nearest box point. */
static void check_answer(const grid_mesh* g, const double* p, int32_t tet, const double* bary,
                         double distance) {
  double q[3] = {0, 0, 0}, sum = 0, target[3], gap2 = 0;
  int j, k;
  CHECK(tet >= 0 && tet < g->ntets);
  if (tet < 0 || tet >= g->ntets) return;
  for (j = 0; j < 4; ++j) {
    CHECK(bary[j] >= -1e-9);
    sum += bary[j];
    for (k = 0; k < 3; ++k) q[k] += bary[j] * g->xyz[3 * g->tets[4 * tet + j] + k];
  }
  CHECK(fabs(sum - 1) < 1e-12);
  CHECK(fabs(distance - box_distance(p)) < 1e-12);
  for (k = 0; k < 3; ++k) {
    target[k] = clampd(p[k], 0, N);
    gap2 += (q[k] - target[k]) * (q[k] - target[k]);
  }
  CHECK(sqrt(gap2) < 1e-12);
}

typedef struct {
  const tetmesh_locator_t* locator;
  const double* pts;
  int64_t n;
  int32_t* tet;
  double* bary;
  double* dist;
  tetmesh_status status;
} locate_job;

static void* run_locate(void* arg) {
  locate_job* j = (locate_job*)arg;
  j->status = tetmesh_locate(j->locator, j->n, j->pts, j->tet, j->bary, j->dist);
  return NULL;
}

static void test_locator(const grid_mesh* g, tetmesh_t* mesh) {
  enum { kRandom = 2000 };
  const int64_t n = kRandom + 3 * g->ntets;
  double* pts = (double*)malloc(sizeof(double) * 3 * (size_t)n);
  int32_t* tet = (int32_t*)malloc(sizeof(int32_t) * (size_t)n);
  double* bary = (double*)malloc(sizeof(double) * 4 * (size_t)n);
  double* dist = (double*)malloc(sizeof(double) * (size_t)n);
  tetmesh_locator_t* loc = NULL;
  int64_t i;
  int k, t;
  for (i = 0; i < kRandom; ++i)
    for (k = 0; k < 3; ++k) pts[3 * i + k] = uniform(-1.5, N + 1.5);
  /* a node, an edge midpoint and a face centroid of every tet */
  for (t = 0; t < g->ntets; ++t) {
    const int32_t* v = g->tets + 4 * t;
    double* p = pts + 3 * (kRandom + 3 * t);
    for (k = 0; k < 3; ++k) {
      p[k] = g->xyz[3 * v[0] + k];
      p[3 + k] = 0.5 * (g->xyz[3 * v[1] + k] + g->xyz[3 * v[2] + k]);
      p[6 + k] = (g->xyz[3 * v[1] + k] + g->xyz[3 * v[2] + k] + g->xyz[3 * v[3] + k]) / 3;
    }
  }
  CHECK_OK(tetmesh_locator_create(mesh, &loc));
  CHECK_OK(tetmesh_locate(loc, n, pts, tet, bary, dist));
  for (i = 0; i < n; ++i) check_answer(g, pts + 3 * i, tet[i], bary + 4 * i, dist[i]);
  for (i = kRandom; i < n; ++i) CHECK(dist[i] == 0);

  /* One locator, four threads at once: the same answers. */
  {
    pthread_t threads[4];
    locate_job jobs[4];
    int w;
    for (w = 0; w < 4; ++w) {
      jobs[w].locator = loc;
      jobs[w].pts = pts;
      jobs[w].n = n;
      jobs[w].tet = (int32_t*)malloc(sizeof(int32_t) * (size_t)n);
      jobs[w].bary = (double*)malloc(sizeof(double) * 4 * (size_t)n);
      jobs[w].dist = (double*)malloc(sizeof(double) * (size_t)n);
      pthread_create(&threads[w], NULL, run_locate, &jobs[w]);
    }
    for (w = 0; w < 4; ++w) {
      pthread_join(threads[w], NULL);
      CHECK(jobs[w].status == TETMESH_OK);
      CHECK(memcmp(jobs[w].tet, tet, sizeof(int32_t) * (size_t)n) == 0);
      CHECK(memcmp(jobs[w].dist, dist, sizeof(double) * (size_t)n) == 0);
      free(jobs[w].tet);
      free(jobs[w].bary);
      free(jobs[w].dist);
    }
  }
  /* bary and distance are optional; n = 0 is fine. */
  CHECK_OK(tetmesh_locate(loc, n, pts, tet, NULL, NULL));
  CHECK_OK(tetmesh_locate(loc, 0, NULL, NULL, NULL, NULL));
  /* Errors name the argument. */
  pts[3 * 2 + 1] = NAN;
  CHECK_FAILS_WITH(tetmesh_locate(loc, 3, pts, tet, bary, dist), TETMESH_ERROR_INVALID_ARGUMENT,
                   "xyz: point 2 component 1");
  CHECK_FAILS_WITH(tetmesh_locate(loc, -1, pts, tet, bary, dist), TETMESH_ERROR_INVALID_ARGUMENT,
                   "n = -1");
  CHECK_FAILS_WITH(tetmesh_locate(loc, 1, pts, NULL, bary, dist), TETMESH_ERROR_INVALID_ARGUMENT,
                   "tet is NULL");
  tetmesh_locator_destroy(loc);
  CHECK_FAILS_WITH(tetmesh_locate(loc, 1, pts, tet, bary, dist), TETMESH_ERROR_INVALID_ARGUMENT,
                   "not a live locator");
  tetmesh_locator_destroy(loc); /* a no-op */
  free(pts);
  free(tet);
  free(bary);
  free(dist);
}

/* The locator is a snapshot: it outlives its mesh, with the tet ids in the mesh's base. */
static void test_locator_outlives_mesh_and_keeps_base(const grid_mesh* g) {
  tetmesh_t* mesh = NULL;
  tetmesh_locator_t* loc = NULL;
  const double p[3] = {1.25, 2.5, 0.75};
  int32_t tet0 = -1, tet1 = -1;
  CHECK_OK(tetmesh_create(&mesh, 0, g->nnodes, g->xyz, g->ntets, g->tets, NULL));
  CHECK_OK(tetmesh_locator_create(mesh, &loc));
  CHECK_OK(tetmesh_set_index_base(mesh, 1));
  tetmesh_locator_t* loc1 = NULL;
  CHECK_OK(tetmesh_locator_create(mesh, &loc1));
  tetmesh_destroy(mesh);
  CHECK_OK(tetmesh_locate(loc, 1, p, &tet0, NULL, NULL));
  CHECK_OK(tetmesh_locate(loc1, 1, p, &tet1, NULL, NULL));
  CHECK(tet1 == tet0 + 1);
  tetmesh_locator_destroy(loc);
  tetmesh_locator_destroy(loc1);
}

static void linear(const double* p, double* f) {
  f[0] = 1 + 2 * p[0] - 3 * p[1] + 0.5 * p[2];
  f[1] = p[2] - p[0];
}

static void test_transfer(const grid_mesh* g, tetmesh_t* from) {
  grid_mesh h = {0, 0, NULL, NULL};
  tetmesh_t* to = NULL;
  double *src, *dst, *csrc, *cdst;
  int64_t i, outside = -1;
  CHECK(grid_mesh_make(&h, 3, 0.3, 7) == 0);
  for (i = 0; i < 3 * h.nnodes; ++i) h.xyz[i] *= (double)N / 3; /* the same box */
  CHECK_OK(tetmesh_create(&to, 0, h.nnodes, h.xyz, h.ntets, h.tets, NULL));
  src = (double*)malloc(sizeof(double) * 2 * (size_t)g->nnodes);
  dst = (double*)malloc(sizeof(double) * 2 * (size_t)h.nnodes);
  for (i = 0; i < g->nnodes; ++i) linear(g->xyz + 3 * i, src + 2 * i);
  CHECK_OK(tetmesh_transfer_nodal(from, to, 2, 2 * g->nnodes, src, 2 * h.nnodes, dst, &outside));
  CHECK(outside == 0);
  for (i = 0; i < h.nnodes; ++i) {
    double f[2];
    linear(h.xyz + 3 * i, f);
    CHECK(fabs(dst[2 * i] - f[0]) < 1e-12);
    CHECK(fabs(dst[2 * i + 1] - f[1]) < 1e-12);
  }
  CHECK_OK(tetmesh_transfer_nodal(from, to, 2, 2 * g->nnodes, src, 2 * h.nnodes, dst, NULL));
  CHECK_FAILS_WITH(
      tetmesh_transfer_nodal(from, to, 2, 2 * g->nnodes - 1, src, 2 * h.nnodes, dst, NULL),
      TETMESH_ERROR_INVALID_ARGUMENT, "src_count = ");
  CHECK_FAILS_WITH(
      tetmesh_transfer_nodal(from, to, 2, 2 * g->nnodes, src, 2 * h.nnodes - 1, dst, NULL),
      TETMESH_ERROR_BUFFER_TOO_SMALL, "dst_capacity = ");
  CHECK_FAILS_WITH(tetmesh_transfer_nodal(from, to, 0, 0, src, 2 * h.nnodes, dst, NULL),
                   TETMESH_ERROR_INVALID_ARGUMENT, "ncomp = 0");
  src[2 * 5 + 1] = NAN;
  CHECK_FAILS_WITH(tetmesh_transfer_nodal(from, to, 2, 2 * g->nnodes, src, 2 * h.nnodes, dst, NULL),
                   TETMESH_ERROR_INVALID_ARGUMENT, "src: node 5 component 1");
  CHECK_FAILS_WITH(tetmesh_transfer_nodal(NULL, to, 2, 2 * g->nnodes, src, 2 * h.nnodes, dst, NULL),
                   TETMESH_ERROR_INVALID_ARGUMENT, "from is NULL");

  /* Cell values: each new tet gets the value of an old tet holding its centroid. */
  csrc = (double*)malloc(sizeof(double) * (size_t)g->ntets);
  cdst = (double*)malloc(sizeof(double) * (size_t)h.ntets);
  for (i = 0; i < g->ntets; ++i) csrc[i] = (double)i;
  CHECK_OK(tetmesh_transfer_cell(from, to, 1, g->ntets, csrc, h.ntets, cdst));
  for (i = 0; i < h.ntets; ++i) {
    const int32_t* v = h.tets + 4 * i;
    const int64_t s = (int64_t)cdst[i];
    double c[3] = {0, 0, 0}, lo = 1;
    int j, k;
    for (j = 0; j < 4; ++j)
      for (k = 0; k < 3; ++k) c[k] += 0.25 * h.xyz[3 * v[j] + k];
    CHECK(s >= 0 && s < g->ntets);
    for (j = 0; j < 4; ++j) { /* barycentric j of c in old tet s */
      int32_t w[4];
      double sub[12], x[12];
      memcpy(w, g->tets + 4 * s, sizeof(w));
      for (k = 0; k < 4; ++k) memcpy(x + 3 * k, g->xyz + 3 * w[k], 3 * sizeof(double));
      memcpy(sub, x, sizeof(sub));
      memcpy(sub + 3 * j, c, 3 * sizeof(double));
      {
        const int32_t ids[4] = {0, 1, 2, 3};
        const double b = grid_mesh_orient(sub, ids) / grid_mesh_orient(x, ids);
        if (b < lo) lo = b;
      }
    }
    CHECK(lo >= -1e-12);
  }
  CHECK_FAILS_WITH(tetmesh_transfer_cell(from, to, 1, g->ntets + 1, csrc, h.ntets, cdst),
                   TETMESH_ERROR_INVALID_ARGUMENT, "src_count = ");
  free(csrc);
  free(cdst);
  free(src);
  free(dst);
  tetmesh_destroy(to);
  grid_mesh_free(&h);
}

static int64_t inverted(const tetmesh_t* mesh) {
  tetmesh_quality_stats q;
  memset(&q, 0, sizeof(q));
  q.struct_size = sizeof(q);
  CHECK_OK(tetmesh_quality(mesh, &q));
  return q.inverted;
}

/* set_nodes may invert tets (counted, not refused); the old coordinates make it valid again. */
static void test_set_nodes(const grid_mesh* g) {
  tetmesh_t* mesh = NULL;
  double* xyz = (double*)malloc(sizeof(double) * 3 * (size_t)g->nnodes);
  double* back = (double*)malloc(sizeof(double) * 3 * (size_t)g->nnodes);
  /* an interior node of the grid: (1, 1, 1) is node 1 + 5 + 25 = 31 */
  const int64_t v = 1 + (N + 1) + (N + 1) * (N + 1);
  CHECK_OK(tetmesh_create(&mesh, 0, g->nnodes, g->xyz, g->ntets, g->tets, NULL));
  memcpy(xyz, g->xyz, sizeof(double) * 3 * (size_t)g->nnodes);
  xyz[3 * v] += 1.6; /* past its neighbours at x = 2 */
  CHECK_OK(tetmesh_set_nodes(mesh, g->nnodes, xyz));
  CHECK(inverted(mesh) > 0);
  CHECK_FAILS_WITH(tetmesh_check(mesh, NULL), TETMESH_ERROR_INVALID_MESH, "");
  CHECK_OK(tetmesh_get_nodes(mesh, g->nnodes, back));
  CHECK(memcmp(back, xyz, sizeof(double) * 3 * (size_t)g->nnodes) == 0);
  CHECK_OK(tetmesh_set_nodes(mesh, g->nnodes, g->xyz));
  CHECK(inverted(mesh) == 0);
  CHECK_OK(tetmesh_check(mesh, NULL));
  CHECK_FAILS_WITH(tetmesh_set_nodes(mesh, g->nnodes - 1, xyz), TETMESH_ERROR_INVALID_ARGUMENT,
                   "nnodes = ");
  xyz[3 * 7 + 2] = INFINITY;
  CHECK_FAILS_WITH(tetmesh_set_nodes(mesh, g->nnodes, xyz), TETMESH_ERROR_INVALID_ARGUMENT,
                   "xyz: node 7 coordinate 2");
  CHECK_FAILS_WITH(tetmesh_set_nodes(mesh, g->nnodes, NULL), TETMESH_ERROR_INVALID_ARGUMENT,
                   "xyz is NULL");
  CHECK(inverted(mesh) == 0); /* the failed calls changed nothing */
  tetmesh_destroy(mesh);
  free(xyz);
  free(back);
}

/* A mixed orientation is refused by tetmesh_create, kept as inverted tets with the flag. */
static void test_create_flags(const grid_mesh* g) {
  tetmesh_t* mesh = NULL;
  int32_t* tets = (int32_t*)malloc(sizeof(int32_t) * 4 * (size_t)g->ntets);
  double* xyz = (double*)malloc(sizeof(double) * 3 * (size_t)g->nnodes);
  const int64_t v = 1 + (N + 1) + (N + 1) * (N + 1);
  memcpy(tets, g->tets, sizeof(int32_t) * 4 * (size_t)g->ntets);
  memcpy(xyz, g->xyz, sizeof(double) * 3 * (size_t)g->nnodes);
  xyz[3 * v] += 1.6;
  CHECK_FAILS_WITH(tetmesh_create(&mesh, 0, g->nnodes, xyz, g->ntets, tets, NULL),
                   TETMESH_ERROR_INVALID_MESH, "mixed orientation");
  CHECK(mesh == NULL);
  CHECK_OK(
      tetmesh_create_flags(&mesh, 0, g->nnodes, xyz, g->ntets, tets, NULL, TETMESH_ALLOW_INVERTED));
  CHECK(inverted(mesh) > 0);
  CHECK(inverted(mesh) < g->ntets / 2);
  tetmesh_destroy(mesh);
  CHECK_FAILS_WITH(tetmesh_create_flags(&mesh, 0, g->nnodes, xyz, g->ntets, tets, NULL, 6),
                   TETMESH_ERROR_INVALID_ARGUMENT, "flags = 6");
  CHECK_OK(tetmesh_create_flags(&mesh, 0, g->nnodes, g->xyz, g->ntets, tets, NULL, 0));
  CHECK(inverted(mesh) == 0);
  tetmesh_destroy(mesh);
  free(tets);
  free(xyz);
}

/* A shell: the 6^3 grid without its central 2^3 cubes; *inner marks the hole's nodes. */
static tetmesh_t* make_shell(double** xyz_out, int64_t* nnodes, unsigned char** inner) {
  grid_mesh g = {0, 0, NULL, NULL};
  int32_t *id, *tets;
  unsigned char* removed_node;
  double* xyz;
  int64_t t, n = 0, m = 0, v;
  tetmesh_t* mesh = NULL;
  CHECK(grid_mesh_make(&g, 6, 0.2, 5) == 0);
  id = (int32_t*)malloc(sizeof(int32_t) * (size_t)g.nnodes);
  removed_node = (unsigned char*)calloc((size_t)g.nnodes, 1);
  tets = (int32_t*)malloc(sizeof(int32_t) * 4 * (size_t)g.ntets);
  xyz = (double*)malloc(sizeof(double) * 3 * (size_t)g.nnodes);
  *inner = (unsigned char*)calloc((size_t)g.nnodes, 1);
  for (v = 0; v < g.nnodes; ++v) id[v] = -1;
  for (t = 0; t < g.ntets; ++t) {
    double c[3] = {0, 0, 0};
    int j, k, hole = 1;
    for (j = 0; j < 4; ++j)
      for (k = 0; k < 3; ++k) c[k] += 0.25 * g.xyz[3 * g.tets[4 * t + j] + k];
    for (k = 0; k < 3; ++k) hole = hole && c[k] > 2 && c[k] < 4;
    if (hole) {
      for (j = 0; j < 4; ++j) removed_node[g.tets[4 * t + j]] = 1;
      continue;
    }
    for (j = 0; j < 4; ++j) {
      const int32_t w = g.tets[4 * t + j];
      if (id[w] < 0) {
        id[w] = (int32_t)n;
        memcpy(xyz + 3 * n, g.xyz + 3 * w, 3 * sizeof(double));
        ++n;
      }
      tets[4 * m + j] = id[w];
    }
    ++m;
  }
  for (v = 0; v < g.nnodes; ++v)
    if (removed_node[v] && id[v] >= 0) (*inner)[id[v]] = 1;
  CHECK_OK(tetmesh_create(&mesh, 0, n, xyz, m, tets, NULL));
  {
    int32_t* fixed = (int32_t*)malloc(sizeof(int32_t) * (size_t)n);
    int64_t k = 0;
    for (v = 0; v < n; ++v)
      if ((*inner)[v]) fixed[k++] = (int32_t)v;
    CHECK_OK(tetmesh_set_fixed_nodes(mesh, k, fixed));
    free(fixed);
  }
  *xyz_out = xyz;
  *nnodes = n;
  free(id);
  free(removed_node);
  free(tets);
  grid_mesh_free(&g);
  return mesh;
}

/* Moving the inner body of a shell inverts over 5% of the tets; optimize untangles them all,
 * and no boundary node moves from where set_nodes put it. */
static void test_untangle_shell(void) {
  double* xyz = NULL;
  int64_t nnodes = 0, ntets = 0, ntri = 0, i, before;
  unsigned char* inner = NULL;
  tetmesh_t* mesh = make_shell(&xyz, &nnodes, &inner);
  double* after = (double*)malloc(sizeof(double) * 3 * (size_t)nnodes);
  int32_t* tris;
  tetmesh_report report;
  for (i = 0; i < nnodes; ++i)
    if (inner[i]) { /* along the main diagonal */
      xyz[3 * i] += 1.2;
      xyz[3 * i + 1] += 1.2;
      xyz[3 * i + 2] += 1.2;
    }
  CHECK_OK(tetmesh_set_nodes(mesh, nnodes, xyz));
  CHECK_OK(tetmesh_get_sizes(mesh, &nnodes, &ntets));
  before = inverted(mesh);
  CHECK(before >= ntets / 20);
  printf("shell: %lld of %lld tets inverted (%.1f%%)\n", (long long)before, (long long)ntets,
         100.0 * (double)before / (double)ntets);
  memset(&report, 0, sizeof(report));
  report.struct_size = sizeof(report);
  {
    /* Untangling is the contract here; the quality cycles after it may hit their limit. */
    const tetmesh_status st = tetmesh_optimize(mesh, NULL, &report, NULL, NULL);
    CHECK(st == TETMESH_OK || st == TETMESH_STOPPED_EARLY);
  }
  CHECK(inverted(mesh) == 0);
  CHECK_OK(tetmesh_check(mesh, NULL));
  CHECK(report.final_max_wcn < 1e300);
  CHECK_OK(tetmesh_get_nodes(mesh, nnodes, after));
  CHECK_OK(tetmesh_get_boundary_sizes(mesh, &ntri));
  tris = (int32_t*)malloc(sizeof(int32_t) * 3 * (size_t)ntri);
  CHECK_OK(tetmesh_get_boundary(mesh, ntri, tris, NULL));
  for (i = 0; i < 3 * ntri; ++i)
    CHECK(memcmp(after + 3 * tris[i], xyz + 3 * tris[i], 3 * sizeof(double)) == 0);
  free(tris);
  free(after);
  free(xyz);
  free(inner);
  tetmesh_destroy(mesh);
}

/* A tet whose nodes may not move cannot be untangled: a distinct partial status, the mesh
 * kept (combinatorially valid, the inverted tet counted). */
static void test_untangle_impossible(void) {
  const double xyz[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double flipped[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, -1};
  const int32_t tet[4] = {0, 1, 2, 3};
  tetmesh_t* mesh = NULL;
  CHECK_OK(tetmesh_create(&mesh, 0, 4, xyz, 1, tet, NULL));
  CHECK_OK(tetmesh_set_nodes(mesh, 4, flipped));
  CHECK(tetmesh_optimize(mesh, NULL, NULL, NULL, NULL) == TETMESH_INVERTED_LEFT);
  CHECK(inverted(mesh) == 1);
  CHECK(strcmp(tetmesh_status_string(TETMESH_INVERTED_LEFT), "inverted tets left") == 0);
  tetmesh_destroy(mesh);
}

/* tetmesh_displace: a translation of the inner body the shell can take is applied in full,
 * boundary nodes exactly where asked; a path through the outer wall is refused, mesh unchanged. */
static void test_displace_shell(void) {
  double* xyz = NULL;
  int64_t nnodes = 0, i;
  unsigned char* inner = NULL;
  tetmesh_t* mesh = make_shell(&xyz, &nnodes, &inner);
  double* disp = (double*)calloc(3 * (size_t)nnodes, sizeof(double));
  double* after = (double*)malloc(sizeof(double) * 3 * (size_t)nnodes);
  double achieved = -1;
  for (i = 0; i < nnodes; ++i)
    if (inner[i]) disp[3 * i] = 2.5; /* the body's far side would end at x = 6.5 > 6 */
  CHECK_FAILS_WITH(tetmesh_displace(mesh, nnodes, disp, NULL, &achieved),
                   TETMESH_ERROR_INVALID_ARGUMENT, "would move through the boundary triangle");
  CHECK_OK(tetmesh_get_nodes(mesh, nnodes, after));
  CHECK(memcmp(after, xyz, sizeof(double) * 3 * (size_t)nnodes) == 0);
  CHECK_FAILS_WITH(tetmesh_displace(mesh, nnodes + 1, disp, NULL, &achieved),
                   TETMESH_ERROR_INVALID_ARGUMENT, "nnodes = ");
  for (i = 0; i < nnodes; ++i)
    if (inner[i]) disp[3 * i] = disp[3 * i + 1] = disp[3 * i + 2] = 1.2;
  disp[3 * 1 + 2] = NAN;
  CHECK_FAILS_WITH(tetmesh_displace(mesh, nnodes, disp, NULL, &achieved),
                   TETMESH_ERROR_INVALID_ARGUMENT, "disp: node 1 component 2");
  disp[3 * 1 + 2] = inner[1] ? 1.2 : 0.0;
  CHECK_OK(tetmesh_displace(mesh, nnodes, disp, NULL, &achieved));
  CHECK(achieved == 1.0);
  CHECK(inverted(mesh) == 0);
  CHECK_OK(tetmesh_check(mesh, NULL));
  CHECK_OK(tetmesh_get_nodes(mesh, nnodes, after));
  for (i = 0; i < nnodes; ++i)
    if (inner[i]) {
      int k;
      for (k = 0; k < 3; ++k) CHECK(after[3 * i + k] == xyz[3 * i + k] + 1.2);
    } else if (xyz[3 * i] == 0 || xyz[3 * i] == 6) {
      CHECK(after[3 * i] == xyz[3 * i]); /* the outer wall stays */
    }
  free(disp);
  free(after);
  free(xyz);
  free(inner);
  tetmesh_destroy(mesh);
}

int main(void) {
  grid_mesh g = {0, 0, NULL, NULL};
  tetmesh_t* mesh = NULL;
  CHECK(grid_mesh_make(&g, N, 0.3, 3) == 0);
  CHECK_OK(tetmesh_create(&mesh, 0, g.nnodes, g.xyz, g.ntets, g.tets, NULL));
  test_locator(&g, mesh);
  test_locator_outlives_mesh_and_keeps_base(&g);
  test_transfer(&g, mesh);
  test_set_nodes(&g);
  test_create_flags(&g);
  test_untangle_shell();
  test_untangle_impossible();
  test_displace_shell();
  tetmesh_destroy(mesh);
  grid_mesh_free(&g);
  return check_summary("c_api_locate_test");
}
