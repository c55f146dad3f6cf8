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

# The module's TETMESH_VERSION_NUMBER (the default of tetmesh_version_compatible) must be the
# header's: checked here, at configure time.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/tetmesh.f90 TETMESH_FORTRAN_VERSION_LINE
     REGEX "parameter, public :: TETMESH_VERSION_NUMBER = [0-9]+")
string(REGEX REPLACE ".*= *([0-9]+).*" "\\1" TETMESH_FORTRAN_VERSION "${TETMESH_FORTRAN_VERSION_LINE}")
foreach(part MAJOR MINOR PATCH)
  file(STRINGS ${PROJECT_SOURCE_DIR}/capi/include/tetmesh.h TETMESH_HEADER_LINE
       REGEX "^#define TETMESH_VERSION_${part} [0-9]+")
  string(REGEX REPLACE ".* ([0-9]+).*" "\\1" TETMESH_HEADER_${part} "${TETMESH_HEADER_LINE}")
endforeach()
math(EXPR TETMESH_HEADER_VERSION
     "${TETMESH_HEADER_MAJOR} * 10000 + ${TETMESH_HEADER_MINOR} * 100 + ${TETMESH_HEADER_PATCH}")
if(NOT TETMESH_FORTRAN_VERSION STREQUAL TETMESH_HEADER_VERSION)
  message(FATAL_ERROR "fortran/tetmesh.f90: TETMESH_VERSION_NUMBER = '${TETMESH_FORTRAN_VERSION}', "
                      "but capi/include/tetmesh.h says ${TETMESH_HEADER_VERSION}")
endif()

set(TETMESH_FORTRAN_MODULE_DIR ${PROJECT_BINARY_DIR}/fortran/mod)
add_library(tetmesh_fortran STATIC tetmesh.f90)
target_compile_options(tetmesh_fortran PRIVATE ${TETMESH_FORTRAN_OPTIONS})
set_target_properties(tetmesh_fortran PROPERTIES Fortran_MODULE_DIRECTORY ${TETMESH_FORTRAN_MODULE_DIR})
target_include_directories(tetmesh_fortran PUBLIC ${TETMESH_FORTRAN_MODULE_DIR})
target_link_libraries(tetmesh_fortran PUBLIC tetmesh)

# Installed next to the C API: tetmesh.mod into the include directory (use -I<prefix>/include)
# and libtetmesh_fortran.a into the library directory (link it before -ltetmesh). The .mod is
# specific to the compiler (and its version) that built it.
include(GNUInstallDirs)
install(TARGETS tetmesh_fortran ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${TETMESH_FORTRAN_MODULE_DIR}/tetmesh.mod DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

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
           COMMAND legacy_solver_step ${TETMESH_TEST_DATA_DIR}/volumes/V06_cgal_sphere/sphere.mesh)
  # Without stat a failing call must stop with the library's message.
  add_test(NAME fortran_error_stop_message
           COMMAND legacy_solver_step ${CMAKE_CURRENT_BINARY_DIR}/no_such_file.mesh)
  set_tests_properties(fortran_error_stop_message PROPERTIES
    PASS_REGULAR_EXPRESSION "ERROR STOP tetmesh: tetmesh_read: cannot open")
endif()
