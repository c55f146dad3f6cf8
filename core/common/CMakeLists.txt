# core/common is header-only
if(TETMESH_BUILD_TESTS)
  target_sources(tetmesh_unit_tests PRIVATE thread_count_test.cpp)
endif()
