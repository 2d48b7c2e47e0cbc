// `talus run CASE.toml`: one case from its config file to its result folder.
#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>

#include "commands.hpp"
#include "io/case_config.hpp"
#include "io/files.hpp"
#include "io/results.hpp"
#include "run_observer.hpp"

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
  omp_set_num_threads(c.threads);
  // 2. Build and run.
  const auto t0 = std::chrono::steady_clock::now();
  dem::World world = protocols::build_world(c);
  double solid_area_initial = 0.0;
  for (double a : world.particles().area) solid_area_initial += a;
  app::CaseObserver obs(c, out, o.quiet);
  const protocols::RunOutcome outcome = protocols::run_case(c, world, obs);
  obs.finish(world);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // 3. Final results.
  io::write_file_atomic(out / "particles_final.csv", io::particles_csv(world.particles()));
  nlohmann::ordered_json s;
  s["talus_version"] = TALUS_VERSION;
  s["case"] = c.name;
  s["seed"] = c.sample.seed;
  s["status"] = outcome.completed ? "completed" : "interrupted";
  s["stop_reason"] = outcome.stop_reason;
  s["steps"] = outcome.steps;
  s["wall_time_s"] = wall;
  s["threads"] = c.threads;
  const app::PeakFigures& peak = obs.peak();
  if (c.test.kind != protocols::TestKind::kDeposition) {
    s["confining_pressure_pa"] = c.test.confining_pressure;
    const bool sheared = peak.sin_phi_max >= 0.0;
    s["phi_max_deg"] = sheared ? std::asin(std::min(peak.sin_phi_max, 1.0)) * 180.0 / std::numbers::pi : 0.0;
    s["axial_strain_at_phi_max"] = peak.axial_strain_at_phi_max;
    s["q_max_pa"] = peak.q_max;
    s["shear_strain_rate_per_s"] = peak.axial_rate;
    if (peak.inertial_number >= 0.0) s["inertial_number"] = peak.inertial_number;
  }
  s["breakage_percent_final"] = peak.breakage_percent;
  s["marsal_bg_final"] = peak.marsal_bg;
  if (c.test.kind == protocols::TestKind::kBiaxial) {
    s["n_boundary_particles"] = outcome.n_boundary_particles;
    s["relaxation_converged"] = outcome.relaxation_converged;
    s["confining_converged"] = outcome.confining_converged;
  }
  s["n_particles_initial"] = c.sample.n_particles;
  s["n_particles_final"] = world.particles().size_n();
  s["n_break_events"] = outcome.n_break_events;
  s["n_vetoed_splits"] = outcome.n_vetoed_splits;
  s["n_unmeshable_particles"] = outcome.n_mesh_failures;
  s["solid_area_initial_m2"] = solid_area_initial;
  double solid_area_final = 0.0;
  for (double a : world.particles().area) solid_area_final += a;
  s["solid_area_final_m2"] = solid_area_final;
  const auto st = world.stats();
  s["kinetic_energy_final_j"] = st.kinetic_energy;
  s["max_overlap_ratio_final"] = st.max_overlap_ratio;
  s["coordination_number_final"] = st.coordination;
  io::write_file_atomic(out / "summary.json", s.dump(2) + "\n");
  if (!o.quiet)
    fmt::print(stderr, "talus run: {} ({}) after {} steps; results in {}\n", s["status"].get<std::string>(),
               outcome.stop_reason, outcome.steps, out.string());
  return outcome.completed ? 0 : 1;
}

}  // namespace

void register_run_command(CLI::App& app) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run one case from its TOML config file");
  cmd->add_option("case", opts->case_file, "Case config file (TOML)")->required();
  cmd->add_option("--out", opts->out, "Output folder (default out/<case file stem>)");
  cmd->add_option("--threads", opts->threads, "OpenMP threads (overrides run.threads)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--set", opts->overrides, "Override a config key: --set KEY=VALUE (repeatable)");
  cmd->add_flag("--force", opts->force, "Overwrite an output folder that already holds results");
  cmd->add_flag("--quiet", opts->quiet, "No progress output");
  cmd->callback([opts]() {
    const int rc = run(*opts);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}
