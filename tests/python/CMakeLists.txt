# The figure scripts in python/, run with Debian's /usr/bin/python3 (numpy + matplotlib) on synthetic
# result folders that the test writes itself; no C++ target is involved.
add_test(NAME python_plot_biaxial COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_biaxial.py)
set_tests_properties(python_plot_biaxial PROPERTIES LABELS integration)
