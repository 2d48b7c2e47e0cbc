#pragma once
// A case from its config to its result folder, and an FE spec to its: what `talus run` and `talus fea` do
// once their options are parsed, and what the Python module's talus.run and talus.fea call
// (python/core/), so that both write the same files.
#include <filesystem>
#include <string>
#include <vector>

#include "case_runner.hpp"
#include "fea_run.hpp"
#include "run_hooks.hpp"

namespace talus::app {

struct CaseRequest {
  std::string case_file;  // the case config file (TOML); when empty, `case_text` is the config
  std::string case_text;  // a config's text, named `case_name` in error messages
  std::string case_name;
  std::string out;                     // the result folder; empty: out/<case file stem>
  int threads = 0;                     // > 0: overrides run.threads
  std::vector<std::string> overrides;  // KEY=VALUE, as --set gives them
  bool force = false;                  // overwrite a folder that already holds results
};

// The folder a command writes into: `out`, or out/<stem of `file`> when `out` is empty.
std::filesystem::path output_folder(const std::string& out, const std::string& file);

// Reads and validates the config (InputError before anything is written), prepares the folder, writes
// config.resolved.toml and runs the case into it.
CaseEnd run_case_request(const CaseRequest& r, const RunHooks& hooks);

// Reads the FE spec, prepares `out` (the folder of output_folder) and writes result.json, elements.csv and
// mesh.vtu into it.
FeaOutcome run_fea_into(const std::string& spec_file, const std::filesystem::path& out, bool force);

}  // namespace talus::app
