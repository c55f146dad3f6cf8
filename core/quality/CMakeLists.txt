# sources of core/quality
target_sources(tetmesh_core PRIVATE quality.cpp quality_dual.cpp statistics.cpp surface_bound.cpp)
if(TETMESH_BUILD_TESTS)
  target_sources(tetmesh_unit_tests PRIVATE quality_test.cpp statistics_test.cpp surface_bound_test.cpp)
endif()
