# Test executables, one per module. Label "unit" tests are quick and also run under ASan+UBSan;
# label "integration" tests run assemblies and the CLI end to end (release tree only).
# WHOLE registers the executable as one ctest test instead of one per gtest case (for suites whose
# cases share an expensive set-up, such as CLI runs, and must not run concurrently).
include(GoogleTest)
set(TALUS_TEST_SUPPORT ${CMAKE_CURRENT_SOURCE_DIR}/support)  # helpers shared by the tests of several modules
function(talus_add_test name)
  cmake_parse_arguments(T "WHOLE" "LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT T_LABEL)
    set(T_LABEL unit)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock talus_options)
  target_include_directories(${name} PRIVATE ${TALUS_TEST_SUPPORT})
  # One OpenMP thread unless a test asks for more (the determinism tests call omp_set_num_threads(2)),
  # and passive waiting: ctest runs tests side by side, and spinning threads would starve each other.
  set(env "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")
  if(T_WHOLE)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS ${T_LABEL} ENVIRONMENT "${env}")
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} ENVIRONMENT "${env}" DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

foreach(module core geometry dem fem breakage screen coupling protocols analysis io app golden)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
add_subdirectory(python)
