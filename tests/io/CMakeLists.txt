talus_add_test(test_io SOURCES test_units.cpp test_case_config.cpp test_files.cpp test_config_doc.cpp
                        test_sweep_config.cpp test_sweep_aggregate.cpp test_vtk_xml.cpp test_vtk_series.cpp LIBS talus_io)
target_compile_definitions(test_io PRIVATE TALUS_DOCS="${PROJECT_SOURCE_DIR}/docs")
