/* An ALE solver loop on the C API: a fixed inner body (a 2 x 2 x 2 cube in an 8 x 8 x 6 box,
 * built here from a grid) turns 90 degrees about the z axis in 10 steps of 9 degrees. Each step
 * hands the body's new position to tetmesh_displace; when only part of the step fits
 * (TETMESH_STOPPED_EARLY) or the max WCN climbs above a threshold, tetmesh_adapt remeshes and
 * the loop goes on from the new handle (the body's targets carried over by the node origins).
 * After every call the mesh is checked: tetmesh_check, no inverted tet, both boundary tags
 * present with their areas kept (no boundary triangle lost), the domain volume kept, and the
 * body's nodes fixed and, after a whole step, on the rigidly rotated cube.
 *
 * Exit 0 when every check passes, 1 (with the failed check on stderr) otherwise. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "grid_mesh.h"
#include "tetmesh.h"

enum { kOuterTag = 1, kBodyTag = 2, kSteps = 10 };
static const double kCenter[3] = {4, 4, 3};
static const double kBodyHalf = 1;
static const double kMaxWcn = 3.0; /* adapt when the max WCN climbs above this */
static const double kPi = 3.14159265358979323846;

/* The box [0,8]x[0,8]x[0,6] without the cube |x - kCenter|_inf < 1: regular Kuhn tets, the
 * body's nodes fixed, boundary triangles tagged kOuterTag (box) and kBodyTag (cube). */
static tetmesh_t* make_mesh(void) {
  grid_mesh g = {0, 0, NULL, NULL};
  int32_t *id, *tets, *fixed, *tris, *tags;
  unsigned char* body_node;
  double* xyz;
  int64_t t, v, n = 0, m = 0, nfixed = 0, ntri = 0, i;
  tetmesh_t* mesh = NULL;
  if (grid_mesh_make_box(&g, 8, 8, 6, 0.0, 1) != 0) return NULL;
  id = (int32_t*)malloc(sizeof(int32_t) * (size_t)g.nnodes);
  body_node = (unsigned char*)calloc((size_t)g.nnodes, 1);
  tets = (int32_t*)malloc(sizeof(int32_t) * 4 * (size_t)g.ntets);
  xyz = (double*)malloc(sizeof(double) * 3 * (size_t)g.nnodes);
  fixed = (int32_t*)malloc(sizeof(int32_t) * (size_t)g.nnodes);
  for (v = 0; v < g.nnodes; ++v) {
    int k, on = 1;
    id[v] = -1;
    for (k = 0; k < 3; ++k) on = on && fabs(g.xyz[3 * v + k] - kCenter[k]) <= kBodyHalf;
    body_node[v] = (unsigned char)on;
  }
  for (t = 0; t < g.ntets; ++t) {
    double c[3] = {0, 0, 0};
    int j, k, inside = 1;
    for (j = 0; j < 4; ++j)
      for (k = 0; k < 3; ++k) c[k] += 0.25 * g.xyz[3 * g.tets[4 * t + j] + k];
    for (k = 0; k < 3; ++k) inside = inside && fabs(c[k] - kCenter[k]) < kBodyHalf;
    if (inside) continue;
    for (j = 0; j < 4; ++j) {
      const int32_t w = g.tets[4 * t + j];
      if (id[w] < 0) {
        id[w] = (int32_t)n;
        memcpy(xyz + 3 * n, g.xyz + 3 * w, 3 * sizeof(double));
        if (body_node[w]) fixed[nfixed++] = (int32_t)n;
        ++n;
      }
      tets[4 * m + j] = id[w];
    }
    ++m;
  }
  CHECK_OK(tetmesh_create(&mesh, 0, n, xyz, m, tets, NULL));
  CHECK_OK(tetmesh_set_fixed_nodes(mesh, nfixed, fixed));
  /* Retag the hull: a triangle with all three nodes on the cube belongs to the body. */
  CHECK_OK(tetmesh_get_boundary_sizes(mesh, &ntri));
  tris = (int32_t*)malloc(sizeof(int32_t) * 3 * (size_t)ntri);
  tags = (int32_t*)malloc(sizeof(int32_t) * (size_t)ntri);
  CHECK_OK(tetmesh_get_boundary(mesh, ntri, tris, NULL));
  for (i = 0; i < ntri; ++i) {
    int j, k, all = 1;
    for (j = 0; j < 3; ++j) {
      int on = 1;
      for (k = 0; k < 3; ++k)
        on = on && fabs(xyz[3 * tris[3 * i + j] + k] - kCenter[k]) <= kBodyHalf;
      all = all && on;
    }
    tags[i] = all ? kBodyTag : kOuterTag;
  }
  CHECK_OK(tetmesh_set_boundary(mesh, ntri, tris, tags));
  free(tris);
  free(tags);
  free(id);
  free(body_node);
  free(tets);
  free(xyz);
  free(fixed);
  grid_mesh_free(&g);
  return mesh;
}

typedef struct mesh_arrays {
  int64_t nnodes, ntets, ntri, nfixed;
  double* xyz;
  int32_t *tets, *tris, *tags, *fixed;
} mesh_arrays;

static void arrays_free(mesh_arrays* a) {
  free(a->xyz);
  free(a->tets);
  free(a->tris);
  free(a->tags);
  free(a->fixed);
  memset(a, 0, sizeof *a);
}

static void arrays_get(const tetmesh_t* mesh, mesh_arrays* a) {
  arrays_free(a);
  CHECK_OK(tetmesh_get_sizes(mesh, &a->nnodes, &a->ntets));
  CHECK_OK(tetmesh_get_boundary_sizes(mesh, &a->ntri));
  CHECK_OK(tetmesh_get_fixed_node_count(mesh, &a->nfixed));
  a->xyz = (double*)malloc(sizeof(double) * 3 * (size_t)a->nnodes);
  a->tets = (int32_t*)malloc(sizeof(int32_t) * 4 * (size_t)a->ntets);
  a->tris = (int32_t*)malloc(sizeof(int32_t) * 3 * (size_t)a->ntri);
  a->tags = (int32_t*)malloc(sizeof(int32_t) * (size_t)a->ntri);
  a->fixed = (int32_t*)malloc(sizeof(int32_t) * (size_t)(a->nfixed + 1));
  CHECK_OK(tetmesh_get_nodes(mesh, a->nnodes, a->xyz));
  CHECK_OK(tetmesh_get_tets(mesh, a->ntets, a->tets, NULL));
  CHECK_OK(tetmesh_get_boundary(mesh, a->ntri, a->tris, a->tags));
  CHECK_OK(tetmesh_get_fixed_nodes(mesh, a->nfixed, a->fixed));
}

static double tri_area(const double* x, const int32_t* t) {
  const double* a = x + 3 * t[0];
  const double* b = x + 3 * t[1];
  const double* c = x + 3 * t[2];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                       u[0] * v[1] - u[1] * v[0]};
  return 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

/* Rotation by angle about the z axis through kCenter. */
static void rotate(double angle, const double* p, double* out) {
  const double c = cos(angle), s = sin(angle);
  const double x = p[0] - kCenter[0], y = p[1] - kCenter[1];
  out[0] = kCenter[0] + c * x - s * y;
  out[1] = kCenter[1] + s * x + c * y;
  out[2] = p[2];
}

static int g_step = 0;

/* The invariants after every call. rigid_angle >= 0: the body must be the cube turned by it. */
static void check_invariants(const tetmesh_t* mesh, const char* after, double rigid_angle,
                             int64_t nfixed0) {
  mesh_arrays a;
  tetmesh_quality_stats q;
  double area[3] = {0, 0, 0}, volume = 0;
  int64_t i, bad_tag = 0, off_body = 0;
  const int failures_before = g_failures;
  memset(&a, 0, sizeof a);
  CHECK_OK(tetmesh_check(mesh, NULL));
  memset(&q, 0, sizeof q);
  q.struct_size = sizeof q;
  CHECK_OK(tetmesh_quality(mesh, &q));
  CHECK(q.inverted == 0);
  arrays_get(mesh, &a);
  CHECK(a.nfixed == nfixed0);
  for (i = 0; i < a.ntets; ++i) {
    const double o = grid_mesh_orient(a.xyz, a.tets + 4 * i);
    CHECK(o > 0);
    volume += o / 6;
  }
  for (i = 0; i < a.ntri; ++i) {
    if (a.tags[i] != kOuterTag && a.tags[i] != kBodyTag) {
      ++bad_tag;
      continue;
    }
    area[a.tags[i]] += tri_area(a.xyz, a.tris + 3 * i);
  }
  CHECK(bad_tag == 0);
  CHECK(fabs(area[kOuterTag] - 2 * (64 + 48 + 48)) < 1e-9);
  CHECK(fabs(area[kBodyTag] - 24) < 1e-9);
  CHECK(fabs(volume - (8 * 8 * 6 - 8)) < 1e-9);
  if (rigid_angle >= 0)
    for (i = 0; i < a.ntri; ++i) {
      int j;
      if (a.tags[i] != kBodyTag) continue;
      for (j = 0; j < 3; ++j) {
        double p[3], d = 0;
        int k;
        rotate(-rigid_angle, a.xyz + 3 * a.tris[3 * i + j], p);
        for (k = 0; k < 3; ++k) d = fmax(d, fabs(p[k] - kCenter[k]));
        if (fabs(d - kBodyHalf) > 1e-9) ++off_body;
      }
    }
  CHECK(off_body == 0);
  if (g_failures != failures_before)
    fprintf(stderr, "ale_rotation: step %d: invariants broken after %s\n", g_step, after);
  arrays_free(&a);
}

static double max_wcn(const tetmesh_t* mesh) {
  tetmesh_quality_stats q;
  memset(&q, 0, sizeof q);
  q.struct_size = sizeof q;
  CHECK_OK(tetmesh_quality(mesh, &q));
  return q.wcn[6];
}

/* Adapts to a uniform size 1.2 (about the grid's spacing), keeping the body's targets. */
static tetmesh_t* remesh(tetmesh_t* mesh, double** target, int* adapts) {
  tetmesh_sizing_t* sizing = NULL;
  tetmesh_options_t* options = NULL;
  tetmesh_adapt_report report;
  tetmesh_t* out = NULL;
  tetmesh_status st;
  int64_t nnodes = 0, ntets = 0, i;
  int64_t* origin;
  double *xyz, *moved;
  CHECK_OK(tetmesh_options_create(&options));
  CHECK_OK(tetmesh_options_set_real(options, "hausd", 1e-3));
  CHECK_OK(tetmesh_options_set_int(options, "adapt_passes", 4));
  CHECK_OK(tetmesh_sizing_create_uniform(1.2, NULL, &sizing));
  memset(&report, 0, sizeof report);
  report.struct_size = sizeof report;
  st = tetmesh_adapt(mesh, sizing, options, &report, NULL, NULL, &out);
  CHECK(st == TETMESH_OK || st == TETMESH_STOPPED_EARLY);
  if (out == NULL) {
    fprintf(stderr, "ale_rotation: adapt failed: %s\n", tetmesh_last_error());
    exit(1);
  }
  CHECK(report.inverted_after == 0);
  ++*adapts;
  printf("  adapt: %lld -> %lld tets, max WCN %.3f -> %.3f\n", (long long)report.tets_before,
         (long long)report.tets_after, report.max_wcn_before, report.max_wcn_after);
  CHECK_OK(tetmesh_get_sizes(out, &nnodes, &ntets));
  origin = (int64_t*)malloc(sizeof(int64_t) * (size_t)nnodes);
  xyz = (double*)malloc(sizeof(double) * 3 * (size_t)nnodes);
  moved = (double*)malloc(sizeof(double) * 3 * (size_t)nnodes);
  CHECK_OK(tetmesh_get_node_origin(out, nnodes, origin));
  CHECK_OK(tetmesh_get_nodes(out, nnodes, xyz));
  for (i = 0; i < nnodes; ++i)
    memcpy(moved + 3 * i, origin[i] >= 0 ? *target + 3 * origin[i] : xyz + 3 * i,
           3 * sizeof(double));
  free(*target);
  *target = moved;
  free(origin);
  free(xyz);
  tetmesh_sizing_destroy(sizing);
  tetmesh_options_destroy(options);
  tetmesh_destroy(mesh);
  return out;
}

int main(void) {
  tetmesh_t* mesh = make_mesh();
  mesh_arrays a;
  int64_t nfixed0 = 0, i, ntets0 = 0;
  int adapts = 0, partial = 0;
  const double step_angle = 0.5 * kPi / kSteps;
  if (mesh == NULL) return 1;
  memset(&a, 0, sizeof a);
  arrays_get(mesh, &a);
  nfixed0 = a.nfixed;
  ntets0 = a.ntets;
  check_invariants(mesh, "construction", 0.0, nfixed0);
  printf("ale_rotation: %lld tets, %lld body nodes, max WCN %.3f\n", (long long)ntets0,
         (long long)nfixed0, max_wcn(mesh));
  for (g_step = 1; g_step <= kSteps; ++g_step) {
    /* The targets of this step: the body turned by one more step, the rest where it is. */
    double* target = (double*)malloc(sizeof(double) * 3 * (size_t)a.nnodes);
    unsigned char* is_fixed = (unsigned char*)calloc((size_t)a.nnodes, 1);
    double achieved = 0;
    int tries;
    memcpy(target, a.xyz, sizeof(double) * 3 * (size_t)a.nnodes);
    for (i = 0; i < a.nfixed; ++i) is_fixed[a.fixed[i]] = 1;
    for (i = 0; i < a.nnodes; ++i)
      if (is_fixed[i]) rotate(step_angle, a.xyz + 3 * i, target + 3 * i);
    free(is_fixed);
    for (tries = 0; tries < 6; ++tries) {
      double* disp = (double*)calloc(3 * (size_t)a.nnodes, sizeof(double));
      tetmesh_status st;
      for (i = 0; i < a.nfixed; ++i) {
        const int32_t v = a.fixed[i];
        int k;
        for (k = 0; k < 3; ++k) disp[3 * v + k] = target[3 * v + k] - a.xyz[3 * v + k];
      }
      st = tetmesh_displace(mesh, a.nnodes, disp, NULL, &achieved);
      free(disp);
      if (st != TETMESH_OK && st != TETMESH_STOPPED_EARLY) {
        fprintf(stderr, "ale_rotation: step %d: displace failed: %s\n", g_step,
                tetmesh_last_error());
        return 1;
      }
      check_invariants(mesh, "displace", st == TETMESH_OK ? g_step * step_angle : -1, nfixed0);
      printf("step %2d: displace achieved %.3f, max WCN %.3f\n", g_step, achieved, max_wcn(mesh));
      if (st == TETMESH_OK) break;
      ++partial;
      mesh = remesh(mesh, &target, &adapts);
      check_invariants(mesh, "adapt", -1, nfixed0);
      arrays_get(mesh, &a);
    }
    CHECK(achieved == 1.0);
    if (max_wcn(mesh) > kMaxWcn) {
      mesh = remesh(mesh, &target, &adapts);
      check_invariants(mesh, "adapt", g_step * step_angle, nfixed0);
    }
    free(target);
    arrays_get(mesh, &a);
    if (g_failures) break;
  }
  printf(
      "ale_rotation: turned 90 degrees in %d steps, %d partial steps, %d adaptations, %lld -> "
      "%lld tets, final max WCN %.3f\n",
      kSteps, partial, adapts, (long long)ntets0, (long long)a.ntets, max_wcn(mesh));
  arrays_free(&a);
  tetmesh_destroy(mesh);
  return check_summary("ale_rotation");
}
