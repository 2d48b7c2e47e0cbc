# Golden regression cases: small deterministic runs compared with data stored in data/ (docs/validation.md,
# "Golden regression cases"). Label unit: they take well under a second and the ASan build reproduces the
# data bit for bit, so they run in both trees. TALUS_GOLDEN_DIR is where the data live, and where
# TALUS_UPDATE_GOLDEN=1 writes them (the source tree); TALUS_SOURCE_DIR gives the commit for the provenance.
talus_add_test(test_golden SOURCES test_golden.cpp golden_state.cpp LIBS talus_dem talus_protocols)
target_compile_definitions(test_golden PRIVATE TALUS_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                               TALUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
