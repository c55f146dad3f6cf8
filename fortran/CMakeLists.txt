# Fortran bindings: module tetmesh (fortran/tetmesh.f90) binds straight onto the C symbols of
# libtetmesh.so, so it needs no C helper and no generated files. On by default when a Fortran
# compiler is found; builds without one simply skip this folder.
include(CheckLanguage)
check_language(Fortran)
if(CMAKE_Fortran_COMPILER)
  set(TETMESH_FORTRAN_DEFAULT ON)
else()
  set(TETMESH_FORTRAN_DEFAULT OFF)
endif()
option(TETMESH_WITH_FORTRAN "Build the Fortran bindings (module tetmesh)" ${TETMESH_FORTRAN_DEFAULT})
if(NOT TETMESH_WITH_FORTRAN)
  return()
endif()
enable_language(Fortran)

# The global -Wall -Wextra -Wpedantic -Werror apply here too; -std=f2018 pins the dialect
# -Wpedantic checks against (error stop with a run-time message is Fortran 2018).
set(TETMESH_FORTRAN_OPTIONS -std=f2018)

set(TETMESH_FORTRAN_MODULE_DIR ${PROJECT_BINARY_DIR}/fortran/mod)
add_library(tetmesh_fortran STATIC tetmesh.f90)
target_compile_options(tetmesh_fortran PRIVATE ${TETMESH_FORTRAN_OPTIONS})
set_target_properties(tetmesh_fortran PROPERTIES Fortran_MODULE_DIRECTORY ${TETMESH_FORTRAN_MODULE_DIR})
target_include_directories(tetmesh_fortran PUBLIC ${TETMESH_FORTRAN_MODULE_DIR})
target_link_libraries(tetmesh_fortran PUBLIC tetmesh)

add_executable(legacy_solver_step examples/legacy_solver_step.f90)
# The example compares fixed-node coordinates with == on purpose (they must be bit-identical).
# -ffpe-summary=none: no "IEEE_DENORMAL is signalling" note at STOP for flags that the C++
# library's arithmetic legitimately raises.
target_compile_options(legacy_solver_step PRIVATE ${TETMESH_FORTRAN_OPTIONS} -Wno-compare-reals
                                                  -ffpe-summary=none)
# Its own solver_progress module stays out of the installed module folder.
set_target_properties(legacy_solver_step PROPERTIES
  Fortran_MODULE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/example_mod)
target_link_libraries(legacy_solver_step PRIVATE tetmesh_fortran)

if(TETMESH_BUILD_TESTS)
  add_test(NAME fortran_legacy_solver_step
           COMMAND legacy_solver_step ${TETMESH_DATA_DIR}/volumes/V06_cgal_sphere/sphere.mesh)
  # Without stat a failing call must stop with the library's message.
  add_test(NAME fortran_error_stop_message
           COMMAND legacy_solver_step ${CMAKE_CURRENT_BINARY_DIR}/no_such_file.mesh)
  set_tests_properties(fortran_error_stop_message PROPERTIES
    PASS_REGULAR_EXPRESSION "ERROR STOP tetmesh: tetmesh_read: cannot open")
endif()
