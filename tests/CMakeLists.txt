# cross-module tests

# The C API from a C99 program (no C++ in this translation unit).
add_executable(c_api_test c_api_test.c)
target_link_libraries(c_api_test PRIVATE tetmesh m Threads::Threads)
set_target_properties(c_api_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
add_test(NAME c_api_test
         COMMAND c_api_test ${CMAKE_CURRENT_BINARY_DIR} ${TETMESH_DATA_DIR})

# The CLI on the shared volume meshes.
add_test(NAME cli_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:tetmesh_cli>
                 ${TETMESH_DATA_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_test_out)
set_tests_properties(cli_test PROPERTIES TIMEOUT 600)

# The engine on every shared volume mesh, checking the invariants after optimizing.
add_executable(shared_data_optimize_test shared_data_optimize_test.cpp)
target_link_libraries(shared_data_optimize_test PRIVATE tetmesh_core GTest::gtest_main)
target_compile_definitions(shared_data_optimize_test PRIVATE TETMESH_DATA_DIR="${TETMESH_DATA_DIR}")
gtest_discover_tests(shared_data_optimize_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
