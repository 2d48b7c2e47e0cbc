// `talus fea SPEC.toml [--out DIR] [--force]`: one body analysed by the FE model (INTERFACE.md "FE spec").
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "run_files.hpp"

namespace {

struct FeaOptions {
  std::string spec;
  std::string out;
  bool force = false;
  bool quiet = false;
};

void run_fea_command(const FeaOptions& o) {
  const std::filesystem::path out = talus::app::output_folder(o.out, o.spec);
  const talus::app::FeaOutcome r = talus::app::run_fea_into(o.spec, out, o.force);
  if (!o.quiet)
    fmt::print(stderr, "talus fea: {} elements, {} plastic, Rat {:.3f}, Ind {:.3f}, {}; results in {}\n",
               r.decision.n_elements, r.decision.n_plastic, r.decision.rat, r.decision.ind,
               r.decision.breaks ? "breaks" : "does not break", out.string());
}

}  // namespace

void register_fea_command(CLI::App& app) {
  auto opts = std::make_shared<FeaOptions>();
  CLI::App* cmd = app.add_subcommand("fea", "Analyse one body with the FE breakage model (an FE spec file)");
  cmd->add_option("spec", opts->spec, "FE spec file (TOML)")->required();
  cmd->add_option("--out", opts->out, "Output folder (default out/<spec file stem>)");
  cmd->add_flag("--force", opts->force, "Overwrite an output folder that already holds results");
  cmd->add_flag("--quiet", opts->quiet, "No summary line on stderr");
  cmd->callback([opts]() { run_fea_command(*opts); });
}
