target_sources(tetmesh_core PRIVATE tet_mesh.cpp mesh_walks.cpp mesh_cavity.cpp mesh_reorder.cpp
                                    mesh_check.cpp mesh_invariants.cpp mesh_snapshot.cpp
                                    mesh_undo_log.cpp)
if(TETMESH_BUILD_TESTS)
  # The test grid generator is the C tests' tests/grid_mesh.h.
  target_sources(tetmesh_unit_tests PRIVATE tet_mesh_test.cpp mesh_check_test.cpp mesh_builders.cpp
                                            mesh_snapshot_test.cpp mesh_undo_log_test.cpp)
  target_include_directories(tetmesh_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
endif()
