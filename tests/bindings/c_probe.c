/* What C sees of the ABI, for tests/bindings: one line per struct field,
 *   layout <struct> <field> <offset> <size>
 * a line per struct size,
 *   sizeof <struct> <size>
 * and the version the header promises and the library reports,
 *   version <TETMESH_VERSION_NUMBER> <tetmesh_version()> <MAJOR.MINOR.PATCH>
 * struct_layout_test.py checks the field list against the header's struct definitions, so a
 * field appended to tetmesh.h and forgotten here fails the test. */
#include <stddef.h>
#include <stdio.h>
#include <tetmesh.h>

#define FIELD(type, field) \
  printf("layout %s %s %zu %zu\n", #type, #field, offsetof(type, field), sizeof(((type*)0)->field))
#define SIZE(type) printf("sizeof %s %zu\n", #type, sizeof(type))

int main(void) {
  FIELD(tetmesh_report, struct_size);
  FIELD(tetmesh_report, initial_max_cost);
  FIELD(tetmesh_report, final_max_cost);
  FIELD(tetmesh_report, initial_max_wcn);
  FIELD(tetmesh_report, final_max_wcn);
  FIELD(tetmesh_report, flips_2_3);
  FIELD(tetmesh_report, flips_3_2);
  FIELD(tetmesh_report, flips_4_4);
  FIELD(tetmesh_report, edge_removals);
  FIELD(tetmesh_report, boundary_flips);
  FIELD(tetmesh_report, node_moves);
  FIELD(tetmesh_report, cycles_run);
  FIELD(tetmesh_report, stop_reason);
  FIELD(tetmesh_report, seconds);
  FIELD(tetmesh_report, initial_median_wcn);
  FIELD(tetmesh_report, final_median_wcn);
  FIELD(tetmesh_report, initial_p80_wcn);
  FIELD(tetmesh_report, final_p80_wcn);
  FIELD(tetmesh_report, initial_min_dihedral_deg);
  FIELD(tetmesh_report, final_min_dihedral_deg);
  FIELD(tetmesh_report, distribution_flips);
  FIELD(tetmesh_report, distribution_moves);
  FIELD(tetmesh_report, distribution_fallback);
  FIELD(tetmesh_report, last_improvement);
  FIELD(tetmesh_report, node_move_flips);
  FIELD(tetmesh_report, multi_face_removals);
  FIELD(tetmesh_report, lookahead_flip_flips);
  FIELD(tetmesh_report, lookahead_smooth_flips);
  SIZE(tetmesh_report);

  FIELD(tetmesh_progress, struct_size);
  FIELD(tetmesh_progress, stage);
  FIELD(tetmesh_progress, cycle);
  FIELD(tetmesh_progress, cycles);
  FIELD(tetmesh_progress, fraction);
  FIELD(tetmesh_progress, max_cost);
  FIELD(tetmesh_progress, flips);
  FIELD(tetmesh_progress, node_moves);
  FIELD(tetmesh_progress, seconds);
  SIZE(tetmesh_progress);

  FIELD(tetmesh_quality_stats, struct_size);
  FIELD(tetmesh_quality_stats, node_count);
  FIELD(tetmesh_quality_stats, tet_count);
  FIELD(tetmesh_quality_stats, wcn);
  FIELD(tetmesh_quality_stats, aspect_ratio);
  FIELD(tetmesh_quality_stats, min_dihedral_deg);
  FIELD(tetmesh_quality_stats, max_dihedral_deg);
  FIELD(tetmesh_quality_stats, max_cost);
  FIELD(tetmesh_quality_stats, wcn_at_least_2);
  FIELD(tetmesh_quality_stats, inverted);
  FIELD(tetmesh_quality_stats, reoriented);
  SIZE(tetmesh_quality_stats);

  FIELD(tetmesh_generate_report, struct_size);
  FIELD(tetmesh_generate_report, surface_nodes);
  FIELD(tetmesh_generate_report, surface_triangles);
  FIELD(tetmesh_generate_report, recovered_by_flips);
  FIELD(tetmesh_generate_report, steiner_points);
  FIELD(tetmesh_generate_report, missing_after_insertion);
  FIELD(tetmesh_generate_report, recovered_with_steiner);
  FIELD(tetmesh_generate_report, interior_points);
  FIELD(tetmesh_generate_report, refinement_points);
  FIELD(tetmesh_generate_report, simply_partitioned_removed);
  FIELD(tetmesh_generate_report, nodes);
  FIELD(tetmesh_generate_report, tets);
  FIELD(tetmesh_generate_report, max_wcn);
  FIELD(tetmesh_generate_report, min_dihedral_deg);
  FIELD(tetmesh_generate_report, volume);
  FIELD(tetmesh_generate_report, optimize_initial_max_wcn);
  FIELD(tetmesh_generate_report, optimize_final_max_wcn);
  FIELD(tetmesh_generate_report, optimize_flips);
  FIELD(tetmesh_generate_report, optimize_node_moves);
  FIELD(tetmesh_generate_report, optimize_cycles_run);
  FIELD(tetmesh_generate_report, optimize_stop_reason);
  FIELD(tetmesh_generate_report, seconds_check);
  FIELD(tetmesh_generate_report, seconds_box);
  FIELD(tetmesh_generate_report, seconds_tiling);
  FIELD(tetmesh_generate_report, seconds_boundary_nodes);
  FIELD(tetmesh_generate_report, seconds_recovery);
  FIELD(tetmesh_generate_report, seconds_outside);
  FIELD(tetmesh_generate_report, seconds_refinement);
  FIELD(tetmesh_generate_report, seconds_simply_partitioned);
  FIELD(tetmesh_generate_report, seconds_optimize);
  FIELD(tetmesh_generate_report, seconds_tetgen);
  FIELD(tetmesh_generate_report, seconds);
  FIELD(tetmesh_generate_report, apex_points);
  FIELD(tetmesh_generate_report, seconds_apex_points);
  FIELD(tetmesh_generate_report, apex_moves);
  FIELD(tetmesh_generate_report, seconds_apex_moves);
  SIZE(tetmesh_generate_report);

  printf("version %d %d %d.%d.%d\n", TETMESH_VERSION_NUMBER, tetmesh_version(),
         TETMESH_VERSION_MAJOR, TETMESH_VERSION_MINOR, TETMESH_VERSION_PATCH);
  return 0;
}
