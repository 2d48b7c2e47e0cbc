// `talus fea SPEC.toml [--out DIR] [--force]`: one body analysed by the FE model (INTERFACE.md "FE spec").
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "fea_run.hpp"
#include "io/fea_spec.hpp"
#include "io/files.hpp"

namespace {

struct FeaOptions {
  std::string spec;
  std::string out;
  bool force = false;
  bool quiet = false;
};

void run_fea_command(const FeaOptions& o) {
  namespace fs = std::filesystem;
  const talus::io::FeaSpec spec = talus::io::read_fea_spec(o.spec);
  const fs::path out = o.out.empty() ? fs::path("out") / fs::path(o.spec).stem() : fs::path(o.out);
  talus::io::prepare_output_dir(out, o.force);
  const talus::app::FeaOutcome r = talus::app::run_fea(spec);
  talus::app::write_fea_outputs(spec, r, out);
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
