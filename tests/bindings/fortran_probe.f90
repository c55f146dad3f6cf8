! What Fortran sees of the ABI, for tests/bindings: the bind(C) types of module tetmesh, field
! offsets as c_loc differences and sizes as c_sizeof, in c_probe.c's line format, and the
! module's version constants with the library's tetmesh_version():
!   layout <struct> <field> <offset> <size> / sizeof <struct> <size> /
!   version <TETMESH_VERSION_NUMBER> <tetmesh_version()> <TETMESH_VERSION_STRING>
program fortran_probe
  use, intrinsic :: iso_c_binding
  use tetmesh
  implicit none

  type(tetmesh_report), target :: r
  type(tetmesh_progress), target :: p
  type(tetmesh_quality_stats), target :: q
  type(tetmesh_generate_report), target :: g
  integer(c_intptr_t) :: base

  base = address(c_loc(r))
  call field("tetmesh_report", "struct_size", c_loc(r%struct_size), c_sizeof(r%struct_size))
  call field("tetmesh_report", "initial_max_cost", c_loc(r%initial_max_cost), c_sizeof(r%initial_max_cost))
  call field("tetmesh_report", "final_max_cost", c_loc(r%final_max_cost), c_sizeof(r%final_max_cost))
  call field("tetmesh_report", "initial_max_wcn", c_loc(r%initial_max_wcn), c_sizeof(r%initial_max_wcn))
  call field("tetmesh_report", "final_max_wcn", c_loc(r%final_max_wcn), c_sizeof(r%final_max_wcn))
  call field("tetmesh_report", "flips_2_3", c_loc(r%flips_2_3), c_sizeof(r%flips_2_3))
  call field("tetmesh_report", "flips_3_2", c_loc(r%flips_3_2), c_sizeof(r%flips_3_2))
  call field("tetmesh_report", "flips_4_4", c_loc(r%flips_4_4), c_sizeof(r%flips_4_4))
  call field("tetmesh_report", "edge_removals", c_loc(r%edge_removals), c_sizeof(r%edge_removals))
  call field("tetmesh_report", "boundary_flips", c_loc(r%boundary_flips), c_sizeof(r%boundary_flips))
  call field("tetmesh_report", "node_moves", c_loc(r%node_moves), c_sizeof(r%node_moves))
  call field("tetmesh_report", "cycles_run", c_loc(r%cycles_run), c_sizeof(r%cycles_run))
  call field("tetmesh_report", "stop_reason", c_loc(r%stop_reason), c_sizeof(r%stop_reason))
  call field("tetmesh_report", "seconds", c_loc(r%seconds), c_sizeof(r%seconds))
  call field("tetmesh_report", "initial_median_wcn", c_loc(r%initial_median_wcn), c_sizeof(r%initial_median_wcn))
  call field("tetmesh_report", "final_median_wcn", c_loc(r%final_median_wcn), c_sizeof(r%final_median_wcn))
  call field("tetmesh_report", "initial_p80_wcn", c_loc(r%initial_p80_wcn), c_sizeof(r%initial_p80_wcn))
  call field("tetmesh_report", "final_p80_wcn", c_loc(r%final_p80_wcn), c_sizeof(r%final_p80_wcn))
  call field("tetmesh_report", "initial_min_dihedral_deg", c_loc(r%initial_min_dihedral_deg), c_sizeof(r%initial_min_dihedral_deg))
  call field("tetmesh_report", "final_min_dihedral_deg", c_loc(r%final_min_dihedral_deg), c_sizeof(r%final_min_dihedral_deg))
  call field("tetmesh_report", "distribution_flips", c_loc(r%distribution_flips), c_sizeof(r%distribution_flips))
  call field("tetmesh_report", "distribution_moves", c_loc(r%distribution_moves), c_sizeof(r%distribution_moves))
  call field("tetmesh_report", "distribution_fallback", c_loc(r%distribution_fallback), c_sizeof(r%distribution_fallback))
  call field("tetmesh_report", "last_improvement", c_loc(r%last_improvement), c_sizeof(r%last_improvement))
  call field("tetmesh_report", "node_move_flips", c_loc(r%node_move_flips), c_sizeof(r%node_move_flips))
  call field("tetmesh_report", "multi_face_removals", c_loc(r%multi_face_removals), c_sizeof(r%multi_face_removals))
  call field("tetmesh_report", "lookahead_flip_flips", c_loc(r%lookahead_flip_flips), c_sizeof(r%lookahead_flip_flips))
  call field("tetmesh_report", "lookahead_smooth_flips", c_loc(r%lookahead_smooth_flips), c_sizeof(r%lookahead_smooth_flips))
  print '(a,1x,i0)', "sizeof tetmesh_report", c_sizeof(r)

  base = address(c_loc(p))
  call field("tetmesh_progress", "struct_size", c_loc(p%struct_size), c_sizeof(p%struct_size))
  call field("tetmesh_progress", "stage", c_loc(p%stage), c_sizeof(p%stage))
  call field("tetmesh_progress", "cycle", c_loc(p%cycle), c_sizeof(p%cycle))
  call field("tetmesh_progress", "cycles", c_loc(p%cycles), c_sizeof(p%cycles))
  call field("tetmesh_progress", "fraction", c_loc(p%fraction), c_sizeof(p%fraction))
  call field("tetmesh_progress", "max_cost", c_loc(p%max_cost), c_sizeof(p%max_cost))
  call field("tetmesh_progress", "flips", c_loc(p%flips), c_sizeof(p%flips))
  call field("tetmesh_progress", "node_moves", c_loc(p%node_moves), c_sizeof(p%node_moves))
  call field("tetmesh_progress", "seconds", c_loc(p%seconds), c_sizeof(p%seconds))
  print '(a,1x,i0)', "sizeof tetmesh_progress", c_sizeof(p)

  base = address(c_loc(q))
  call field("tetmesh_quality_stats", "struct_size", c_loc(q%struct_size), c_sizeof(q%struct_size))
  call field("tetmesh_quality_stats", "node_count", c_loc(q%node_count), c_sizeof(q%node_count))
  call field("tetmesh_quality_stats", "tet_count", c_loc(q%tet_count), c_sizeof(q%tet_count))
  call field("tetmesh_quality_stats", "wcn", c_loc(q%wcn), c_sizeof(q%wcn))
  call field("tetmesh_quality_stats", "aspect_ratio", c_loc(q%aspect_ratio), c_sizeof(q%aspect_ratio))
  call field("tetmesh_quality_stats", "min_dihedral_deg", c_loc(q%min_dihedral_deg), &
             c_sizeof(q%min_dihedral_deg))
  call field("tetmesh_quality_stats", "max_dihedral_deg", c_loc(q%max_dihedral_deg), &
             c_sizeof(q%max_dihedral_deg))
  call field("tetmesh_quality_stats", "max_cost", c_loc(q%max_cost), c_sizeof(q%max_cost))
  call field("tetmesh_quality_stats", "wcn_at_least_2", c_loc(q%wcn_at_least_2), &
             c_sizeof(q%wcn_at_least_2))
  call field("tetmesh_quality_stats", "inverted", c_loc(q%inverted), c_sizeof(q%inverted))
  call field("tetmesh_quality_stats", "reoriented", c_loc(q%reoriented), c_sizeof(q%reoriented))
  print '(a,1x,i0)', "sizeof tetmesh_quality_stats", c_sizeof(q)

  base = address(c_loc(g))
  call field("tetmesh_generate_report", "struct_size", c_loc(g%struct_size), &
             c_sizeof(g%struct_size))
  call field("tetmesh_generate_report", "surface_nodes", c_loc(g%surface_nodes), &
             c_sizeof(g%surface_nodes))
  call field("tetmesh_generate_report", "surface_triangles", c_loc(g%surface_triangles), &
             c_sizeof(g%surface_triangles))
  call field("tetmesh_generate_report", "recovered_by_flips", c_loc(g%recovered_by_flips), &
             c_sizeof(g%recovered_by_flips))
  call field("tetmesh_generate_report", "steiner_points", c_loc(g%steiner_points), &
             c_sizeof(g%steiner_points))
  call field("tetmesh_generate_report", "missing_after_insertion", &
             c_loc(g%missing_after_insertion), c_sizeof(g%missing_after_insertion))
  call field("tetmesh_generate_report", "recovered_with_steiner", &
             c_loc(g%recovered_with_steiner), c_sizeof(g%recovered_with_steiner))
  call field("tetmesh_generate_report", "interior_points", c_loc(g%interior_points), &
             c_sizeof(g%interior_points))
  call field("tetmesh_generate_report", "refinement_points", c_loc(g%refinement_points), &
             c_sizeof(g%refinement_points))
  call field("tetmesh_generate_report", "simply_partitioned_removed", c_loc(g%simply_partitioned_removed), &
             c_sizeof(g%simply_partitioned_removed))
  call field("tetmesh_generate_report", "nodes", c_loc(g%nodes), &
             c_sizeof(g%nodes))
  call field("tetmesh_generate_report", "tets", c_loc(g%tets), &
             c_sizeof(g%tets))
  call field("tetmesh_generate_report", "max_wcn", c_loc(g%max_wcn), &
             c_sizeof(g%max_wcn))
  call field("tetmesh_generate_report", "min_dihedral_deg", c_loc(g%min_dihedral_deg), &
             c_sizeof(g%min_dihedral_deg))
  call field("tetmesh_generate_report", "volume", c_loc(g%volume), &
             c_sizeof(g%volume))
  call field("tetmesh_generate_report", "optimize_initial_max_wcn", c_loc(g%optimize_initial_max_wcn), &
             c_sizeof(g%optimize_initial_max_wcn))
  call field("tetmesh_generate_report", "optimize_final_max_wcn", c_loc(g%optimize_final_max_wcn), &
             c_sizeof(g%optimize_final_max_wcn))
  call field("tetmesh_generate_report", "optimize_flips", c_loc(g%optimize_flips), &
             c_sizeof(g%optimize_flips))
  call field("tetmesh_generate_report", "optimize_node_moves", c_loc(g%optimize_node_moves), &
             c_sizeof(g%optimize_node_moves))
  call field("tetmesh_generate_report", "optimize_cycles_run", c_loc(g%optimize_cycles_run), &
             c_sizeof(g%optimize_cycles_run))
  call field("tetmesh_generate_report", "optimize_stop_reason", c_loc(g%optimize_stop_reason), &
             c_sizeof(g%optimize_stop_reason))
  call field("tetmesh_generate_report", "seconds_check", c_loc(g%seconds_check), &
             c_sizeof(g%seconds_check))
  call field("tetmesh_generate_report", "seconds_box", c_loc(g%seconds_box), &
             c_sizeof(g%seconds_box))
  call field("tetmesh_generate_report", "seconds_tiling", c_loc(g%seconds_tiling), &
             c_sizeof(g%seconds_tiling))
  call field("tetmesh_generate_report", "seconds_boundary_nodes", c_loc(g%seconds_boundary_nodes), &
             c_sizeof(g%seconds_boundary_nodes))
  call field("tetmesh_generate_report", "seconds_recovery", c_loc(g%seconds_recovery), &
             c_sizeof(g%seconds_recovery))
  call field("tetmesh_generate_report", "seconds_outside", c_loc(g%seconds_outside), &
             c_sizeof(g%seconds_outside))
  call field("tetmesh_generate_report", "seconds_refinement", c_loc(g%seconds_refinement), &
             c_sizeof(g%seconds_refinement))
  call field("tetmesh_generate_report", "seconds_simply_partitioned", c_loc(g%seconds_simply_partitioned), &
             c_sizeof(g%seconds_simply_partitioned))
  call field("tetmesh_generate_report", "seconds_optimize", c_loc(g%seconds_optimize), &
             c_sizeof(g%seconds_optimize))
  call field("tetmesh_generate_report", "seconds_tetgen", c_loc(g%seconds_tetgen), &
             c_sizeof(g%seconds_tetgen))
  call field("tetmesh_generate_report", "seconds", c_loc(g%seconds), &
             c_sizeof(g%seconds))
  call field("tetmesh_generate_report", "apex_points", c_loc(g%apex_points), &
             c_sizeof(g%apex_points))
  call field("tetmesh_generate_report", "seconds_apex_points", c_loc(g%seconds_apex_points), &
             c_sizeof(g%seconds_apex_points))
  call field("tetmesh_generate_report", "apex_moves", c_loc(g%apex_moves), &
             c_sizeof(g%apex_moves))
  call field("tetmesh_generate_report", "seconds_apex_moves", c_loc(g%seconds_apex_moves), &
             c_sizeof(g%seconds_apex_moves))
  print '(a,1x,i0)', "sizeof tetmesh_generate_report", c_sizeof(g)

  print '(a,2(1x,i0),1x,a)', "version", TETMESH_VERSION_NUMBER, tetmesh_version(), &
      TETMESH_VERSION_STRING

contains

  integer(c_intptr_t) function address(ptr)
    type(c_ptr), intent(in) :: ptr
    address = transfer(ptr, 0_c_intptr_t)
  end function address

  subroutine field(struct, name, ptr, bytes)
    character(len=*), intent(in) :: struct, name
    type(c_ptr), intent(in) :: ptr
    integer(c_size_t), intent(in) :: bytes
    print '(a,1x,a,1x,a,2(1x,i0))', "layout", struct, name, address(ptr) - base, bytes
  end subroutine field

end program fortran_probe
