# The C API: libtetmesh.so, the only library users link. The engine (tetmesh_core, static,
# PIC, hidden visibility) is linked in privately; a version script keeps the export table to
# tetmesh_* so nothing of the engine or of libstdc++ leaks out.
add_library(tetmesh SHARED
  src/tetmesh_capi.cpp
  src/tetmesh_capi_optimize.cpp
  src/tetmesh_capi_io.cpp)
target_include_directories(tetmesh PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tetmesh PRIVATE tetmesh_core)
set(TETMESH_VERSION_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/tetmesh.map)
target_link_options(tetmesh PRIVATE "LINKER:--version-script=${TETMESH_VERSION_SCRIPT}"
                                    "LINKER:--no-undefined")
set_target_properties(tetmesh PROPERTIES
  C_VISIBILITY_PRESET hidden
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  VERSION ${PROJECT_VERSION}
  SOVERSION 0
  LINK_DEPENDS ${TETMESH_VERSION_SCRIPT})
# tetmesh_generate_tetgen needs the adapter: enable it exactly when the engine compiles it in
# (core/generation adds it under TETMESH_WITH_TETGEN), whatever visibility that folder gives
# its own TETMESH_HAVE_TETGEN definition.
get_target_property(TETMESH_CORE_SOURCES tetmesh_core SOURCES)
list(FILTER TETMESH_CORE_SOURCES INCLUDE REGEX "tetgen_adapter\\.cpp$")
if(TETMESH_CORE_SOURCES)
  target_compile_definitions(tetmesh PRIVATE TETMESH_HAVE_TETGEN=1)
endif()
