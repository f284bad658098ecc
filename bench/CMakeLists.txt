# Benchmarks are separate executables, never timed tests: run build/release/bench/mightysim_bench.
add_executable(mightysim_bench bench_kernel.cpp)
target_link_libraries(mightysim_bench PRIVATE mightysim::sim benchmark::benchmark)
