# libFuzzer targets (docs/robustness.md), built only with TALUS_FUZZ (the `fuzz` preset: clang, ASan and
# UBSan). `make fuzz` runs each on a copy of corpus/<target>/ in build-fuzz/, after replaying the saved
# crash inputs of regressions/<target>/.
foreach(target fuzz_case_config fuzz_fea_spec fuzz_polygon)
  add_executable(${target} ${target}.cpp)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_case_config PRIVATE talus_io)
target_link_libraries(fuzz_fea_spec PRIVATE talus_io)
target_link_libraries(fuzz_polygon PRIVATE talus_geometry)
