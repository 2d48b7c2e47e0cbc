#pragma once
// The cases of a sweep run as child processes of this same program (`talus run ...`), at most `jobs` at a
// time. A separate process per case keeps cases independent (a crash or a bad case ends only that case,
// each has its own OpenMP thread pool) and gives results identical to running the case by hand.
#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace talus::app {

struct CaseExit {
  std::size_t index = 0;  // the caller's case index
  int exit_code = -1;     // exit status, or -1 if the process was killed by a signal
  int signal = 0;         // the signal that killed it, if any
  double seconds = 0.0;   // wall time of the process
};

class CaseProcesses {
 public:
  explicit CaseProcesses(int jobs) : jobs_(jobs) {}
  bool full() const { return static_cast<int>(running_.size()) >= jobs_; }
  bool empty() const { return running_.empty(); }
  // Starts /proc/self/exe with `args` (args[0] is the program name), stdout and stderr into `log`. The
  // child gets SIGTERM if this process dies, so no case outlives its sweep (`talus run` stops cleanly on
  // SIGTERM and marks its summary "interrupted"). The descriptor `keep_fd` (a lock, opened close-on-exec
  // like every other) stays open in the child, and only in that child.
  void start(std::size_t index, const std::vector<std::string>& args, const std::filesystem::path& log,
             int keep_fd = -1);
  // Waits for one child to end. When a stop is requested meanwhile, every child is sent SIGTERM once.
  CaseExit wait_one();

 private:
  struct Running {
    std::size_t index;
    std::chrono::steady_clock::time_point start;
  };
  int jobs_;
  std::map<pid_t, Running> running_;
  bool stopping_ = false;
};

// SIGINT and SIGTERM only set a flag, so that the sweep can stop its cases and still write sweep.csv.
void install_stop_handlers();
bool stop_requested();

}  // namespace talus::app
