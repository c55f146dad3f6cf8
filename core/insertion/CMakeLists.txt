# sources of core/insertion: the 5-tet bounding box, point location by walking, Bowyer-Watson
# and Lawson-style (LSOI) point insertion.
target_sources(tetmesh_core PRIVATE bounding_box.cpp point_location.cpp insertion.cpp)
if(TETMESH_BUILD_TESTS)
  target_sources(tetmesh_unit_tests PRIVATE bounding_box_test.cpp point_location_test.cpp
                                            insertion_test.cpp)
endif()
