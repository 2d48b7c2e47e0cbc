#pragma once
// How a case run reports its progress and learns that it should stop: the program prints a progress line
// on stderr and stops on SIGINT or SIGTERM; the Python module (python/core/) calls back into Python and
// stops when the callback raises or Python has a pending Ctrl-C.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string_view>

namespace talus::app {

// The figures of the progress line (progress_meter.hpp).
struct ProgressReport {
  std::string_view stage;
  std::int64_t step = 0;
  double axial_strain = 0;  // of the loading stage (shear, compression); NaN in the other stages
  std::size_t n_particles = 0;
  std::int64_t n_breaks = 0;  // breakage events so far
};

struct RunHooks {
  bool quiet = false;  // no progress line and no closing line on stderr (warnings and errors are still said)
  // Called at every progress sample (every 0.25 s of wall time, the cadence of the progress line on a
  // terminal) and once at the end of the run.
  std::function<void(const ProgressReport&)> on_progress;
  // Polled after every step; true stops the run (it ends interrupted, with its checkpoint). Empty: the run
  // stops on SIGINT or SIGTERM, whose handlers it installs.
  std::function<bool()> stop_requested;
};

// The program's hooks: the progress line unless `quiet`, and a stop on SIGINT or SIGTERM.
inline RunHooks program_hooks(bool quiet) {
  RunHooks hooks;
  hooks.quiet = quiet;
  return hooks;
}

}  // namespace talus::app
