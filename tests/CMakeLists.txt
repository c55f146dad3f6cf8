# cross-module tests

# The C API from a C99 program (no C++ in this translation unit).
add_executable(c_api_test c_api_test.c)
target_link_libraries(c_api_test PRIVATE tetmesh m Threads::Threads)
set_target_properties(c_api_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
add_test(NAME c_api_test
         COMMAND c_api_test ${CMAKE_CURRENT_BINARY_DIR} ${TETMESH_TEST_DATA_DIR})

# The CLI on the shared volume meshes.
add_test(NAME cli_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:tetmesh_cli>
                 ${TETMESH_TEST_DATA_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_test_out)
set_tests_properties(cli_test PROPERTIES TIMEOUT 600
                     ENVIRONMENT "TETMESH_PROJECT_VERSION=${PROJECT_VERSION}")

# `tetmesh generate` on small surfaces: outputs, tags, regions, progress and bad input.
add_test(NAME cli_generate_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_generate_test.sh $<TARGET_FILE:tetmesh_cli>
                 ${TETMESH_TEST_DATA_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_generate_test_out)
set_tests_properties(cli_generate_test PROPERTIES TIMEOUT 900)

# `tetmesh adapt --fields --vtu`: linear fields exact on the adapted nodes, bad field files.
add_test(NAME cli_adapt_fields_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_adapt_fields_test.sh $<TARGET_FILE:tetmesh_cli>
                 ${TETMESH_TEST_DATA_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_adapt_fields_test_out)
set_tests_properties(cli_adapt_fields_test PROPERTIES TIMEOUT 600)

# The engine on every volume mesh of the test data (V01 and V05 only when the optional large
# inputs are there), checking the invariants after optimizing.
add_executable(shared_data_optimize_test shared_data_optimize_test.cpp)
target_link_libraries(shared_data_optimize_test PRIVATE tetmesh_core GTest::gtest_main)
target_compile_definitions(shared_data_optimize_test PRIVATE
    TETMESH_TEST_DATA_DIR="${TETMESH_TEST_DATA_DIR}" TETMESH_SHARED_DATA_DIR="${TETMESH_SHARED_DATA_DIR}")
gtest_discover_tests(shared_data_optimize_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

# ---- packaging and ABI ----

# Install into a fresh prefix and build an outside project against it, by find_package and
# by pkg-config, with the same C compiler (and the sanitizer flags of a sanitizer build,
# whose runtime must be linked into the executable).
set(TETMESH_CONSUMER_SAN_FLAGS "")
if(TETMESH_SANITIZERS)
  set(TETMESH_CONSUMER_SAN_FLAGS "-fsanitize=${TETMESH_SANITIZERS} -fno-omit-frame-pointer")
endif()
# The Fortran consumers when the module is built, the Python one when python can load the
# library here (bindings/ sets TETMESH_PYTHON_TEST_ENV; only its preload goes to python).
set(TETMESH_CONSUMER_OPTIONS --version ${PROJECT_VERSION} --soversion $<TARGET_PROPERTY:tetmesh,SOVERSION>)
if(TARGET tetmesh_fortran)
  list(APPEND TETMESH_CONSUMER_OPTIONS --fortran ${CMAKE_Fortran_COMPILER})
endif()
if(TETMESH_PYTHON_TEST_ENV)
  set(_consumer_py_env ${TETMESH_PYTHON_TEST_ENV})
  list(FILTER _consumer_py_env INCLUDE REGEX "^(LD_PRELOAD|ASAN_OPTIONS)=")
  string(REPLACE ";" " " _consumer_py_env "${_consumer_py_env}")
  list(APPEND TETMESH_CONSUMER_OPTIONS --python ${TETMESH_PYTHON})
  if(_consumer_py_env)  # an empty argument would be dropped by add_test
    list(APPEND TETMESH_CONSUMER_OPTIONS --python-env "${_consumer_py_env}")
  endif()
endif()
add_test(NAME install_consume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consume_test.sh ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/install_consume ${CMAKE_C_COMPILER}
                 "${TETMESH_CONSUMER_SAN_FLAGS}" ${TETMESH_CONSUMER_OPTIONS})
set_tests_properties(install_consume PROPERTIES TIMEOUT 300)

# The ABI by dlopen/dlsym of a private copy of the library, compared bit for bit with the
# same calls through the linked library.
add_executable(dlopen_test dlopen_test.c)
target_link_libraries(dlopen_test PRIVATE tetmesh ${CMAKE_DL_LIBS})
set_target_properties(dlopen_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
add_test(NAME dlopen_test COMMAND dlopen_test $<TARGET_FILE:tetmesh>)
set_tests_properties(dlopen_test PROPERTIES TIMEOUT 300)

# Only tetmesh_* exported; the header compiles alone as C99 and C++17.
add_test(NAME exported_symbols
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/exported_symbols_test.sh $<TARGET_FILE:tetmesh>
                 ${TETMESH_GENERATED_INCLUDE_DIR} ${CMAKE_C_COMPILER} ${CMAKE_CXX_COMPILER})
set_tests_properties(exported_symbols PROPERTIES TIMEOUT 120)

# Different handles on different threads at once: bit-identical to sequential runs, errors
# per thread. Run it in a -DTETMESH_SANITIZERS=thread build to check for races.
add_executable(concurrency_test concurrency_test.cpp)
target_link_libraries(concurrency_test PRIVATE tetmesh Threads::Threads)
add_test(NAME concurrency_determinism COMMAND concurrency_test)
set_tests_properties(concurrency_determinism PROPERTIES TIMEOUT 600)

# The README's "Use from C" example.
add_executable(readme_example readme_example.c)
target_link_libraries(readme_example PRIVATE tetmesh)
add_test(NAME readme_example COMMAND readme_example)

# tetmesh_set_log_callback (levels, NULL, default silent, bad arguments) and
# tetmesh_version_compatible / TETMESH_VERSION_IS_COMPATIBLE, from C99.
add_executable(log_version_test log_version_test.c)
target_link_libraries(log_version_test PRIVATE tetmesh)
set_target_properties(log_version_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
add_test(NAME log_version_test COMMAND log_version_test)

# ABI 0.2 from C99: capacities of the array getters, range-checked enums and status strings.
add_executable(c_api_buffers_test c_api_buffers_test.c)
target_link_libraries(c_api_buffers_test PRIVATE tetmesh)
set_target_properties(c_api_buffers_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
add_test(NAME c_api_buffers_test COMMAND c_api_buffers_test)

# ABI 0.2 from C99: validity on create and read (embedding, conformity, orientation), the
# pinched-node round trip, huge and tiny coordinates.
add_executable(c_api_validity_test c_api_validity_test.c)
target_link_libraries(c_api_validity_test PRIVATE tetmesh m)
set_target_properties(c_api_validity_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
add_test(NAME c_api_validity_test COMMAND c_api_validity_test ${CMAKE_CURRENT_BINARY_DIR})

# Calls on a pointer that is not a live handle are refused, not followed (run under ASan).
add_executable(handle_validation_test handle_validation_test.c)
target_link_libraries(handle_validation_test PRIVATE tetmesh)
set_target_properties(handle_validation_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
add_test(NAME handle_validation_test COMMAND handle_validation_test)

# Binding coverage, struct layouts and versions of C, Fortran and Python (tests/bindings).
add_subdirectory(bindings)

# tests/grid_mesh.h for the Python tests (loaded with ctypes through TETMESH_TEST_GRID_LIBRARY):
# one grid generator for the C, C++ and Python tests.
add_library(tetmesh_test_grid SHARED grid_mesh_export.c)
set_target_properties(tetmesh_test_grid PROPERTIES C_VISIBILITY_PRESET hidden)

# The sizing handles (tetmesh_sizing_*) from C99, one handle evaluated from 4 threads.
add_executable(c_api_sizing_test c_api_sizing_test.c)
target_link_libraries(c_api_sizing_test PRIVATE tetmesh m Threads::Threads)
set_target_properties(c_api_sizing_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                   C_EXTENSIONS OFF)
add_test(NAME c_api_sizing_test
         COMMAND c_api_sizing_test ${CMAKE_CURRENT_BINARY_DIR} ${TETMESH_TEST_DATA_DIR})

# The adaptation entry points (tetmesh_adapt, origins, conformity, nodal and callback sizing).
add_executable(c_api_adapt_test c_api_adapt_test.c)
target_link_libraries(c_api_adapt_test PRIVATE tetmesh m)
target_include_directories(c_api_adapt_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(c_api_adapt_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                  C_EXTENSIONS OFF)
add_test(NAME c_api_adapt_test COMMAND c_api_adapt_test)

# Bad input to the solver-loop entry points: sizes <= 0 or NaN, a sizing that does not cover
# the mesh, field arrays of the wrong length, a fixed node displaced through the boundary.
add_executable(c_api_bad_input_test c_api_bad_input_test.c)
target_link_libraries(c_api_bad_input_test PRIVATE tetmesh m)
target_include_directories(c_api_bad_input_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(c_api_bad_input_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                      C_EXTENSIONS OFF)
add_test(NAME c_api_bad_input_test COMMAND c_api_bad_input_test)

# Mesh generation (tetmesh_generate, tetmesh_generate_file, holes/regions, the WCN bound) from
# C99: both meshers on a cube and on a tests/data surface.
add_executable(c_api_generate_test c_api_generate_test.c)
target_link_libraries(c_api_generate_test PRIVATE tetmesh m)
set_target_properties(c_api_generate_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                     C_EXTENSIONS OFF)
add_test(NAME c_api_generate_test
         COMMAND c_api_generate_test ${CMAKE_CURRENT_BINARY_DIR} ${TETMESH_TEST_DATA_DIR})
set_tests_properties(c_api_generate_test PROPERTIES TIMEOUT 600)

# Point location, field transfer, set_nodes and tangled meshes (tetmesh_locate*, _transfer_*,
# _set_nodes, _create_flags) from C99, one locator used from 4 threads.
add_executable(c_api_locate_test c_api_locate_test.c)
target_link_libraries(c_api_locate_test PRIVATE tetmesh m Threads::Threads)
set_target_properties(c_api_locate_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                   C_EXTENSIONS OFF)
add_test(NAME c_api_locate_test COMMAND c_api_locate_test)
