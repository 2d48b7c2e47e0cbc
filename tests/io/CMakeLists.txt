talus_add_test(test_io SOURCES test_units.cpp test_case_config.cpp test_files.cpp test_config_doc.cpp
                        test_sweep_config.cpp test_sweep_aggregate.cpp test_vtk_xml.cpp test_vtk_series.cpp LIBS talus_io)
target_compile_definitions(test_io PRIVATE TALUS_DOCS="${PROJECT_SOURCE_DIR}/docs")
# The state structs' field lists and the checkpoint encoding through them, with the observer's state
# (compiled from the app's own source).
talus_add_test(test_state SOURCES test_state_fields.cpp ${PROJECT_SOURCE_DIR}/apps/talus/run_observer.cpp
               ${PROJECT_SOURCE_DIR}/apps/talus/progress_meter.cpp ${PROJECT_SOURCE_DIR}/apps/talus/progress_estimate.cpp
               LIBS talus_io fmt::fmt)
target_include_directories(test_state PRIVATE ${PROJECT_SOURCE_DIR}/apps/talus)
