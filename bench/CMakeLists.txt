# Benchmarks: run by hand (bench/run_bench.sh), never as tests.
add_executable(bench_optimize bench_optimize.cpp)
target_link_libraries(bench_optimize PRIVATE tetmesh_core)
add_executable(bench_predicates bench_predicates.cpp)
target_link_libraries(bench_predicates PRIVATE tetmesh_core)
add_executable(bench_surface_check bench_surface_check.cpp)
target_link_libraries(bench_surface_check PRIVATE tetmesh_core)
add_executable(bench_octree bench_octree.cpp)
target_link_libraries(bench_octree PRIVATE tetmesh_core)
# Reference Delaunay (CGAL, header-only) of the pseudo-tiling points, to measure their quality;
# a benchmark only, the library's CGAL user stays core/geometry/predicates.cpp.
add_executable(bench_pseudo_tiling_quality bench_pseudo_tiling_quality.cpp)
target_include_directories(bench_pseudo_tiling_quality PRIVATE ${CGAL_INCLUDE_DIR})
target_compile_definitions(bench_pseudo_tiling_quality PRIVATE CGAL_USE_GMP CGAL_USE_MPFR)
target_link_libraries(bench_pseudo_tiling_quality PRIVATE tetmesh_core ${MPFR_LIBRARY} ${GMP_LIBRARY})
