// `talus plot DIR`: figures of a result folder (or of a sweep's folder, which holds sweep.csv), drawn by
// the Python scripts in python/ with Debian's python3 (numpy + matplotlib), into DIR/figures/.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "commands.hpp"
#include "core/error.hpp"

namespace {

namespace fs = std::filesystem;

fs::path python_dir() {
  if (const char* env = std::getenv("TALUS_PYTHON_DIR")) return env;
  // Next to the sources the binary was built from, else relative to the binary (build/bin/talus).
  const fs::path src = fs::path(TALUS_SOURCE_DIR) / "python";
  if (fs::exists(src)) return src;
  return fs::read_symlink("/proc/self/exe").parent_path().parent_path().parent_path() / "python";
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

int plot(const std::string& dir, const std::string& format) {
  if (!fs::is_directory(dir))
    throw talus::InputError({dir, 0, {}}, "not a folder", "a result folder of talus run/fea/calibrate/sweep");
  std::string script;
  if (fs::exists(fs::path(dir) / "sweep.csv")) {
    script = "plot_sweep.py";
  } else if (fs::exists(fs::path(dir) / "result.json")) {
    script = "plot_fea.py";
  } else if (fs::exists(fs::path(dir) / "history.csv")) {
    script = "plot_case.py";
  } else {
    throw talus::InputError(
        {dir, 0, {}}, "holds no result that talus plot knows",
        "a folder with history.csv (talus run), result.json (talus fea) or sweep.csv (talus sweep)");
  }
  const char* py = std::getenv("TALUS_PYTHON");
  const std::string interpreter = py ? py : "/usr/bin/python3";
  const std::string cmd = quote(interpreter) + " " + quote((python_dir() / script).string()) + " " +
                          quote(dir) + " --format " + quote(format);
  const int rc = std::system(cmd.c_str());
  return rc == 0 ? 0 : 1;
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
