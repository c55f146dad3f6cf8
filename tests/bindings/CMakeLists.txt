# The bindings against the header: every TETMESH_API function bound in Fortran and Python with
# the same signature, one struct layout in C, Fortran and ctypes, one version everywhere.
# The header is the first tetmesh.h in the tetmesh target's include directories, wherever
# capi/ puts it (source tree or generated).
if(NOT TETMESH_PYTHON)
  message(STATUS "binding tests: skipped (no /usr/bin/python3 to run them)")
  return()
endif()
set(_header_dirs "$<JOIN:$<TARGET_PROPERTY:tetmesh,INTERFACE_INCLUDE_DIRECTORIES>,:>")

add_test(NAME binding_coverage
         COMMAND ${TETMESH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/binding_coverage_test.py
                 --include-dirs "${_header_dirs}"
                 --fortran ${PROJECT_SOURCE_DIR}/fortran/tetmesh_c.f90 ${PROJECT_SOURCE_DIR}/fortran/tetmesh.f90
                           ${PROJECT_SOURCE_DIR}/fortran/tetmesh_base.f90
                           ${PROJECT_SOURCE_DIR}/fortran/tetmesh_mesh_calls.f90
                           ${PROJECT_SOURCE_DIR}/fortran/tetmesh_sizing_calls.f90
                           ${PROJECT_SOURCE_DIR}/fortran/tetmesh_motion_calls.f90
                 --python ${PROJECT_SOURCE_DIR}/bindings/python/tetmesh/_lib.py)
# The parsers themselves: each kind of mismatch is reported.
add_test(NAME binding_abi_parse COMMAND ${TETMESH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/abi_parse_test.py)

# What C and Fortran see: offsets, sizes, versions.
add_executable(binding_probe_c c_probe.c)
target_link_libraries(binding_probe_c PRIVATE tetmesh)
set_target_properties(binding_probe_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
set(_probe_args --c-probe $<TARGET_FILE:binding_probe_c>)
# The Fortran probe is built in fortran/ (Fortran is enabled in that folder only).
if(TARGET binding_probe_fortran)
  list(APPEND _probe_args --fortran-probe $<TARGET_FILE:binding_probe_fortran>)
else()
  list(APPEND _probe_args --no-fortran "built without TETMESH_WITH_FORTRAN")
endif()
# bindings/ sets TETMESH_PYTHON_TEST_ENV when python can load the library here (numpy,
# pytest, and no TSan; with the ASan runtime preloaded under ASan).
if(NOT TETMESH_PYTHON_TEST_ENV)
  list(APPEND _probe_args --no-python "python cannot load the library in this configuration")
endif()

add_test(NAME binding_struct_layout
         COMMAND ${TETMESH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/struct_layout_test.py
                 --include-dirs "${_header_dirs}" ${_probe_args})
add_test(NAME binding_version_agreement
         COMMAND ${TETMESH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/version_agreement_test.py
                 --project-version ${PROJECT_VERSION} --include-dirs "${_header_dirs}" ${_probe_args})
if(TETMESH_PYTHON_TEST_ENV)
  set_tests_properties(binding_struct_layout binding_version_agreement PROPERTIES
                       ENVIRONMENT "${TETMESH_PYTHON_TEST_ENV}")
endif()
