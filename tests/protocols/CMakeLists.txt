talus_add_test(test_crusher_box SOURCES test_crusher_box.cpp test_esfem_experiment.cpp LIBS talus_protocols talus_analysis talus_io LABEL integration WHOLE)
target_compile_definitions(test_crusher_box PRIVATE TALUS_EXAMPLES="${PROJECT_SOURCE_DIR}/examples")
talus_add_test(test_biaxial SOURCES test_biaxial.cpp LIBS talus_protocols talus_analysis LABEL integration)
# The membrane boundary on a small sample: isotropic confinement, equilibrium, checkpoint, threads.
talus_add_test(test_membrane_boundary SOURCES test_membrane_boundary.cpp LIBS talus_protocols talus_analysis talus_io LABEL integration)
# The likely cause of a failed run from a synthetic history of breakage events.
talus_add_test(test_failure_cause SOURCES test_failure_cause.cpp LIBS talus_protocols)
