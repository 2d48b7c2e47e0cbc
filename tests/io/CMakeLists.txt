talus_add_test(test_io SOURCES test_units.cpp test_case_config.cpp test_files.cpp LIBS talus_io)
