target_sources(tetmesh_core PRIVATE options.cpp optimize.cpp lookahead.cpp)
if(TETMESH_BUILD_TESTS)
  target_sources(tetmesh_unit_tests PRIVATE optimize_test.cpp lookahead_test.cpp)
endif()
