target_sources(tetmesh_core PRIVATE composite_moves.cpp ring_triangulation.cpp topology_pass.cpp
                                    multi_face_removal.cpp)
if(TETMESH_BUILD_TESTS)
  target_sources(tetmesh_unit_tests PRIVATE ring_triangulation_test.cpp topology_pass_test.cpp
                                      multi_face_removal_test.cpp)
endif()
