# The Python package (python/talus) with pytest, one ctest test per file so that ctest runs them side by
# side. They import the build tree's copy of the package (build/python) and make their own small runs
# with the talus program built here.
file(GLOB TALUS_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test ${TALUS_PYTHON_TESTS})
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME python_${name} COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${test})
  set_tests_properties(python_${name} PROPERTIES LABELS integration ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;TALUS_BIN=$<TARGET_FILE:talus>;TALUS_EXAMPLES=${PROJECT_SOURCE_DIR}/examples;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;OMP_NUM_THREADS=1")
endforeach()
