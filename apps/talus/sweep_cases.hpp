#pragma once
// Running cases of a sweep from this process: each as a `talus run` child process, at most `jobs` at a
// time, skipping those an earlier run completed. A case is run by one process at a time whichever sweep
// it belongs to (an MPI rank, a --part, a second sweep into the same folder): its lock file in
// DIR/.sweep/ is held by the case process itself, so it is released when the case ends, even if the
// sweep that started it was killed.
#include <cstddef>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/sweep_config.hpp"

namespace talus::app {

// Case index -> "completed", "failed", "interrupted" or "not run".
using SweepStatuses = std::map<std::size_t, std::string>;

struct SweepSettings {
  std::filesystem::path out;  // the sweep's folder; case k goes to out / name
  int jobs = 1;
  int threads = 1;
  bool force = false;  // rerun completed cases too
  bool quiet = false;
  std::string prefix = "talus sweep: ";  // of every line on stderr
};

// A JSON file (a case's summary.json, a rank's report), or null when there is none or it cannot be read.
nlohmann::json read_json_file(const std::filesystem::path& path);

// Refuses (InputError) a case folder that holds the completed results of another configuration of the
// case, which is never reused nor silently overwritten; with `force` everything is rerun anyway.
void check_case_folders(const io::SweepPlan& plan, const SweepSettings& s);

// Runs the cases `indices` of the plan; returns the status of each.
SweepStatuses run_cases(const io::SweepPlan& plan, const std::vector<std::size_t>& indices,
                        const SweepSettings& s);

// The statuses of the cases that repeat one of `originals` (io::SweepCase::same_as). A repeat of a
// completed case gets a copy of its folder, with its own config.resolved.toml and, in summary.json, its
// own name and `same_configuration_as`; a repeat of a case that did not complete shares its status.
SweepStatuses copy_repeats(const io::SweepPlan& plan, const SweepStatuses& originals, const SweepSettings& s);

}  // namespace talus::app
