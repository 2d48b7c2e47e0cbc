// `talus report DIR [--out FILE.html]`: one self-contained HTML page of a run or a sweep (its figures,
// summary, configuration and, for a run, an interactive viewer of the assembly), written by the Python
// package talus (`python3 -m talus.report`, docs/user-guide.md). The page loads nothing from the network.
#include <filesystem>
#include <string>

#include "commands.hpp"
#include "core/error.hpp"
#include "python_launcher.hpp"

namespace {

namespace fs = std::filesystem;

struct ReportOptions {
  std::string dir;
  std::string out;
};

int report(const ReportOptions& o) {
  const fs::path dir(o.dir);
  if (!fs::is_directory(dir))
    throw talus::InputError({o.dir, 0, {}}, "not a folder", "a result folder of talus run or talus sweep");
  if (!fs::exists(dir / "history.csv") && !fs::exists(dir / "sweep.csv"))
    throw talus::InputError({o.dir, 0, {}}, "holds no result that talus report knows",
                            "a folder with history.csv (talus run) or sweep.csv (talus sweep)");
  const fs::path out = o.out.empty() ? dir / "report.html" : fs::path(o.out);
  if (fs::is_directory(out))
    throw talus::InputError({out.string(), 0, {}}, "is a folder", "the path of the HTML file to write");
  return talus::app::run_python_module("talus.report", {dir.string(), "--out", out.string()}) == 0 ? 0 : 1;
}

}  // namespace

void register_report_command(CLI::App& app) {
  auto opts = std::make_shared<ReportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "report", "Write one self-contained HTML page of a run or a sweep (figures, summary, viewer)");
  cmd->add_option("dir", opts->dir, "Result folder of talus run or talus sweep")->required();
  cmd->add_option("--out", opts->out, "The HTML file to write (default DIR/report.html)");
  cmd->callback([opts]() {
    if (report(*opts) != 0) throw CLI::RuntimeError(1);
  });
}
