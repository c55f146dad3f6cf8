# sources of core/io (source properties are set for the directory of the targets, the root)
target_sources(tetmesh_core PRIVATE mesh_io.cpp medit_ascii.cpp medit_binary.cpp tetgen_files.cpp
                                    vtu.cpp vtu_read.cpp surface.cpp gmsh_read.cpp gmsh_write.cpp
                                    su2.cpp ugrid.cpp medit_sol.cpp cgns_adapter.cpp)

# CGNS through libcgns (Debian libcgns-dev), behind core/io/cgns_adapter.cpp only.
find_library(TETMESH_CGNS_LIBRARY NAMES cgns)
find_path(TETMESH_CGNS_INCLUDE_DIR cgnslib.h)
if(TETMESH_CGNS_LIBRARY AND TETMESH_CGNS_INCLUDE_DIR)
  set(TETMESH_CGNS_FOUND ON)
else()
  set(TETMESH_CGNS_FOUND OFF)
endif()
option(TETMESH_WITH_CGNS "Read and write .cgns through libcgns" ${TETMESH_CGNS_FOUND})
if(TETMESH_WITH_CGNS)
  if(NOT TETMESH_CGNS_FOUND)
    message(FATAL_ERROR "TETMESH_WITH_CGNS=ON but libcgns was not found (Debian: libcgns-dev)")
  endif()
  set_source_files_properties(cgns_adapter.cpp TARGET_DIRECTORY tetmesh_core PROPERTIES
                              COMPILE_DEFINITIONS TETMESH_HAVE_CGNS=1)
  # -I/usr/include would break the compiler's own include order.
  if(NOT TETMESH_CGNS_INCLUDE_DIR STREQUAL "/usr/include")
    target_include_directories(tetmesh_core PRIVATE ${TETMESH_CGNS_INCLUDE_DIR})
    if(TETMESH_BUILD_TESTS)
      target_include_directories(tetmesh_unit_tests PRIVATE ${TETMESH_CGNS_INCLUDE_DIR})
    endif()
  endif()
  target_link_libraries(tetmesh_core PRIVATE ${TETMESH_CGNS_LIBRARY})
endif()

# zlib for compressed .vtu (vtkZLibDataCompressor); without it those files are refused.
find_package(ZLIB)
if(ZLIB_FOUND)
  set_source_files_properties(vtu_read.cpp TARGET_DIRECTORY tetmesh_core PROPERTIES COMPILE_DEFINITIONS TETMESH_HAVE_ZLIB=1)
  target_link_libraries(tetmesh_core PRIVATE ZLIB::ZLIB)
endif()

if(TETMESH_BUILD_TESTS)
  target_sources(tetmesh_unit_tests PRIVATE mesh_io_test.cpp medit_io_test.cpp tetgen_vtu_test.cpp
                                            surface_io_test.cpp gmsh_io_test.cpp su2_test.cpp
                                            ugrid_test.cpp medit_sol_test.cpp cgns_adapter_test.cpp
                                            vtu_read_test.cpp text_reader_test.cpp)
  if(TETMESH_WITH_CGNS)
    set_source_files_properties(cgns_adapter_test.cpp TARGET_DIRECTORY tetmesh_unit_tests
                                PROPERTIES COMPILE_DEFINITIONS TETMESH_HAVE_CGNS=1)
    target_link_libraries(tetmesh_unit_tests PRIVATE ${TETMESH_CGNS_LIBRARY})
  endif()
endif()
