# Field transfer between meshes (nodal interpolation, cell values by centroid), on MeshLocator.
target_sources(tetmesh_core PRIVATE field_transfer.cpp)
if(TETMESH_BUILD_TESTS)
  target_sources(tetmesh_unit_tests PRIVATE field_transfer_test.cpp)
endif()
