#include "python_launcher.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>

#include <fmt/format.h>

namespace talus::app {
namespace fs = std::filesystem;

fs::path python_package_dir() {
  if (const char* env = std::getenv("TALUS_PYTHON_DIR")) return env;
  std::error_code ec;
  const fs::path bin = fs::read_symlink("/proc/self/exe", ec).parent_path();
  std::vector<fs::path> candidates;
  if (!ec) candidates = {bin.parent_path() / "python", bin.parent_path() / "lib" / "talus" / "python"};
  candidates.push_back(fs::path(TALUS_SOURCE_DIR) / "python");
  for (const fs::path& dir : candidates) {
    if (fs::exists(dir / "talus" / "__init__.py", ec)) return dir;
  }
  return {};
}

int run_python_module(const std::string& module, const std::vector<std::string>& args) {
  const char* env = std::getenv("TALUS_PYTHON");
  const std::string python = env ? env : "/usr/bin/python3";
  const fs::path dir = python_package_dir();
  if (dir.empty()) {
    fmt::print(stderr,
               "talus: error: the Python package talus is not found beside the program nor in {}/python "
               "(set TALUS_PYTHON_DIR to the folder that holds talus/)\n",
               TALUS_SOURCE_DIR);
    return 127;
  }
  const char* old = std::getenv("PYTHONPATH");
  const std::string path = dir.string() + (old && *old ? ":" + std::string(old) : std::string{});
  std::vector<std::string> argv_s = {python, "-m", module};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) {
    fmt::print(stderr, "talus: error: cannot start {}: fork failed\n", python);
    return 127;
  }
  if (pid == 0) {
    setenv("PYTHONPATH", path.c_str(), 1);
    execv(python.c_str(), argv.data());
    fmt::print(stderr, "talus: error: cannot start {} (set TALUS_PYTHON to a Python 3 interpreter)\n",
               python);
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return 1;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : 1;
}

}  // namespace talus::app
