# Annotated C++ examples of the library's API (MFEM's numbered-step style), built with the project and run
# by the test suite.
add_executable(crush_particle crush_particle.cpp)
target_link_libraries(crush_particle PRIVATE talus_coupling talus_options)
if(TALUS_BUILD_TESTS)
  # The example must run to the break and report two fragments.
  add_test(NAME example_crush_particle COMMAND crush_particle)
  set_tests_properties(example_crush_particle PROPERTIES LABELS unit
                       ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE"
                       PASS_REGULAR_EXPRESSION "split into 2 fragments")
endif()
