# The `tetmesh` CLI, built on the public C API only: it links the shared library, never the
# engine, so it exercises the same ABI a solver uses.
add_executable(tetmesh_cli tetmesh_cli.cpp cli_common.cpp sol_file.cpp cli_optimize.cpp cli_stats.cpp cli_generate.cpp
                           cli_demo.cpp cli_adapt.cpp table.cpp histogram_svg.cpp vtu_fields.cpp)
target_link_libraries(tetmesh_cli PRIVATE tetmesh)
target_compile_definitions(tetmesh_cli PRIVATE TETMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(tetmesh_cli PROPERTIES OUTPUT_NAME tetmesh)

# Installed as <prefix>/bin/tetmesh; it finds the installed libtetmesh.so through an RPATH
# relative to itself, so the installed tree works from any prefix without LD_LIBRARY_PATH.
include(GNUInstallDirs)
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_BINDIR}")
  set(_cli_rpath "${CMAKE_INSTALL_FULL_LIBDIR}")
else()
  file(RELATIVE_PATH _cli_lib_from_bin "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${CMAKE_INSTALL_LIBDIR}")
  set(_cli_rpath "$ORIGIN/${_cli_lib_from_bin}")
endif()
set_target_properties(tetmesh_cli PROPERTIES INSTALL_RPATH "${_cli_rpath}")
install(TARGETS tetmesh_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
