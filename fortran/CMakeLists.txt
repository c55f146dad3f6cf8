# Fortran bindings: module tetmesh_c (tetmesh_c.f90) binds straight onto the C symbols of
# libtetmesh.so (no C helper), module tetmesh (tetmesh.f90) wraps it; the only generated file
# is tetmesh_version.inc (the version constants). On by default when a Fortran compiler is
# found; builds without one simply skip this folder.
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

# The module's version constants come from project(VERSION), like the header's macros: no
# number is typed by hand anywhere.
configure_file(tetmesh_version.inc.in ${CMAKE_CURRENT_BINARY_DIR}/tetmesh_version.inc @ONLY)

set(TETMESH_FORTRAN_MODULE_DIR ${PROJECT_BINARY_DIR}/fortran/mod)
set(TETMESH_FORTRAN_MODULES tetmesh_c tetmesh_base tetmesh_mesh_calls tetmesh_sizing_calls
                            tetmesh_motion_calls tetmesh)
list(TRANSFORM TETMESH_FORTRAN_MODULES APPEND .f90 OUTPUT_VARIABLE _fortran_sources)
add_library(tetmesh_fortran STATIC ${_fortran_sources})
target_compile_options(tetmesh_fortran PRIVATE ${TETMESH_FORTRAN_OPTIONS})
target_include_directories(tetmesh_fortran PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
set_target_properties(tetmesh_fortran PROPERTIES Fortran_MODULE_DIRECTORY ${TETMESH_FORTRAN_MODULE_DIR}
                                                 EXPORT_NAME fortran)
# ${CMAKE_INSTALL_INCLUDEDIR} holds the installed .mod files, next to tetmesh.h.
include(GNUInstallDirs)
target_include_directories(tetmesh_fortran PUBLIC $<BUILD_INTERFACE:${TETMESH_FORTRAN_MODULE_DIR}>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tetmesh_fortran PUBLIC tetmesh)
add_library(tetmesh::fortran ALIAS tetmesh_fortran)

# ---- install: libtetmesh_fortran.a, the .mod files of every module, the CMake target
# tetmesh::fortran (find_package(tetmesh COMPONENTS fortran)) and tetmesh-fortran.pc.
# The .mod files are specific to the compiler (and its version) that built them.
install(TARGETS tetmesh_fortran EXPORT tetmeshFortranTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
list(TRANSFORM TETMESH_FORTRAN_MODULES PREPEND ${TETMESH_FORTRAN_MODULE_DIR}/ OUTPUT_VARIABLE _fortran_mods)
list(TRANSFORM _fortran_mods APPEND .mod)
install(FILES ${_fortran_mods} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT tetmeshFortranTargets NAMESPACE tetmesh::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tetmesh)
include(${PROJECT_SOURCE_DIR}/cmake/TetmeshPkgConfig.cmake)
tetmesh_pkgconfig_dirs(TETMESH_FORTRAN_PC)
configure_file(${PROJECT_SOURCE_DIR}/cmake/tetmesh-fortran.pc.in
               ${PROJECT_BINARY_DIR}/tetmesh-fortran.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/tetmesh-fortran.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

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

# The solver-loop example of issue 8: 5 adaptation passes on a tanh layer across a sphere,
# sizes from the analytic Hessian, fields transferred, invariants checked after every pass.
add_executable(adapt_solver_loop examples/adapt_solver_loop.f90)
target_compile_options(adapt_solver_loop PRIVATE ${TETMESH_FORTRAN_OPTIONS} -ffpe-summary=none)
set_target_properties(adapt_solver_loop PROPERTIES
  Fortran_MODULE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/example_mod_adapt)
target_link_libraries(adapt_solver_loop PRIVATE tetmesh_fortran)
if(TETMESH_BUILD_TESTS)
  add_test(NAME fortran_adapt_solver_loop
           COMMAND adapt_solver_loop ${TETMESH_TEST_DATA_DIR}/volumes/V06_cgal_sphere/sphere.mesh)
  # About 10 s in Release; the ASan build took 7 min on a loaded 2-core machine.
  set_tests_properties(fortran_adapt_solver_loop PROPERTIES TIMEOUT 1500)
endif()

if(TETMESH_BUILD_TESTS)
  # A test program: its source plus the shared tests/test_support.f90 module, its own module
  # folder, linked to the installed-style target.
  function(tetmesh_fortran_test target source)
    add_executable(${target} ${source} tests/test_support.f90)
    target_compile_options(${target} PRIVATE ${TETMESH_FORTRAN_OPTIONS} -Wno-compare-reals
                                             -ffpe-summary=none)
    set_target_properties(${target} PROPERTIES
      Fortran_MODULE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${target}_mod)
    target_link_libraries(${target} PRIVATE tetmesh::fortran)
  endfunction()

  # Every wrapper legacy_solver_step leaves out, on a cube built in the test (no data file).
  tetmesh_fortran_test(fortran_wrappers_test tests/wrappers_test.f90)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/wrappers_test_work)
  add_test(NAME fortran_wrappers COMMAND fortran_wrappers_test
                                         ${CMAKE_CURRENT_BINARY_DIR}/wrappers_test_work)
  # The sizing wrappers on a cube surface built in the test.
  tetmesh_fortran_test(fortran_sizing_test tests/sizing_test.f90)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/sizing_test_work)
  add_test(NAME fortran_sizing COMMAND fortran_sizing_test
                                       ${CMAKE_CURRENT_BINARY_DIR}/sizing_test_work)
  # The adaptation wrappers on a grid built in the test.
  tetmesh_fortran_test(fortran_adapt_test tests/adapt_test.f90)
  add_test(NAME fortran_adapt COMMAND fortran_adapt_test)
  # The generation wrappers on a cube built in the test and a tests/data surface.
  tetmesh_fortran_test(fortran_generate_test tests/generate_test.f90)
  add_test(NAME fortran_generate COMMAND fortran_generate_test ${TETMESH_TEST_DATA_DIR})
  set_tests_properties(fortran_generate PROPERTIES TIMEOUT 600)
  # Point location, field transfer, set_nodes and tangled meshes on cubes built in the test.
  tetmesh_fortran_test(fortran_locate_test tests/locate_test.f90)
  add_test(NAME fortran_locate COMMAND fortran_locate_test)
  # The Fortran side of tests/bindings (struct layouts and version), run by its tests there.
  add_executable(binding_probe_fortran ${PROJECT_SOURCE_DIR}/tests/bindings/fortran_probe.f90)
  target_compile_options(binding_probe_fortran PRIVATE ${TETMESH_FORTRAN_OPTIONS})
  set_target_properties(binding_probe_fortran PROPERTIES
    Fortran_MODULE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/test_mod)
  target_link_libraries(binding_probe_fortran PRIVATE tetmesh::fortran)
endif()
