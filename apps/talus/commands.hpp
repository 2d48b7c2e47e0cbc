#pragma once
// Each `talus` command registers itself on the CLI11 app; the callback does the work.
#include <CLI/CLI.hpp>

void register_run_command(CLI::App& app);
void register_resume_command(CLI::App& app);
void register_bench_command(CLI::App& app);
void register_plot_command(CLI::App& app);
void register_fea_command(CLI::App& app);
void register_calibrate_command(CLI::App& app);
void register_sweep_command(CLI::App& app);
void register_report_command(CLI::App& app);
