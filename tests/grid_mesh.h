/* Jittered structured grid, the one generator of the C tests (c_api_test.c, dlopen_test.c, ...),
 * the C++ tests (concurrency_test.cpp, and the engine's unit tests through
 * structured_box_mesh in core/mesh/mesh_builders.cpp): nx x ny x nz unit cubes, 6 Kuhn tets each
 * (conforming across cubes, all around the main diagonal), positively oriented (det(v1-v0, v2-v0,
 * v3-v0) > 0, decided on the lattice and checked again after the jitter), interior nodes jittered
 * by a seeded LCG so that every platform and every thread builds the same bits. Index base 0. Plain
 * C99 that also compiles as C++. */
#ifndef TETMESH_TESTS_GRID_MESH_H_
#define TETMESH_TESTS_GRID_MESH_H_

#include <stdint.h>
#include <stdlib.h>

typedef struct grid_mesh {
  int64_t nnodes, ntets;
  double* xyz;   /* 3 * nnodes */
  int32_t* tets; /* 4 * ntets */
} grid_mesh;

static inline double grid_mesh_orient(const double* xyz, const int32_t* t) {
  const double* a = xyz + 3 * t[0];
  const double* b = xyz + 3 * t[1];
  const double* c = xyz + 3 * t[2];
  const double* d = xyz + 3 * t[3];
  double u[3], v[3], w[3];
  int k;
  for (k = 0; k < 3; ++k) {
    u[k] = b[k] - a[k];
    v[k] = c[k] - a[k];
    w[k] = d[k] - a[k];
  }
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
         u[2] * (v[0] * w[1] - v[1] * w[0]);
}

static inline void grid_mesh_free(grid_mesh* g) {
  free(g->xyz);
  free(g->tets);
  g->xyz = NULL;
  g->tets = NULL;
  g->nnodes = g->ntets = 0;
}

/* nx x ny x nz unit cubes. Returns 0 on success, -1 if out of memory or if the jitter
 * inverted a tet (keep jitter below ~0.5: each coordinate moves by at most jitter/2). */
static inline int grid_mesh_make_box(grid_mesh* g, int nx, int ny, int nz, double jitter,
                                     uint32_t seed) {
  static const int axes[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  const int mx = nx + 1, my = ny + 1, mz = nz + 1;
  uint32_t state = seed;
  int64_t p;
  int i, j, k, s;
  g->nnodes = (int64_t)mx * my * mz;
  g->ntets = 6 * (int64_t)nx * ny * nz;
  g->xyz = (double*)malloc(sizeof(double) * 3 * (size_t)g->nnodes);
  g->tets = (int32_t*)malloc(sizeof(int32_t) * 4 * (size_t)g->ntets);
  if (!g->xyz || !g->tets) {
    grid_mesh_free(g);
    return -1;
  }
  for (k = 0; k < mz; ++k)
    for (j = 0; j < my; ++j)
      for (i = 0; i < mx; ++i) {
        double* x = g->xyz + 3 * ((k * my + j) * mx + i);
        x[0] = i;
        x[1] = j;
        x[2] = k;
      }
  p = 0;
  for (k = 0; k < nz; ++k)
    for (j = 0; j < ny; ++j)
      for (i = 0; i < nx; ++i)
        for (s = 0; s < 6; ++s) {
          int c[3], q;
          int32_t* t = g->tets + 4 * p++;
          c[0] = i;
          c[1] = j;
          c[2] = k;
          t[0] = (c[2] * my + c[1]) * mx + c[0];
          for (q = 0; q < 3; ++q) {
            ++c[axes[s][q]];
            t[q + 1] = (c[2] * my + c[1]) * mx + c[0];
          }
          if (grid_mesh_orient(g->xyz, t) < 0) {
            int32_t tmp = t[2];
            t[2] = t[3];
            t[3] = tmp;
          }
        }
  for (k = 1; k < nz; ++k)
    for (j = 1; j < ny; ++j)
      for (i = 1; i < nx; ++i)
        for (s = 0; s < 3; ++s) {
          state = state * 1664525u + 1013904223u;
          g->xyz[3 * ((k * my + j) * mx + i) + s] +=
              jitter * ((double)(state >> 8) / 16777216.0 - 0.5);
        }
  for (p = 0; p < g->ntets; ++p)
    if (!(grid_mesh_orient(g->xyz, g->tets + 4 * p) > 0)) {
      grid_mesh_free(g);
      return -1;
    }
  return 0;
}

/* n^3 unit cubes (see grid_mesh_make_box). */
static inline int grid_mesh_make(grid_mesh* g, int n, double jitter, uint32_t seed) {
  return grid_mesh_make_box(g, n, n, n, jitter, seed);
}

#endif /* TETMESH_TESTS_GRID_MESH_H_ */
