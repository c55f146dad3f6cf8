# sources of core/sizing: target edge length fields. OpenVDB (Debian libopenvdb-dev 10) is
# included by vdb_sizing.cpp only; the rest is plain C++.
find_library(OPENVDB_LIBRARY NAMES openvdb REQUIRED)
find_library(TBB_LIBRARY NAMES tbb REQUIRED)
# Half floats in the OpenVDB headers come from Imath (libimath-dev).
find_library(IMATH_LIBRARY NAMES Imath-3_1 Imath REQUIRED)
target_sources(tetmesh_core PRIVATE sizing_field.cpp dense_field.cpp rasterize.cpp cone_field.cpp
                                    vdb_sizing.cpp)
target_link_libraries(tetmesh_core PRIVATE ${OPENVDB_LIBRARY} ${IMATH_LIBRARY} ${TBB_LIBRARY})
if(TETMESH_BUILD_TESTS)
  target_sources(tetmesh_unit_tests PRIVATE sizing_field_test.cpp dense_field_test.cpp
                                             rasterize_test.cpp cone_field_test.cpp
                                             vdb_sizing_test.cpp)
endif()
