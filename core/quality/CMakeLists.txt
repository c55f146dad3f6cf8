# sources of core/quality
target_sources(tetmesh_core PRIVATE quality.cpp quality_dual.cpp statistics.cpp surface_bound.cpp
               wide_cost.cpp)
# The four-lane kernel must do the scalar formula's operations, unfused (see wide_cost.hpp).
set_source_files_properties(wide_cost.cpp TARGET_DIRECTORY tetmesh_core
                            PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
if(TETMESH_BUILD_TESTS)
  target_sources(tetmesh_unit_tests PRIVATE quality_test.cpp statistics_test.cpp surface_bound_test.cpp
                 wide_cost_test.cpp)
endif()
