// `talus resume DIR`: continues an interrupted `talus run` from the last checkpoint in DIR/checkpoint/.
// The case is read back from DIR/config.resolved.toml (every effective setting), so the continuation
// runs exactly the configuration the run started with; the finished history.csv, breaks.csv and
// particles_final.csv are the same bytes as those of an uninterrupted run.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "case_runner.hpp"
#include "cli_checks.hpp"
#include "commands.hpp"
#include "core/error.hpp"
#include "io/case_config.hpp"
#include "io/checkpoint.hpp"

namespace {

namespace fs = std::filesystem;

struct ResumeOptions {
  std::string dir;
  int threads = 0;
  bool quiet = false;
};

// A folder whose summary.json says the run completed has nothing to resume; a summary.json that is not
// one of talus run is refused (the folder is not what the user thinks it is).
bool completed(const fs::path& dir) {
  const fs::path path = dir / "summary.json";
  std::ifstream in(path);
  if (!in) return false;
  const auto s = nlohmann::json::parse(in, nullptr, false);
  if (s.is_discarded() || !s.is_object() || !s.contains("status") || !s["status"].is_string())
    throw talus::InputError({path.string(), 0, {}}, "not a summary of talus run",
                            "a JSON object with a \"status\" text");
  return s["status"].get<std::string>() == "completed";
}

int resume(const ResumeOptions& o) {
  using namespace talus;
  const fs::path dir(o.dir);
  const fs::path config = dir / "config.resolved.toml";
  if (!fs::is_directory(dir) || !fs::exists(config))
    throw InputError({o.dir, 0, {}}, "not a result folder of talus run",
                     "a folder with config.resolved.toml");
  if (completed(dir))
    throw InputError({(dir / "summary.json").string(), 0, "status"}, "the run completed",
                     "an interrupted run");
  std::vector<std::string> overrides;
  if (o.threads > 0) overrides.push_back("run.threads=" + std::to_string(o.threads));
  const io::LoadedCase loaded = io::load_case(config.string(), overrides);
  if (!fs::exists(dir / "checkpoint"))
    throw InputError({(dir / "checkpoint").string(), 0, {}},
                     "no checkpoint folder: the run wrote no checkpoint",
                     "a run with output.checkpoint_every > 0, or one stopped by SIGINT or SIGTERM");
  std::string note;
  io::Checkpoint cp = io::read_checkpoint(dir, &note);
  if (!note.empty() && !o.quiet)
    fmt::print(stderr, "talus resume: using the previous checkpoint ({})\n", note);
  if (!o.quiet) fmt::print(stderr, "talus resume: continuing from step {}\n", cp.restart.step);
  return app::run_case_into(loaded.value, dir, app::program_hooks(o.quiet), &cp).exit_status;
}

}  // namespace

void register_resume_command(CLI::App& app) {
  auto opts = std::make_shared<ResumeOptions>();
  CLI::App* cmd = app.add_subcommand("resume", "Continue an interrupted run from its last checkpoint");
  cmd->add_option("dir", opts->dir, "Result folder of the interrupted run")->required();
  cmd->add_option("--threads", opts->threads, "OpenMP threads (results do not depend on it)")
      ->check(talus::app::integer_at_least(1));
  cmd->add_flag("--quiet", opts->quiet, "No progress output");
  cmd->callback([opts]() {
    const int rc = resume(*opts);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}
