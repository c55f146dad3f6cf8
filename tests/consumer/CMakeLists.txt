# A stand-alone project that uses an installed tetmesh the way a solver would:
#   cmake -S tests/consumer -B out -DCMAKE_PREFIX_PATH=<install prefix>
# Built by tests/install_consume_test.sh; SAN_FLAGS carries the sanitizer flags of a
# sanitizer build of tetmesh (its runtime must come first in the executable).
cmake_minimum_required(VERSION 3.20)
project(tetmesh_consumer LANGUAGES C)
set(SAN_FLAGS "" CACHE STRING "Sanitizer compile and link flags of the tetmesh build")

# The version the test asks for (install_consume_test.sh passes the installed MAJOR.MINOR).
set(TETMESH_REQUEST "0.2" CACHE STRING "Version asked of find_package(tetmesh)")
find_package(tetmesh ${TETMESH_REQUEST} REQUIRED)

add_executable(consumer main.c)
target_link_libraries(consumer PRIVATE tetmesh::tetmesh m)
set_target_properties(consumer PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(consumer PRIVATE -Wall -Wextra -Wpedantic -Werror)
if(SAN_FLAGS)
  separate_arguments(SAN_LIST UNIX_COMMAND "${SAN_FLAGS}")
  target_compile_options(consumer PRIVATE ${SAN_LIST})
  target_link_options(consumer PRIVATE ${SAN_LIST})
endif()
