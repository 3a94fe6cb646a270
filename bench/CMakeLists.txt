# Micro benchmarks (Google Benchmark). Whole-case timing is tools/bench.py (make bench).
add_executable(bench_micro bench_micro.cpp)
target_link_libraries(bench_micro PRIVATE blastsph_core benchmark::benchmark)
target_compile_definitions(bench_micro PRIVATE BLASTSPH_SOURCE_DIR_BENCH="${CMAKE_SOURCE_DIR}")

# The machine's own 1 -> 2 thread ceiling (compute-bound and streaming loops), for docs/benchmarks.md.
add_executable(scaling_probe scaling_probe.cpp)
target_link_libraries(scaling_probe PRIVATE OpenMP::OpenMP_CXX)
