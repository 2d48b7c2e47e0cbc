#pragma once
// Sweep files (INTERFACE.md "Sweep file"): a base case, [set] overrides for every case, [vary] lists whose
// cartesian product gives cases, and explicit [[case]] entries. load_sweep() turns the file into the list
// of cases, each with the `--set KEY=VALUE` overrides `talus run` takes, and validates every case's
// configuration before anything runs: a bad value is reported at its line of the sweep file.
#include <filesystem>
#include <string>
#include <vector>

namespace talus::io {

// One override as the sweep file gives it.
struct SweepOverride {
  std::string key;    // dotted config key, e.g. "test.confining_pressure"
  std::string value;  // TOML text of the value, e.g. "\"0.5 MPa\"", "true", "0.2"
  int line = 0;       // line of the value in the sweep file
  std::string assignment() const { return key + "=" + value; }  // as `talus run --set` takes it
};

struct SweepCase {
  std::string name;                        // folder name under the sweep's output folder
  int line = 0;                            // where the case is defined (first varied value or [[case]])
  std::vector<SweepOverride> overrides;    // [set], then the varied values or the case's own set table
  std::vector<std::string> column_values;  // effective value (SI) of every SweepPlan::columns key
  std::string resolved_toml;               // the case's effective configuration (as config.resolved.toml)
  // The first earlier case whose configuration is the same but for its name and thread count, whose
  // results are therefore this case's too (the sweep runs it once and copies them), or -1.
  int same_as = -1;
  // Breakage is on: such a case takes 5-50 times as long as the same case without it, so the sweep starts
  // these first and the short ones fill the cores at the end (the order changes no result).
  bool breakage = false;
  // The configuration this case is a seed of (an index into SweepPlan::configurations): cases whose
  // configurations differ only in `sample.seed` are repeats of one configuration.
  int configuration = -1;
  // The name its configuration gets if this case is the first of it: the case name without its seed part
  // (names derived from the values), or the case's own name.
  std::string configuration_name;
  // The `--set` arguments of `talus run` for this case, the case name included.
  std::vector<std::string> run_overrides() const;
};

// The key whose values make repeats of one configuration.
inline constexpr const char* kSeedKey = "sample.seed";

// Cases that differ only in their seed, summarised together in sweep_aggregate.csv.
struct SweepConfiguration {
  std::string name;                // the configuration_name of its first case
  std::vector<std::size_t> cases;  // its cases in definition order, without repeats of an earlier case
                                   // (SweepCase::same_as), whose results are copies, not another sample
};

struct SweepPlan {
  std::string file;                  // the sweep file, as given
  std::filesystem::path base;        // the base case file (absolute)
  std::vector<std::string> columns;  // every set or varied key, in the order the sweep file first names it
  std::vector<SweepCase> cases;      // the cartesian product of [vary] (first key slowest), then [[case]]
  std::vector<SweepConfiguration> configurations;  // in the order of their first case
};

// Reads and validates a sweep file; throws InputError naming FILE:LINE: KEY.
SweepPlan load_sweep(const std::string& path);
// Same, from text; `base` is taken relative to `dir` (for tests).
SweepPlan load_sweep_text(const std::string& text, const std::string& name, const std::filesystem::path& dir);

// DIR/sweep.resolved.toml: the base and every case with all its overrides; itself a valid sweep file.
std::string sweep_resolved_toml(const SweepPlan& plan);

}  // namespace talus::io
