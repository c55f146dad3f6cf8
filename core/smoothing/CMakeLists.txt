target_sources(tetmesh_core PRIVATE smoother.cpp untangle.cpp displace.cpp worker_pool.cpp)
if(TETMESH_BUILD_TESTS)
  target_sources(tetmesh_unit_tests PRIVATE smoother_test.cpp untangle_test.cpp displace_test.cpp
                    worker_pool_test.cpp)
endif()
