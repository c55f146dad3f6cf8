cmake_minimum_required(VERSION 3.20)
project(tetmesh VERSION 0.2.0 LANGUAGES C CXX)

option(TETMESH_WITH_TETGEN "Build the TetGen adapter (AGPL-3+, libtet1.5-dev)" ON)
option(TETMESH_WERROR "Treat warnings as errors" ON)
option(TETMESH_BUILD_TESTS "Build the tests" ON)
set(TETMESH_SANITIZERS "" CACHE STRING "Sanitizers to build with, e.g. address,undefined or thread")
option(TETMESH_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; use with TETMESH_SANITIZERS)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

add_compile_options(-Wall -Wextra -Wpedantic)
if(TETMESH_WERROR)
  add_compile_options(-Werror)
endif()
if(TETMESH_SANITIZERS)
  add_compile_options(-fsanitize=${TETMESH_SANITIZERS} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${TETMESH_SANITIZERS})
  # clang links UBSan's C++ runtime (the vptr and function checks) only into programs it links
  # as C++, so a C program using libtetmesh.so would miss those symbols; gcc keeps the checks.
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND TETMESH_SANITIZERS MATCHES "undefined")
    add_compile_options(-fno-sanitize=vptr,function)
  endif()
endif()

# Test inputs, defined here only and handed to every test by compile definition or argument.
# The small meshes and surfaces live in the tree (tests/data, see its README); the large ones
# only the benchmark needs stay outside, and the tests that use them skip when they are absent.
# libFuzzer's coverage instrumentation goes into all of the code, so that the fuzzers see into
# the engine and the C API; only the fuzz_* executables link libFuzzer itself.
if(TETMESH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TETMESH_FUZZ needs clang (e.g. CC=clang-14 CXX=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

set(TETMESH_TEST_DATA_DIR "${PROJECT_SOURCE_DIR}/tests/data")
set(TETMESH_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Optional large test inputs (V01, V05, ...); tests that need them skip without")

find_package(Threads REQUIRED)

# The engine: one static library of position-independent objects, linked into the shared
# C API library, the unit tests and the benchmarks. Each core/ folder adds its sources.
add_library(tetmesh_core STATIC)
target_include_directories(tetmesh_core PUBLIC ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(tetmesh_core PUBLIC Threads::Threads)
# Keep the engine's symbols hidden inside libtetmesh.so; only tetmesh_* is exported.
set_target_properties(tetmesh_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

if(TETMESH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_executable(tetmesh_unit_tests)
  target_link_libraries(tetmesh_unit_tests PRIVATE tetmesh_core GTest::gtest_main)
  target_compile_definitions(tetmesh_unit_tests PRIVATE
    TETMESH_TEST_DATA_DIR="${TETMESH_TEST_DATA_DIR}"
    TETMESH_SHARED_DATA_DIR="${TETMESH_SHARED_DATA_DIR}"
    TETMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  include(GoogleTest)
endif()

add_subdirectory(core)
add_subdirectory(capi)
add_subdirectory(tools)
add_subdirectory(fortran)
add_subdirectory(bindings)
if(TETMESH_BUILD_TESTS)
  gtest_discover_tests(tetmesh_unit_tests DISCOVERY_TIMEOUT 60)
  add_subdirectory(tests)
  add_subdirectory(examples)
endif()
if(TETMESH_BUILD_TESTS OR TETMESH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
add_subdirectory(bench)
