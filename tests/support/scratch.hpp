#pragma once
// Scratch folders for tests, unique to the test process: ctest runs test processes side by side, and two
// test runs (two checkouts' CI, a developer's run beside CI) may share one machine and its /tmp. A fixed
// name lets one run delete or rewrite another's files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <string>

namespace talus_test {

// <system temporary folder>/<name>_<process id>; not created.
inline std::filesystem::path scratch_path(const std::string& name) {
  return std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
}

// For a fixture's TearDownTestSuite: removes `dir` when every test of the suite passed, and otherwise
// keeps it and says where, for inspection.
inline void remove_unless_failed(const std::filesystem::path& dir) {
  const ::testing::TestSuite* suite = ::testing::UnitTest::GetInstance()->current_test_suite();
  if (suite && suite->Failed()) {
    std::cerr << "kept for inspection: " << dir.string() << "\n";
    return;
  }
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
}

}  // namespace talus_test
