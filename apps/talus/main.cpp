// talus: command-line entry point. Each command lives in its own cmd_*.cpp and registers itself here.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "cli_checks.hpp"
#include "commands.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Talus: 2D DEM of crushable angular rock particles with per-particle FE breakage"};
  app.set_version_flag("--version", std::string("talus ") + TALUS_VERSION);
  app.require_subcommand(1);
  register_fea_command(app);
  register_calibrate_command(app);
  register_run_command(app);
  register_resume_command(app);
  register_bench_command(app);
  register_plot_command(app);
  register_sweep_command(app);
  register_report_command(app);
  if (const auto unknown = talus::app::unknown_command(app, argc, argv)) {
    std::fprintf(stderr, "talus: error: %s\n", unknown->c_str());
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // a command that already reported its failure
  } catch (const CLI::ValidationError& e) {
    std::fprintf(stderr, "talus: error: %s\n", e.what());  // the check's message says what was expected
    return 2;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "talus: error: %s (see talus --help)\n", e.what());
    return 2;
  } catch (const talus::InputError& e) {
    std::fprintf(stderr, "talus: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "talus: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
