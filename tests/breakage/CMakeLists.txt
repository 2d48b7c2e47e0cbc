talus_add_test(test_breakage SOURCES test_hoek_brown.cpp test_line_fit.cpp test_analyse.cpp test_line_weights.cpp test_supports.cpp LIBS talus_breakage OpenMP::OpenMP_CXX)
