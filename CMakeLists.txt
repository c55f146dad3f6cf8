cmake_minimum_required(VERSION 3.20)
project(tetmesh VERSION 0.2.0 LANGUAGES C CXX)

option(TETMESH_WITH_TETGEN "Build the TetGen adapter (AGPL-3+, libtet1.5-dev)" ON)
option(TETMESH_WERROR "Treat warnings as errors" ON)
option(TETMESH_BUILD_TESTS "Build the tests" ON)
set(TETMESH_SANITIZERS "" CACHE STRING "Sanitizers to build with, e.g. address,undefined or thread")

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
endif()

set(TETMESH_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Shared test data")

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
  target_compile_definitions(tetmesh_unit_tests PRIVATE TETMESH_DATA_DIR="${TETMESH_DATA_DIR}"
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
endif()
add_subdirectory(bench)
