target_sources(tetmesh_core PRIVATE tet_mesh.cpp mesh_walks.cpp mesh_cavity.cpp mesh_reorder.cpp
                                    mesh_check.cpp mesh_builders.cpp mesh_invariants.cpp)
if(TETMESH_BUILD_TESTS)
  target_sources(tetmesh_unit_tests PRIVATE tet_mesh_test.cpp)
endif()
