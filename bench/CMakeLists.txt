# Google Benchmark micro-benchmarks (release tree only; skipped under the sanitizers).
add_executable(bench_geometry bench_geometry.cpp)
target_link_libraries(bench_geometry PRIVATE talus_geometry benchmark::benchmark talus_options)
