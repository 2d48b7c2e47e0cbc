#pragma once
// Runs a case into its result folder and writes its final results (shared by `talus run` and
// `talus resume`).
#include <filesystem>

#include "io/checkpoint.hpp"
#include "protocols/case.hpp"
#include "run_hooks.hpp"

namespace talus::app {

// Runs `c` from its start, or from `resume` (a checkpoint of an earlier run into the same folder), writing
// history.csv, breaks.csv, the grading files, vtk/, checkpoints, particles_final.csv and summary.json into
// `out`. `hooks` say how progress is reported and when to stop.
struct CaseEnd {
  int exit_status = 0;  // 0 completed, 1 interrupted or failed
  std::string error;    // a failed run's message (also printed on stderr); empty otherwise
};
CaseEnd run_case_into(const protocols::Case& c, const std::filesystem::path& out, const RunHooks& hooks,
                      io::Checkpoint* resume = nullptr);

}  // namespace talus::app
