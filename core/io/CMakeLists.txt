# sources of core/io
target_sources(tetmesh_core PRIVATE mesh_io.cpp medit_ascii.cpp medit_binary.cpp tetgen_files.cpp
                                    vtu.cpp surface.cpp)
if(TETMESH_BUILD_TESTS)
  target_sources(tetmesh_unit_tests PRIVATE mesh_io_test.cpp medit_io_test.cpp tetgen_vtu_test.cpp
                                            surface_io_test.cpp)
endif()
