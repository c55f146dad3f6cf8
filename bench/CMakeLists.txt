# Benchmarks: run by hand (bench/run_bench.sh), never as tests.
add_executable(bench_optimize bench_optimize.cpp)
target_link_libraries(bench_optimize PRIVATE tetmesh_core)
