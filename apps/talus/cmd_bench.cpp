// `talus bench`: built-in performance scenarios (docs/performance.md records their results).
#include <fmt/format.h>

#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "bench.hpp"
#include "bench_fea.hpp"
#include "cli_checks.hpp"
#include "commands.hpp"
#include "core/error.hpp"

namespace {

struct Scenario {
  std::string name;
  std::string what;
  std::function<nlohmann::ordered_json(int threads)> run;
};

std::vector<Scenario> scenarios() {
  using talus::app::run_dem_dense_bench;
  return {
      {"dem-dense-500", "500 particles, dense, confined by servo walls, sheared slowly; no breakage",
       [](int t) { return run_dem_dense_bench(500, t, 2000); }},
      {"dem-dense-5000", "5000 particles, the same set-up",
       [](int t) { return run_dem_dense_bench(5000, t, 300); }},
      {"dem-scaling",
       "500, 2000, 5000 particles in alternating chunks: cost per particle, speed-up on max(threads, 2)",
       [](int t) { return talus::app::run_dem_scaling_bench(t, 20); }},
      {"fea-check", "FE breakage checks of cached 200-element particles under new loads",
       [](int t) { return talus::app::run_fea_check_bench(t); }},
      {"biaxial-wb-500",
       "500 particles at 2 MPa: step cost with a breakage check of every particle vs DEM only",
       [](int t) { return talus::app::run_breakage_bench(500, t, 200); }},
      {"biaxial-nb-500",
       "a whole 500-particle biaxial test without breakage, at the current and the previous rate and damping",
       [](int t) { return talus::app::run_biaxial_nb_bench(t); }},
  };
}

struct BenchOptions {
  std::vector<std::string> names;
  int threads = 1;
  bool json = false;
  bool list = false;
};

void run(const BenchOptions& o) {
  const auto all = scenarios();
  if (o.list) {
    for (const auto& s : all) fmt::print("{:<16} {}\n", s.name, s.what);
    return;
  }
  std::vector<const Scenario*> chosen;
  for (const auto& n : o.names) {
    const Scenario* found = nullptr;
    for (const auto& s : all) found = s.name == n ? &s : found;
    if (!found)
      throw talus::InputError({"", 0, "--scenario"}, "unknown scenario '" + n + "'",
                              "a name from talus bench --list");
    chosen.push_back(found);
  }
  if (chosen.empty()) {
    for (const auto& s : all) chosen.push_back(&s);
  }
  for (const Scenario* s : chosen) {
    const auto j = s->run(o.threads);
    if (o.json) {
      std::cout << j.dump() << std::endl;
    } else {
      fmt::print("{:<16} threads {}  {:>12.0f} particle-steps/s  ({} steps in {:.3f} s)\n", s->name,
                 o.threads, j["particle_steps_per_s"].get<double>(), j["steps"].get<int>(),
                 j["wall_s"].get<double>());
    }
  }
}

}  // namespace

void register_bench_command(CLI::App& app) {
  auto opts = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand("bench", "Run built-in performance scenarios");
  cmd->add_option("--scenario", opts->names, "Scenario name (repeatable; default: all)");
  cmd->add_option("--threads", opts->threads, "OpenMP threads")->check(talus::app::integer_at_least(1));
  cmd->add_flag("--json", opts->json, "One JSON object per scenario on stdout");
  cmd->add_flag("--list", opts->list, "List the scenarios");
  cmd->callback([opts]() { run(*opts); });
}
