cmake_minimum_required(VERSION 3.25)
project(talus VERSION 0.1.0 LANGUAGES CXX)

# Talus: 2D DEM of crushable convex polygons with per-particle FE breakage.
# Every dependency is a Debian package installed by `make deps`; nothing is downloaded.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# The libraries are linked into the Python module talus._core (python/CMakeLists.txt) as well as into the
# program, so they are position-independent in every tree (the same code whether or not the module is
# built); -fno-semantic-interposition (cmake/TalusWarnings.cmake) keeps the inlining of a non-PIC build.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(TALUS_WERROR "Treat warnings as errors" OFF)
option(TALUS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TALUS_BUILD_TESTS "Build the test suite" ON)
option(TALUS_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)
option(TALUS_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; the fuzz preset)" OFF)
if(TALUS_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "TALUS_FUZZ needs clang (libFuzzer): cmake --preset fuzz")
endif()

include(cmake/TalusWarnings.cmake)

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)

add_subdirectory(src)
add_subdirectory(apps/talus)
add_subdirectory(python)

if(TALUS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
add_subdirectory(examples/cpp)
if(TALUS_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(TALUS_BUILD_BENCH AND NOT TALUS_SANITIZE AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
