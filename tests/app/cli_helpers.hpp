#pragma once
// Shared helpers of the end-to-end tests: run the talus binary (TALUS_BIN, set by CMake) and read files.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace talus_test {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs `talus ARGS` with stdout and stderr into `log`; returns the exit status (-1 if it did not exit).
inline int talus(const std::string& args, const std::filesystem::path& log) {
  const std::string cmd = std::string(TALUS_BIN) + " " + args + " >" + log.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

inline std::size_t count_lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace talus_test
