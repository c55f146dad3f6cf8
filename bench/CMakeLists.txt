# Benchmarks: run by hand (bench/run_bench.sh), never as tests.
add_executable(bench_optimize bench_optimize.cpp)
target_link_libraries(bench_optimize PRIVATE tetmesh_core)
add_executable(bench_predicates bench_predicates.cpp)
target_link_libraries(bench_predicates PRIVATE tetmesh_core)
add_executable(bench_surface_check bench_surface_check.cpp)
target_link_libraries(bench_surface_check PRIVATE tetmesh_core)
add_executable(bench_sizing bench_sizing.cpp)
target_link_libraries(bench_sizing PRIVATE tetmesh_core)
