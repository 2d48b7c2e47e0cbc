// `talus plot DIR`: figures of a result folder (a run, a sweep's folder with sweep.csv, a `talus fea` or a
// `talus calibrate` folder) into DIR/figures/, drawn by the Python package talus (`python3 -m talus.plot`,
// docs/python.md).
#include <filesystem>
#include <string>

#include "commands.hpp"
#include "core/error.hpp"
#include "python_launcher.hpp"

namespace {

namespace fs = std::filesystem;

int plot(const std::string& dir, const std::string& format) {
  if (!fs::is_directory(dir))
    throw talus::InputError({dir, 0, {}}, "not a folder", "a result folder of talus run/fea/calibrate/sweep");
  bool known = false;
  for (const char* f : {"sweep.csv", "result.json", "calibration.csv", "history.csv"})
    known = known || fs::exists(fs::path(dir) / f);
  if (!known)
    throw talus::InputError({dir, 0, {}}, "holds no result that talus plot knows",
                            "a folder with history.csv (talus run), result.json (talus fea), calibration.csv "
                            "(talus calibrate) or sweep.csv (talus sweep)");
  return talus::app::run_python_module("talus.plot", {dir, "--format", format}) == 0 ? 0 : 1;
}

}  // namespace

void register_plot_command(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  auto format = std::make_shared<std::string>("png");
  CLI::App* cmd = app.add_subcommand("plot", "Draw the figures of a result folder into DIR/figures/");
  cmd->add_option("dir", *dir, "Result folder")->required();
  cmd->add_option("--format", *format, "Image format")->check(CLI::IsMember({"png", "svg"}));
  cmd->callback([dir, format]() {
    if (plot(*dir, *format) != 0) throw CLI::RuntimeError(1);
  });
}
