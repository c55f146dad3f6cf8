# sources of core/surface: validation and features of closed triangle surfaces, tag files.
target_sources(tetmesh_core PRIVATE surface_check.cpp surface_tags.cpp)
if(TETMESH_BUILD_TESTS)
  target_sources(tetmesh_unit_tests PRIVATE surface_check_test.cpp surface_tags_test.cpp)
endif()
