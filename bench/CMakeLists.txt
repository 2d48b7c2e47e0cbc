# Google Benchmark micro-benchmarks (release tree only; skipped under the sanitizers).
add_executable(bench_geometry bench_geometry.cpp)
target_link_libraries(bench_geometry PRIVATE talus_geometry benchmark::benchmark talus_options)
# The breakage analysis of a run's checkpointed particles under other breakage settings (docs/fem.md).
add_executable(assembly_particles assembly_particles.cpp)
target_link_libraries(assembly_particles PRIVATE talus_io talus_coupling talus_options)
