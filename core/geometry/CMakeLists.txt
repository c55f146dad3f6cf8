# sources of core/geometry: exact predicates. predicates.cpp is the only user of CGAL
# (Debian libcgal-dev, header-only); its exact fallback uses GMP. expansion.cpp is our own
# exact orient3d (no CGAL), tried before CGAL's.
find_path(CGAL_INCLUDE_DIR CGAL/Exact_predicates_inexact_constructions_kernel.h REQUIRED)
find_library(GMP_LIBRARY NAMES gmp REQUIRED)
find_library(MPFR_LIBRARY NAMES mpfr REQUIRED)
target_sources(tetmesh_core PRIVATE expansion.cpp predicates.cpp triangle_intersection.cpp)
# Error-free transformations need every a*b and a+b rounded on its own: no FMA contraction.
# The target is made in the top directory: without TARGET_DIRECTORY these properties were
# set in this directory's scope only, and silently not applied.
set_source_files_properties(expansion.cpp TARGET_DIRECTORY tetmesh_core
                            PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
set_source_files_properties(predicates.cpp TARGET_DIRECTORY tetmesh_core
                            PROPERTIES COMPILE_DEFINITIONS "CGAL_USE_GMP;CGAL_USE_MPFR")
# SYSTEM: CMake leaves out the compiler's own directories (/usr/include), which as a plain -I
# break libstdc++'s #include_next.
target_include_directories(tetmesh_core SYSTEM PRIVATE "${CGAL_INCLUDE_DIR}")
target_link_libraries(tetmesh_core PRIVATE ${MPFR_LIBRARY} ${GMP_LIBRARY})
if(TETMESH_BUILD_TESTS)
  target_sources(tetmesh_unit_tests PRIVATE expansion_test.cpp predicates_test.cpp
                                           triangle_intersection_test.cpp)
endif()
