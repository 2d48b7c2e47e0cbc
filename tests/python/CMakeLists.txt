# The Python package (python/talus) with pytest, one ctest test per file so that ctest runs them side by
# side. They import the build tree's copy of the package (build/python); the runs they read are made once,
# by the fixture test python_prepare_runs, with the talus program built here. TALUS_EXPECT_CORE=1 when this
# tree builds talus._core: its tests then fail, not skip, if the module is missing.
set(TALUS_PYTHON_ENV
  "PYTHONPATH=${PROJECT_BINARY_DIR}/python;TALUS_BIN=$<TARGET_FILE:talus>;TALUS_EXAMPLES=${PROJECT_SOURCE_DIR}/examples;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;OMP_NUM_THREADS=1;TALUS_TEST_RUNS=${CMAKE_CURRENT_BINARY_DIR}/runs;TALUS_EXPECT_CORE=$<BOOL:${TALUS_BUILD_PYTHON_CORE}>")
add_test(NAME python_prepare_runs
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/prepare_runs.py ${CMAKE_CURRENT_BINARY_DIR}/runs
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_prepare_runs PROPERTIES LABELS integration FIXTURES_SETUP python_runs PROCESSORS 2
  ENVIRONMENT "${TALUS_PYTHON_ENV}")
file(GLOB TALUS_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test ${TALUS_PYTHON_TESTS})
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME python_${name} COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${test})
  set_tests_properties(python_${name} PROPERTIES LABELS integration FIXTURES_REQUIRED python_runs
    ENVIRONMENT "${TALUS_PYTHON_ENV}")
endforeach()
