# End-to-end tests of the talus program (release tree only).
talus_add_test(test_cli_run SOURCES test_cli_run.cpp LIBS talus_core LABEL integration)
target_compile_definitions(test_cli_run PRIVATE TALUS_BIN="$<TARGET_FILE:talus>"
                                                TALUS_EXAMPLES="${PROJECT_SOURCE_DIR}/examples")
add_dependencies(test_cli_run talus)
