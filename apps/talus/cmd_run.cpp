// `talus run CASE.toml`: one case from its config file to its result folder (run_files.hpp).
#include "cli_checks.hpp"
#include "commands.hpp"
#include "run_files.hpp"

namespace {

struct RunOptions {
  talus::app::CaseRequest request;
  bool quiet = false;
};

}  // namespace

void register_run_command(CLI::App& app) {
  auto opts = std::make_shared<RunOptions>();
  talus::app::CaseRequest& r = opts->request;
  CLI::App* cmd = app.add_subcommand("run", "Run one case from its TOML config file");
  cmd->add_option("case", r.case_file, "Case config file (TOML)")->required();
  cmd->add_option("--out", r.out, "Output folder (default out/<case file stem>)");
  cmd->add_option("--threads", r.threads, "OpenMP threads (overrides run.threads)")
      ->check(talus::app::integer_at_least(1));
  cmd->add_option("--set", r.overrides, "Override a config key: --set KEY=VALUE (repeatable)");
  cmd->add_flag("--force", r.force, "Overwrite an output folder that already holds results");
  cmd->add_flag("--quiet", opts->quiet, "No progress output");
  cmd->callback([opts]() {
    const int rc =
        talus::app::run_case_request(opts->request, talus::app::program_hooks(opts->quiet)).exit_status;
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}
