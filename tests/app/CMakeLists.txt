# End-to-end tests of the talus program (release tree only).
talus_add_test(test_cli_run SOURCES test_cli_run.cpp LIBS talus_core LABEL integration WHOLE)
target_compile_definitions(test_cli_run PRIVATE TALUS_BIN="$<TARGET_FILE:talus>"
                                                TALUS_EXAMPLES="${PROJECT_SOURCE_DIR}/examples")
add_dependencies(test_cli_run talus)

# `talus fea` and `talus calibrate` end to end.
talus_add_test(test_fea_cli SOURCES test_fea_cli.cpp LIBS talus_core nlohmann_json::nlohmann_json LABEL integration)
target_compile_definitions(test_fea_cli PRIVATE TALUS_BIN="$<TARGET_FILE:talus>"
                                                TALUS_EXAMPLES="${PROJECT_SOURCE_DIR}/examples")
add_dependencies(test_fea_cli talus)

# `talus run examples/crush_box.toml` (reduced) end to end: its result files agree with each other.
talus_add_test(test_cli_crush SOURCES test_cli_crush.cpp LIBS talus_core LABEL integration WHOLE)
target_compile_definitions(test_cli_crush PRIVATE TALUS_BIN="$<TARGET_FILE:talus>"
                                                  TALUS_EXAMPLES="${PROJECT_SOURCE_DIR}/examples")
add_dependencies(test_cli_crush talus)

# The biaxial test (examples/demo.toml, reduced) end to end: every output, and the files agree.
talus_add_test(test_cli_biaxial SOURCES test_cli_biaxial.cpp LIBS talus_core nlohmann_json::nlohmann_json LABEL integration WHOLE)
target_compile_definitions(test_cli_biaxial PRIVATE TALUS_BIN="$<TARGET_FILE:talus>"
                                                    TALUS_EXAMPLES="${PROJECT_SOURCE_DIR}/examples")
add_dependencies(test_cli_biaxial talus)

# `talus sweep` end to end: --jobs, mpirun, a failed case, a killed sweep run again, bad sweep files.
talus_add_test(test_cli_sweep SOURCES test_cli_sweep.cpp LIBS talus_core LABEL integration WHOLE)
target_compile_definitions(test_cli_sweep PRIVATE TALUS_BIN="$<TARGET_FILE:talus>")
add_dependencies(test_cli_sweep talus)

# Checkpoint, resume, signals and the numerical health stop end to end.
talus_add_test(test_cli_resume SOURCES test_cli_resume.cpp LIBS talus_core nlohmann_json::nlohmann_json LABEL integration WHOLE)
target_compile_definitions(test_cli_resume PRIVATE TALUS_BIN="$<TARGET_FILE:talus>"
                                                   TALUS_EXAMPLES="${PROJECT_SOURCE_DIR}/examples")
add_dependencies(test_cli_resume talus)

# Bad input end to end (issue 7): one table row per bad input; exit 2, one line, nothing written.
talus_add_test(test_cli_bad_input SOURCES test_cli_bad_input.cpp bad_input_rows.cpp bad_input_rows_cli.cpp LIBS talus_core LABEL integration WHOLE)
target_compile_definitions(test_cli_bad_input PRIVATE TALUS_BIN="$<TARGET_FILE:talus>")
add_dependencies(test_cli_bad_input talus)

# The progress line's percentage, ETA and rate as pure functions of what the observer measured.
talus_add_test(test_progress_estimate SOURCES test_progress_estimate.cpp LIBS talus_runner)
