# The C API: libtetmesh.so, the only library users link. The engine (tetmesh_core, static,
# PIC, hidden visibility) is linked in privately; a version script keeps the export table to
# tetmesh_* so nothing of the engine or of libstdc++ leaks out.
add_library(tetmesh SHARED
  src/tetmesh_capi.cpp
  src/tetmesh_capi_optimize.cpp
  src/tetmesh_capi_io.cpp
  src/tetmesh_capi_sizing.cpp
  src/tetmesh_capi_adapt.cpp
  src/tetmesh_capi_generate.cpp
  src/tetmesh_capi_locate.cpp
  src/tetmesh_capi_tangled.cpp)
# The header is generated: its version macros come from project(tetmesh VERSION ...), the one
# source of the version (SOVERSION, package version file, pkg-config follow it too).
set(TETMESH_GENERATED_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include
    CACHE INTERNAL "Folder of the generated tetmesh.h")
configure_file(include/tetmesh.h.in ${TETMESH_GENERATED_INCLUDE_DIR}/tetmesh.h @ONLY)
# The generated folder in the build tree, the installed include directory for installed
# consumers (an exported target may not name a build path); see the install rules at the end.
include(GNUInstallDirs)
target_include_directories(tetmesh PUBLIC $<BUILD_INTERFACE:${TETMESH_GENERATED_INCLUDE_DIR}>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tetmesh PRIVATE tetmesh_core)
set(TETMESH_VERSION_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/tetmesh.map)
target_link_options(tetmesh PRIVATE "LINKER:--version-script=${TETMESH_VERSION_SCRIPT}")
# Every symbol resolved at link time, except under clang's sanitizers and fuzzer coverage: clang
# links their runtime statically into each executable, so the library leaves those symbols open.
if(NOT ((TETMESH_SANITIZERS OR TETMESH_FUZZ) AND CMAKE_CXX_COMPILER_ID MATCHES "Clang"))
  target_link_options(tetmesh PRIVATE "LINKER:--no-undefined")
endif()
set_target_properties(tetmesh PROPERTIES
  C_VISIBILITY_PRESET hidden
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  VERSION ${PROJECT_VERSION}
  # 0.MINOR: while the major version is 0 every minor release may change the ABI.
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  LINK_DEPENDS ${TETMESH_VERSION_SCRIPT})
# tetmesh_generate_tetgen needs the adapter: enable it exactly when the engine compiles it in
# (core/generation adds it under TETMESH_WITH_TETGEN), whatever visibility that folder gives
# its own TETMESH_HAVE_TETGEN definition.
get_target_property(TETMESH_CORE_SOURCES tetmesh_core SOURCES)
list(FILTER TETMESH_CORE_SOURCES INCLUDE REGEX "tetgen_adapter\\.cpp$")
if(TETMESH_CORE_SOURCES)
  target_compile_definitions(tetmesh PRIVATE TETMESH_HAVE_TETGEN=1)
endif()

# ---- install: header, library (with SOVERSION links), CMake package, pkg-config file ----
# find_package(tetmesh) gives tetmesh::tetmesh; pkg-config --cflags --libs tetmesh works too.
# tetmesh_core is linked PRIVATE into a SHARED library, so the export carries no link
# dependency on it (it is not installed); Threads::Threads stays private in the same way.
include(GNUInstallDirs) # already included above, for the include directory
include(CMakePackageConfigHelpers)
install(FILES ${TETMESH_GENERATED_INCLUDE_DIR}/tetmesh.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS tetmesh EXPORT tetmeshTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(TETMESH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/tetmesh)
install(EXPORT tetmeshTargets NAMESPACE tetmesh:: DESTINATION ${TETMESH_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/tetmeshConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/cmake/tetmeshConfig.cmake
                              INSTALL_DESTINATION ${TETMESH_CMAKE_DIR}
                              PATH_VARS CMAKE_INSTALL_INCLUDEDIR)
# SameMinorVersion, like tetmesh_version_compatible and the SOVERSION 0.MINOR: while the major
# version is 0, find_package(tetmesh 0.2) accepts 0.2.x (x >= the request) and nothing else.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/tetmeshConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/tetmeshConfig.cmake
              ${PROJECT_BINARY_DIR}/cmake/tetmeshConfigVersion.cmake
        DESTINATION ${TETMESH_CMAKE_DIR})
# pkg-config: prefix relative to the .pc file's folder (see cmake/TetmeshPkgConfig.cmake).
include(${PROJECT_SOURCE_DIR}/cmake/TetmeshPkgConfig.cmake)
tetmesh_pkgconfig_dirs(TETMESH_PC)
configure_file(${PROJECT_SOURCE_DIR}/cmake/tetmesh.pc.in ${PROJECT_BINARY_DIR}/tetmesh.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/tetmesh.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
