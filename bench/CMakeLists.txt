# Benchmarks: run by hand (bench/run_bench.sh), never as tests.
add_executable(bench_optimize bench_optimize.cpp)
target_link_libraries(bench_optimize PRIVATE tetmesh_core)
add_executable(bench_predicates bench_predicates.cpp)
target_link_libraries(bench_predicates PRIVATE tetmesh_core)
add_executable(bench_surface_check bench_surface_check.cpp)
target_link_libraries(bench_surface_check PRIVATE tetmesh_core)
add_executable(bench_insertion bench_insertion.cpp)
target_link_libraries(bench_insertion PRIVATE tetmesh_core)
add_executable(bench_octree bench_octree.cpp)
target_link_libraries(bench_octree PRIVATE tetmesh_core)
# Quality of the pseudo-tiling points' Delaunay mesh, made by core/insertion.
add_executable(bench_pseudo_tiling_quality bench_pseudo_tiling_quality.cpp)
target_link_libraries(bench_pseudo_tiling_quality PRIVATE tetmesh_core)
add_executable(bench_sizing bench_sizing.cpp)
target_link_libraries(bench_sizing PRIVATE tetmesh_core)
# The size-conformity protocol of issue 8 on V05 / V04 (core/adapt).
add_executable(adapt_bench adapt_bench.cpp adapt_bench_histogram.cpp)
target_link_libraries(adapt_bench PRIVATE tetmesh_core)
# Issue 7's generation table: one surface, one method a process (bench/generate_bench.sh).
add_executable(bench_generate bench_generate.cpp)
target_link_libraries(bench_generate PRIVATE tetmesh_core)
add_executable(locate_bench locate_bench.cpp)
target_link_libraries(locate_bench PRIVATE tetmesh_core)
# Issue 9's speed figures: the optimizer alone, one input a process (bench/optimize_speed.sh).
add_executable(optimize_speed optimize_speed.cpp)
target_link_libraries(optimize_speed PRIVATE tetmesh_core)
# orient3d's exact stage alone: CGAL against expansion.cpp, on quadruples the filter refers.
add_executable(bench_orient_exact bench_orient_exact.cpp)
target_link_libraries(bench_orient_exact PRIVATE tetmesh_core)
