// `talus run CASE.toml`: one case from its config file to its result folder.
#include <filesystem>

#include "case_runner.hpp"
#include "cli_checks.hpp"
#include "commands.hpp"
#include "io/case_config.hpp"
#include "io/files.hpp"

namespace {

struct RunOptions {
  std::string case_file;
  std::string out;
  int threads = 0;
  std::vector<std::string> overrides;
  bool force = false;
  bool quiet = false;
};

int run(const RunOptions& o) {
  namespace fs = std::filesystem;
  using namespace talus;
  std::vector<std::string> overrides = o.overrides;
  if (o.threads > 0) overrides.push_back("run.threads=" + std::to_string(o.threads));
  // 1. Read and validate everything before touching the output folder.
  const io::LoadedCase loaded = io::load_case(o.case_file, overrides);
  const protocols::Case& c = loaded.value;
  const fs::path out = o.out.empty() ? fs::path("out") / fs::path(o.case_file).stem() : fs::path(o.out);
  io::prepare_output_dir(out, o.force);
  io::write_file_atomic(out / "config.resolved.toml", loaded.resolved_toml);
  return app::run_case_into(c, out, o.quiet);
}

}  // namespace

void register_run_command(CLI::App& app) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run one case from its TOML config file");
  cmd->add_option("case", opts->case_file, "Case config file (TOML)")->required();
  cmd->add_option("--out", opts->out, "Output folder (default out/<case file stem>)");
  cmd->add_option("--threads", opts->threads, "OpenMP threads (overrides run.threads)")
      ->check(talus::app::integer_at_least(1));
  cmd->add_option("--set", opts->overrides, "Override a config key: --set KEY=VALUE (repeatable)");
  cmd->add_flag("--force", opts->force, "Overwrite an output folder that already holds results");
  cmd->add_flag("--quiet", opts->quiet, "No progress output");
  cmd->callback([opts]() {
    const int rc = run(*opts);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}
