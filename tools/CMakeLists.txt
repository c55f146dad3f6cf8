# The `tetmesh` CLI, built on the public C API only: it links the shared library, never the
# engine, so it exercises the same ABI a solver uses.
add_executable(tetmesh_cli tetmesh_cli.cpp table.cpp histogram_svg.cpp)
target_link_libraries(tetmesh_cli PRIVATE tetmesh)
target_compile_definitions(tetmesh_cli PRIVATE TETMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(tetmesh_cli PROPERTIES OUTPUT_NAME tetmesh)
