# Solver-loop examples of the C API, run by CTest (issue 8): small meshes built in the
# program, every invariant checked after every call, so they also run in the sanitizer build.
add_executable(ale_rotation ale_rotation.c)
target_link_libraries(ale_rotation PRIVATE tetmesh m)
# check.h and grid_mesh.h: the tests' CHECK macros and grid generator.
target_include_directories(ale_rotation PRIVATE ${PROJECT_SOURCE_DIR}/tests)
set_target_properties(ale_rotation PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
add_test(NAME example_ale_rotation COMMAND ale_rotation)
set_tests_properties(example_ale_rotation PROPERTIES TIMEOUT 600)
