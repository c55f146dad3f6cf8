/* ABI 0.2 mesh validity from C99, on create and on read: the embedding (identical tets, folded
 * pairs), conformity (a face in three tets), orientation (all negative: reoriented with a log
 * line and a stats flag; mixed: refused with the count), what is written is read back at a
 * pinched node, and any finite scale works (coordinates near 1e150 and 1e-120).
 * usage: c_api_validity_test OUT_DIR */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "grid_mesh.h"
#include "tetmesh.h"

static const char* g_dir = ".";

/* The unit tet (0 1 2 3), apex 4 below its face (0 1 2), apex 5 above. */
static const double kXyz[18] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.2, 0.2, -1, 0.3, 0.3, 0.5};

static void test_identical_tets_refused_on_create(void) {
  const int32_t same[8] = {1, 2, 3, 4, 2, 1, 4, 3};
  tetmesh_t* h = NULL;
  /* Before 0.2: accepted, and tetmesh_check passed. */
  CHECK_FAILS_WITH(tetmesh_create(&h, 1, 6, kXyz, 2, same, NULL), TETMESH_ERROR_INVALID_MESH,
                   "1 pair of tets has the same four nodes: tets 1 and 2");
  CHECK(h == NULL);
}

static void test_folded_pair_refused_on_create(void) {
  const int32_t folded[8] = {0, 1, 2, 3, 0, 1, 2, 5};
  const int32_t fine[8] = {0, 1, 2, 3, 0, 2, 1, 4};
  tetmesh_t* h = NULL;
  CHECK_FAILS_WITH(
      tetmesh_create(&h, 0, 6, kXyz, 2, folded, NULL), TETMESH_ERROR_INVALID_MESH,
      "lies on the same side of its shared face (folded): tets 0 and 1 on face (0, 1, 2)");
  CHECK(h == NULL);
  CHECK_OK(tetmesh_create(&h, 0, 6, kXyz, 2, fine, NULL));
  CHECK_OK(tetmesh_check(h, NULL));
  tetmesh_destroy(h);
}

typedef struct notes {
  int info_lines, reoriented_lines;
} notes;

static void collect(int level, const char* message, void* user_data) {
  notes* n = (notes*)user_data;
  if (level == TETMESH_LOG_INFO) ++n->info_lines;
  if (strstr(message, "reoriented: all ") != NULL) ++n->reoriented_lines;
}

/* Stellar's convention: every tet negative. Reoriented, said in the stats and the log. */
static void test_all_negative_mesh_is_reoriented(void) {
  grid_mesh g;
  tetmesh_t *h = NULL, *copy = NULL;
  tetmesh_quality_stats q, old_q;
  notes n = {0, 0};
  double* vol;
  int64_t i;
  if (grid_mesh_make(&g, 3, 0.3, 99u) != 0) return;
  for (i = 0; i < g.ntets; ++i) {
    const int32_t t = g.tets[4 * i + 1];
    g.tets[4 * i + 1] = g.tets[4 * i + 2];
    g.tets[4 * i + 2] = t;
  }
  /* Before 0.2: "tet 0 has negative volume". */
  CHECK_OK(tetmesh_create(&h, 0, g.nnodes, g.xyz, g.ntets, g.tets, NULL));
  if (!h) return;
  memset(&q, 0, sizeof q);
  q.struct_size = sizeof q;
  CHECK_OK(tetmesh_quality(h, &q));
  CHECK(q.reoriented == 1 && q.inverted == 0 && q.tet_count == g.ntets);
  /* a caller compiled before the field existed still works, and gets no write past it */
  memset(&old_q, 0x7f, sizeof old_q);
  old_q.struct_size = offsetof(tetmesh_quality_stats, reoriented);
  CHECK_OK(tetmesh_quality(h, &old_q));
  CHECK(old_q.tet_count == g.ntets && old_q.reoriented == 0x7f7f7f7f7f7f7f7fLL);
  vol = malloc(sizeof(double) * (size_t)g.ntets);
  CHECK_OK(tetmesh_tet_measure(h, TETMESH_MEASURE_VOLUME, g.ntets, vol));
  for (i = 0; i < g.ntets; ++i) CHECK(vol[i] > 0);
  free(vol);
  CHECK_OK(tetmesh_clone(h, &copy));
  CHECK_OK(tetmesh_set_log_callback(h, collect, &n, TETMESH_LOG_INFO));
  CHECK(n.reoriented_lines == 1 && n.info_lines == 1);
  CHECK_OK(tetmesh_set_log_callback(h, collect, &n, TETMESH_LOG_DEBUG));
  CHECK(n.reoriented_lines == 1); /* once */
  memset(&n, 0, sizeof n);
  CHECK_OK(tetmesh_set_log_callback(copy, collect, &n, TETMESH_LOG_WARNING));
  CHECK(n.reoriented_lines == 0); /* an INFO note needs an INFO sink */
  CHECK_OK(tetmesh_set_log_callback(copy, collect, &n, TETMESH_LOG_INFO));
  CHECK(n.reoriented_lines == 1);
  CHECK_OK(tetmesh_check(h, NULL));
  tetmesh_destroy(copy);
  tetmesh_destroy(h);
  /* a positive mesh says 0 */
  for (i = 0; i < g.ntets; ++i) {
    const int32_t t = g.tets[4 * i + 1];
    g.tets[4 * i + 1] = g.tets[4 * i + 2];
    g.tets[4 * i + 2] = t;
  }
  CHECK_OK(tetmesh_create(&h, 0, g.nnodes, g.xyz, g.ntets, g.tets, NULL));
  CHECK_OK(tetmesh_quality(h, &q));
  CHECK(q.reoriented == 0);
  tetmesh_destroy(h);
  grid_mesh_free(&g);
}

/* Some tets negative, most positive: refused with the count and the first tets, in base 1. */
static void test_mixed_orientation_refused_with_count(void) {
  grid_mesh g;
  tetmesh_t* h = NULL;
  int64_t i;
  const int flipped[4] = {3, 7, 8, 20};
  char expect[96];
  if (grid_mesh_make(&g, 2, 0.0, 1u) != 0) return;
  for (i = 0; i < 4 * g.ntets; ++i) ++g.tets[i];
  for (i = 0; i < 4; ++i) {
    const int32_t t = g.tets[4 * flipped[i] + 2];
    g.tets[4 * flipped[i] + 2] = g.tets[4 * flipped[i] + 3];
    g.tets[4 * flipped[i] + 3] = t;
  }
  snprintf(expect, sizeof expect, "4 of %lld tets have negative volume", (long long)g.ntets);
  CHECK_FAILS_WITH(tetmesh_create(&h, 1, g.nnodes, g.xyz, g.ntets, g.tets, NULL),
                   TETMESH_ERROR_INVALID_MESH, expect);
  CHECK(strstr(tetmesh_last_error(), "(mixed orientation): tet 4 (nodes ") != NULL);
  CHECK(strstr(tetmesh_last_error(), "; tet 8 ") && strstr(tetmesh_last_error(), "; tet 9 "));
  CHECK(strstr(tetmesh_last_error(), "volume -0.166667") != NULL); /* %g, not "-0.166667" %f */
  CHECK(h == NULL);
  grid_mesh_free(&g);
}

static int write_text(const char* path, const char* text) {
  FILE* f = fopen(path, "w");
  if (!f) return -1;
  fputs(text, f);
  return fclose(f);
}

/* A face in three tets (the fuzzer's input that optimize turned into an invalid mesh with exit
 * status 0) is refused at read, naming the file. */
static void test_non_conforming_file_refused_at_read(void) {
  char path[1024];
  tetmesh_t* h = (tetmesh_t*)&g_checks;
  snprintf(path, sizeof path, "%s/c_api_validity_three_tets_on_a_face.mesh", g_dir);
  CHECK(write_text(path,
                   "MeshVersionFormatted 2\nDimension 3\nVertices\n6\n"
                   "0 0 0 0\n1 0 0 0\n0 1 0 0\n0.2 0.2 1 0\n0.2 0.2 -1 0\n0.3 0.3 2 0\n"
                   "Tetrahedra\n3\n1 2 3 4 0\n1 3 2 5 0\n1 2 3 6 0\nEnd\n") == 0);
  CHECK_FAILS_WITH(tetmesh_read(path, &h), TETMESH_ERROR_INVALID_MESH,
                   "1 face is shared by more than two tets (non-conforming mesh): face (0, 1, 2)");
  CHECK(strstr(tetmesh_last_error(), "c_api_validity_three_tets_on_a_face.mesh") != NULL);
  CHECK(h == NULL);
}

/* Two tets touching only at node 0: written with its 8 hull triangles, read back the same
 * (before: "triangle N is not a face of the mesh"). */
static void test_pinched_node_mesh_round_trips(void) {
  const double xyz[21] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, -1, 0, 0, 0, -1, 0, 0, 0, -1};
  const int32_t tets[8] = {0, 1, 2, 3, 0, 4, 6, 5};
  const char* ext[2] = {"mesh", "meshb"};
  tetmesh_t *h = NULL, *back = NULL;
  int32_t tris[24], tris_back[24], tags[8], tags_back[8];
  int64_t ntri = 0;
  char path[1024];
  int e, i;
  CHECK_OK(tetmesh_create(&h, 0, 7, xyz, 2, tets, NULL));
  if (!h) return;
  CHECK_OK(tetmesh_get_boundary_sizes(h, &ntri));
  CHECK(ntri == 8);
  CHECK_OK(tetmesh_get_boundary(h, 8, tris, NULL));
  for (i = 0; i < 8; ++i) tags[i] = 20 + i;
  CHECK_OK(tetmesh_set_boundary(h, 8, tris, tags));
  CHECK_OK(tetmesh_get_boundary(h, 8, tris, tags));
  for (e = 0; e < 2; ++e) {
    snprintf(path, sizeof path, "%s/c_api_validity_pinched.%s", g_dir, ext[e]);
    CHECK_OK(tetmesh_write(h, path));
    CHECK_OK(tetmesh_read(path, &back));
    if (!back) continue;
    CHECK_OK(tetmesh_get_boundary(back, 8, tris_back, tags_back));
    CHECK(memcmp(tris, tris_back, sizeof tris) == 0 && memcmp(tags, tags_back, sizeof tags) == 0);
    CHECK_OK(tetmesh_check(back, NULL));
    tetmesh_destroy(back);
    back = NULL;
  }
  tetmesh_destroy(h);
}

typedef struct run {
  tetmesh_status create, optimize;
  double cost_before, cost_after, wcn[7];
} run;

/* The jittered grid scaled by 2^e (exact), optimized. */
static run optimize_scaled(int e) {
  grid_mesh g;
  tetmesh_t* h = NULL;
  tetmesh_options_t* o = NULL;
  tetmesh_quality_stats q;
  run r;
  int64_t i;
  memset(&r, 0, sizeof r);
  r.create = TETMESH_ERROR_INTERNAL;
  if (grid_mesh_make(&g, 4, 0.45, 4242u) != 0) return r;
  for (i = 0; i < 3 * g.nnodes; ++i) g.xyz[i] = ldexp(g.xyz[i], e);
  r.create = tetmesh_create(&h, 0, g.nnodes, g.xyz, g.ntets, g.tets, NULL);
  grid_mesh_free(&g);
  if (r.create != TETMESH_OK) return r;
  CHECK_OK(tetmesh_cost(h, 0, NULL, &r.cost_before));
  CHECK_OK(tetmesh_options_create(&o));
  CHECK_OK(tetmesh_options_set_int(o, "cycles", 4));
  /* The max cost alone: on this grid of 27 free nodes the lexicographic objective cannot
   * bring the median back below the input's after the max stage, and hands the input back;
   * scale invariance is what this test is about. */
  CHECK_OK(tetmesh_options_set_int(o, "objective", 1));
  r.optimize = tetmesh_optimize(h, o, NULL, NULL, NULL);
  CHECK_OK(tetmesh_cost(h, 0, NULL, &r.cost_after));
  memset(&q, 0, sizeof q);
  q.struct_size = sizeof q;
  CHECK_OK(tetmesh_quality(h, &q));
  memcpy(r.wcn, q.wcn, sizeof r.wcn);
  CHECK_OK(tetmesh_check(h, NULL));
  tetmesh_options_destroy(o);
  tetmesh_destroy(h);
  return r;
}

/* WCN is scale-free: near 1e150 it was -nan ("max cost 0, converged"), near 1e-120 the mesh
 * was refused as "zero volume". Both now give the unit mesh's results, bit for bit. */
static void test_huge_and_tiny_coordinates_optimize_like_unit_size(void) {
  const run unit = optimize_scaled(0);
  const int exponents[2] = {500, -400}; /* 2^500 ~ 3.3e150, 2^-400 ~ 3.9e-121 */
  int k;
  CHECK(unit.create == TETMESH_OK && unit.optimize >= 0);
  CHECK(unit.cost_after < unit.cost_before);
  for (k = 0; k < 2; ++k) {
    const run r = optimize_scaled(exponents[k]);
    CHECK(r.create == TETMESH_OK);
    CHECK(r.optimize == unit.optimize);
    CHECK(isfinite(r.cost_before) && isfinite(r.cost_after));
    CHECK(r.cost_before == unit.cost_before);
    CHECK(r.cost_after == unit.cost_after);
    CHECK(memcmp(r.wcn, unit.wcn, sizeof r.wcn) == 0);
    printf("scale 2^%d: max cost %.17g -> %.17g (unit size: %.17g -> %.17g)\n", exponents[k],
           r.cost_before, r.cost_after, unit.cost_before, unit.cost_after);
  }
}

/* Every message names elements in the handle's index base (before 0.2 some said "(indices in
 * this message are 0-based)" instead). */
static void test_messages_use_handle_base(void) {
  const int32_t tets1[8] = {1, 2, 3, 4, 1, 3, 2, 5};
  const int32_t repeated1[8] = {1, 2, 3, 4, 1, 3, 3, 5};
  const int32_t not_a_face1[3] = {2, 3, 6}; /* nodes 2 3 6: no tet has them all */
  tetmesh_t* h = NULL;
  CHECK_FAILS_WITH(tetmesh_create(&h, 1, 6, kXyz, 2, repeated1, NULL), TETMESH_ERROR_INVALID_MESH,
                   "1 tet repeats a node: tet 2 repeats node 3");
  CHECK_OK(tetmesh_create(&h, 1, 6, kXyz, 2, tets1, NULL));
  if (!h) return;
  CHECK_FAILS_WITH(tetmesh_set_boundary(h, 1, not_a_face1, NULL), TETMESH_ERROR_INVALID_ARGUMENT,
                   "1 triangle is not a face of the mesh: triangle 1 (2, 3, 6)");
  CHECK(strstr(tetmesh_last_error(), "0-based") == NULL);
  tetmesh_destroy(h);
}

/* The max comes first: on this jittered grid the max-cost stage lowers the max WCN (2.28 ->
 * 1.39) while the median ends above the input's; the result is kept (fallback 2), valid, with
 * the nodes and tets it had. (Jitter 0.40 ends with the distribution no worse since the
 * optimizer's narrower working band: fallback 0, so the grid changed to keep this path.) */
static void test_lexicographic_keeps_a_lower_max_over_the_distribution(void) {
  grid_mesh g;
  tetmesh_t* h = NULL;
  tetmesh_options_t* o = NULL;
  tetmesh_report r;
  int64_t nn = 0, nt = 0;
  CHECK(grid_mesh_make(&g, 4, 0.42, 4242u) == 0);
  CHECK_OK(tetmesh_create(&h, 0, g.nnodes, g.xyz, g.ntets, g.tets, NULL));
  CHECK_OK(tetmesh_options_create(&o));
  CHECK_OK(tetmesh_options_set_int(o, "cycles", 4));
  /* The composite moves (and, since the smoother's distribution stage got longer, the old
   * jitter 0.45) find results with the distribution no worse (fallback 0): off, and a grid
   * that still takes the path this guards. */
  CHECK_OK(tetmesh_options_set_int(o, "multi_face_depth", 0));
  CHECK_OK(tetmesh_options_set_int(o, "lookahead", 0));
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  CHECK(tetmesh_optimize(h, o, &r, NULL, NULL) >= 0); /* TETMESH_STOPPED_EARLY counts too */
  CHECK(r.distribution_fallback == 2);
  CHECK(r.final_max_cost < r.initial_max_cost);
  CHECK(r.final_median_wcn > r.initial_median_wcn || r.final_p80_wcn > r.initial_p80_wcn ||
        r.final_min_dihedral_deg < r.initial_min_dihedral_deg);
  CHECK_OK(tetmesh_get_sizes(h, &nn, &nt));
  CHECK(nn == g.nnodes);
  CHECK_OK(tetmesh_check(h, NULL));
  tetmesh_options_destroy(o);
  tetmesh_destroy(h);
  grid_mesh_free(&g);
}

int main(int argc, char** argv) {
  if (argc > 1) g_dir = argv[1];
  test_identical_tets_refused_on_create();
  test_folded_pair_refused_on_create();
  test_all_negative_mesh_is_reoriented();
  test_mixed_orientation_refused_with_count();
  test_non_conforming_file_refused_at_read();
  test_pinched_node_mesh_round_trips();
  test_messages_use_handle_base();
  test_huge_and_tiny_coordinates_optimize_like_unit_size();
  test_lexicographic_keeps_a_lower_max_over_the_distribution();
  return check_summary("c_api_validity_test");
}
