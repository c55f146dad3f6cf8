# A stand-alone Fortran project that uses an installed tetmesh the way a solver would:
#   cmake -S tests/consumer_fortran -B out -DCMAKE_PREFIX_PATH=<install prefix>
# Built by tests/install_consume_test.sh; SAN_FLAGS carries the sanitizer flags of a
# sanitizer build of tetmesh (its runtime must come first in the executable), TETMESH_REQUEST
# the version to ask for (SameMinorVersion: 0.2 accepts 0.2.x only).
cmake_minimum_required(VERSION 3.20)
project(tetmesh_fortran_consumer LANGUAGES Fortran)
set(SAN_FLAGS "" CACHE STRING "Sanitizer compile and link flags of the tetmesh build")
set(TETMESH_REQUEST "" CACHE STRING "Version asked of find_package(tetmesh)")

find_package(tetmesh ${TETMESH_REQUEST} REQUIRED COMPONENTS fortran)

add_executable(consumer_fortran main.f90)
target_link_libraries(consumer_fortran PRIVATE tetmesh::fortran)
# The arrays back must be bit-identical: == on reals is the point.
target_compile_options(consumer_fortran PRIVATE -std=f2018 -Wall -Wextra -Werror -Wno-compare-reals
                                                -ffpe-summary=none)
if(SAN_FLAGS)
  separate_arguments(SAN_LIST UNIX_COMMAND "${SAN_FLAGS}")
  target_compile_options(consumer_fortran PRIVATE ${SAN_LIST})
  target_link_options(consumer_fortran PRIVATE ${SAN_LIST})
endif()
