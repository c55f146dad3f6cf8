# sources of core/generation

# The TetGen adapter (AGPL-3+, Debian libtet1.5-dev): optional, and the only user of TetGen.
if(TETMESH_WITH_TETGEN)
  find_library(TETGEN_LIBRARY NAMES tet REQUIRED)
  find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
  target_sources(tetmesh_core PRIVATE tetgen_adapter.cpp)
  target_include_directories(tetmesh_core PRIVATE ${TETGEN_INCLUDE_DIR})
  target_link_libraries(tetmesh_core PUBLIC ${TETGEN_LIBRARY})
  target_compile_definitions(tetmesh_core PUBLIC TETMESH_HAVE_TETGEN=1)
  if(TETMESH_BUILD_TESTS)
    target_sources(tetmesh_unit_tests PRIVATE tetgen_adapter_test.cpp)
  endif()
endif()

# The seed's octree pseudo-tiling: points for the initial mesh, sized by the sizing field.
target_sources(tetmesh_core PRIVATE octree.cpp pseudo_tiling.cpp)
if(TETMESH_BUILD_TESTS)
  target_sources(tetmesh_unit_tests PRIVATE octree_test.cpp pseudo_tiling_test.cpp)
endif()

# The seed's pipeline: boundary recovery, outside removal, simply partitioned tets, and
# generate_mesh (both meshers behind one call).
target_sources(tetmesh_core PRIVATE boundary_recovery.cpp recovery_flips.cpp orientation_memo.cpp cavity_retetrahedralization.cpp surface_splitting.cpp steiner_suppression.cpp domain_parts.cpp simply_partitioned.cpp
                                    apex_insertion.cpp interior_apex_points.cpp apex_moves.cpp generate.cpp)
if(TETMESH_BUILD_TESTS)
  target_sources(tetmesh_unit_tests PRIVATE boundary_recovery_test.cpp recovery_flips_test.cpp orientation_memo_test.cpp steiner_suppression_test.cpp
                                            apex_insertion_test.cpp interior_apex_points_test.cpp apex_moves_test.cpp generate_test.cpp)
endif()
