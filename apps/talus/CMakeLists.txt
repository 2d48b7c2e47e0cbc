# The runner of cases and FE specs (run_files.hpp and what it calls), a library shared by the program and
# the Python module talus._core (python/CMakeLists.txt), so that `talus run` and talus.run are one code path.
set(TALUS_RUNNER_SOURCES run_files.cpp case_runner.cpp run_observer.cpp progress_meter.cpp
                         progress_estimate.cpp fea_run.cpp)
list(TRANSFORM TALUS_RUNNER_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
add_library(talus_runner STATIC ${TALUS_RUNNER_SOURCES})
target_include_directories(talus_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(talus_runner PUBLIC talus_core talus_geometry talus_dem talus_protocols talus_analysis talus_io
                                          talus_fem talus_breakage fmt::fmt nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
                                   PRIVATE talus_options)

file(GLOB TALUS_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM TALUS_APP_SOURCES ${TALUS_RUNNER_SOURCES})
add_executable(talus ${TALUS_APP_SOURCES})
target_link_libraries(talus PRIVATE talus_runner CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json talus_options)
target_compile_definitions(talus PRIVATE TALUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(TARGETS talus RUNTIME DESTINATION bin)
