#pragma once
// The progress line of `talus run` and `talus resume` on stderr (INTERFACE.md): stage, overall percentage,
// step, strain, particles, breaks, the current rate, elapsed time and the ETA across all stages
// (progress_estimate.hpp says how it is formed). A status line redrawn on a terminal, a line every few
// seconds otherwise, none when quiet; and the hooks' progress callback at every sample.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/world.hpp"
#include "progress_estimate.hpp"
#include "protocols/case.hpp"
#include "protocols/run.hpp"
#include "run_hooks.hpp"

namespace talus::app {

class ProgressMeter {
 public:
  // `wall_before`: seconds the run took before the interruption it resumes (0 for a new run).
  ProgressMeter(const protocols::Case& c, const RunHooks& hooks, double wall_before);
  // After every step: samples the progress a few times a second and prints a line when one is due (now,
  // with `force`). `strain` is the loading stage's strain of the last history row.
  void on_step(const dem::World& w, const protocols::StepInfo& info, double strain, std::int64_t n_events,
               bool force = false);
  // Ends the status line of a terminal.
  void finish();
  // Seconds since the run started, the part before an interruption it resumed included.
  double elapsed_s() const;

 private:
  StageMeasure measure(const dem::World& w, const protocols::StepInfo& info, double strain) const;
  RunMeasurements measurements(const dem::World& w, const protocols::StepInfo& info, double strain) const;
  std::string line(const dem::World& w, const protocols::StepInfo& info, double strain,
                   std::int64_t n_events) const;
  void report(const dem::World& w, const protocols::StepInfo& info, double strain,
              std::int64_t n_events) const;

  const protocols::Case& case_;
  bool quiet_;
  std::function<void(const ProgressReport&)> on_progress_;
  bool tty_;
  double wall_before_;
  std::chrono::steady_clock::time_point start_;
  double last_sample_ = -1;
  double last_print_ = -1;
  std::string stage_;
  std::int64_t stage_seq_ = -1;
  std::int64_t stage_first_step_ = 0;
  double peak_kinetic_energy_ = 0;      // deposition: the peak seen by this process
  std::vector<ProgressSample> window_;  // the last kWindow seconds, oldest first
};

}  // namespace talus::app
