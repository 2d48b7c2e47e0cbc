talus_add_test(test_io SOURCES test_units.cpp test_case_config.cpp test_files.cpp test_config_doc.cpp
                        test_sweep_config.cpp test_sweep_aggregate.cpp test_vtk_xml.cpp test_vtk_series.cpp LIBS talus_io)
target_compile_definitions(test_io PRIVATE TALUS_DOCS="${PROJECT_SOURCE_DIR}/docs")
# The state structs' field lists and the checkpoint encoding through them, with the observer's state
# (the app's runner library).
talus_add_test(test_state SOURCES test_state_fields.cpp LIBS talus_runner)
