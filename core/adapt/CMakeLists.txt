# sources of core/adapt: adaptation of an existing mesh to a sizing field (edge split on the
# volume and on the discrete surface, refinement passes over independent sets of edges).
target_sources(tetmesh_core PRIVATE mesh_edges.cpp long_edges.cpp edge_split.cpp refine.cpp local_cycle.cpp collapse.cpp
                                   quality_split.cpp quality_slide.cpp
                                   conformity.cpp adapt.cpp solver_sizing.cpp)
if(TETMESH_BUILD_TESTS)
  target_sources(tetmesh_unit_tests PRIVATE edge_split_test.cpp long_edges_test.cpp refine_test.cpp local_cycle_test.cpp
                                            collapse_test.cpp conformity_test.cpp adapt_test.cpp
                                            quality_split_test.cpp quality_slide_test.cpp
                                            solver_sizing_test.cpp)
endif()
