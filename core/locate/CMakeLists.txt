# sources of core/locate: Embree (Debian libembree-dev 3.13), used only by embree_bvh.cpp.
find_path(EMBREE_INCLUDE_DIR embree3/rtcore.h REQUIRED)
find_library(EMBREE_LIBRARY NAMES embree3 REQUIRED)
target_sources(tetmesh_core PRIVATE embree_bvh.cpp mesh_locator.cpp)
target_include_directories(tetmesh_core SYSTEM PRIVATE "${EMBREE_INCLUDE_DIR}")
target_link_libraries(tetmesh_core PRIVATE ${EMBREE_LIBRARY})
if(TETMESH_BUILD_TESTS)
  target_sources(tetmesh_unit_tests PRIVATE surface_bvh_test.cpp tet_locator_test.cpp mesh_locator_test.cpp)
endif()
