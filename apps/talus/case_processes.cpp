#include "case_processes.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>

#include "core/error.hpp"

namespace talus::app {
namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) {
  g_stop = 1;
}

// Between fork and exec only async-signal-safe calls: everything is prepared before the fork.
[[noreturn]] void exec_child(pid_t parent, const char* log, int keep_fd, char* const argv[]) {
  if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || getppid() != parent) _exit(127);
  if (keep_fd >= 0 && fcntl(keep_fd, F_SETFD, 0) != 0) _exit(127);
  const int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0 || dup2(fd, STDOUT_FILENO) < 0 || dup2(fd, STDERR_FILENO) < 0) _exit(127);
  // /proc/self/exe is this very program even if its file is rebuilt or replaced during the sweep.
  execv("/proc/self/exe", argv);
  _exit(127);
}

}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: waitpid returns with EINTR, so a stop is seen at once
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool stop_requested() {
  return g_stop != 0;
}

void CaseProcesses::start(std::size_t index, const std::vector<std::string>& args,
                          const std::filesystem::path& log, int keep_fd) {
  std::vector<std::string> owned = args;
  std::vector<char*> argv;
  for (std::string& a : owned) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log_path = log.string();
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw RunError(std::string("cannot start a case process: ") + std::strerror(errno));
  if (pid == 0) exec_child(parent, log_path.c_str(), keep_fd, argv.data());
  running_[pid] = {index, std::chrono::steady_clock::now()};
}

CaseExit CaseProcesses::wait_one() {
  for (;;) {
    if (stop_requested() && !stopping_) {
      stopping_ = true;
      for (const auto& [pid, r] : running_) kill(pid, SIGTERM);
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0 && errno == EINTR) continue;
    if (pid < 0) throw RunError(std::string("waiting for a case process: ") + std::strerror(errno));
    const auto it = running_.find(pid);
    if (it == running_.end()) continue;
    CaseExit e;
    e.index = it->second.index;
    e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.start).count();
    if (WIFEXITED(status)) {
      e.exit_code = WEXITSTATUS(status);
    } else if (WIFSIGNALED(status)) {
      e.signal = WTERMSIG(status);
    }
    running_.erase(it);
    return e;
  }
}

}  // namespace talus::app
