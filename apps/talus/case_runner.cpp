#include "case_runner.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "io/files.hpp"
#include "io/results.hpp"
#include "run_observer.hpp"

namespace talus::app {
namespace {

// The free particles' mass over what the rock's density gives their area (1 without mass scaling).
double mass_scaling_factor(const dem::World& world, double density) {
  const dem::Particles& p = world.particles();
  double mass = 0.0, area = 0.0;
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    if (p.motion[i] != dem::Motion::kFree) continue;
    mass += p.mass[i];
    area += p.area[i];
  }
  const double physical = density * world.params().thickness * area;
  return physical > 0.0 ? mass / physical : 1.0;
}

// summary.json (INTERFACE.md): the figures of the run.
nlohmann::ordered_json summary(const protocols::Case& c, const protocols::RunOutcome& outcome,
                               const CaseObserver& obs, const dem::World& world) {
  nlohmann::ordered_json s;
  s["talus_version"] = TALUS_VERSION;
  s["case"] = c.name;
  s["seed"] = c.sample.seed;
  s["status"] = outcome.completed ? "completed" : outcome.failed ? "failed" : "interrupted";
  s["stop_reason"] = outcome.stop_reason;
  s["steps"] = outcome.steps;
  s["wall_time_s"] = obs.wall_time_s();
  s["threads"] = c.threads;
  const PeakFigures& peak = obs.peak();
  if (c.test.kind != protocols::TestKind::kDeposition) {
    s["confining_pressure_pa"] = c.test.confining_pressure;
    const bool sheared = peak.sin_phi_max >= 0.0;
    s["phi_max_deg"] = sheared ? std::asin(std::min(peak.sin_phi_max, 1.0)) * 180.0 / std::numbers::pi : 0.0;
    s["axial_strain_at_phi_max"] = peak.axial_strain_at_phi_max;
    s["q_max_pa"] = peak.q_max;
    s["shear_strain_rate_per_s"] = peak.axial_rate;
    if (peak.inertial_number >= 0.0) {
      s["inertial_number"] = peak.inertial_number;
      // Mass scaling makes the particles heavier than the rock's density says, and the shear less
      // quasi-static than `inertial_number` (computed with that density): I grows with sqrt(mass).
      const double factor = mass_scaling_factor(world, c.dem.density);
      s["mass_scaling_factor_final"] = factor;
      s["inertial_number_effective_final"] = peak.inertial_number * std::sqrt(factor);
    }
  }
  s["breakage_percent_final"] = peak.breakage_percent;
  s["marsal_bg_final"] = peak.marsal_bg;
  if (c.test.kind == protocols::TestKind::kBiaxial) {
    s["n_boundary_particles"] = outcome.n_boundary_particles;
    s["compaction_converged"] = outcome.compaction_converged;
    s["relaxation_converged"] = outcome.relaxation_converged;
    s["confining_converged"] = outcome.confining_converged;
  }
  s["n_particles_initial"] = c.sample.n_particles;
  s["n_particles_final"] = world.particles().size_n();
  s["n_break_events"] = outcome.n_break_events;
  s["n_vetoed_splits"] = outcome.n_vetoed_splits;
  s["n_unmeshable_particles"] = outcome.n_mesh_failures;
  s["solid_area_initial_m2"] = obs.solid_area_initial();
  double solid_area_final = 0.0;
  for (double a : world.particles().area) solid_area_final += a;
  s["solid_area_final_m2"] = solid_area_final;
  const auto st = world.stats();
  s["kinetic_energy_final_j"] = st.kinetic_energy;
  s["max_overlap_ratio_final"] = st.max_overlap_ratio;
  s["coordination_number_final"] = st.coordination;
  return s;
}

}  // namespace

int run_case_into(const protocols::Case& c, const std::filesystem::path& out, bool quiet,
                  io::Checkpoint* resume) {
  omp_set_num_threads(c.threads);
  // 1. The world and the observer: new, or restored from the checkpoint.
  std::optional<ObserverState> restored;
  if (resume) restored = decode_observer_state(resume->observer);
  dem::World world = resume ? io::restore_world(*resume) : protocols::build_world(c);
  CaseObserver obs(c, out, quiet, restored ? &*restored : nullptr);
  // 2. The protocol, from its start or from where the checkpoint left it.
  const protocols::RunOutcome outcome =
      protocols::run_case(c, world, obs, resume ? &resume->protocol : nullptr);
  obs.finish(world);
  // 3. Final results.
  io::write_file_atomic(out / "particles_final.csv", io::particles_csv(world.particles()));
  const nlohmann::ordered_json s = summary(c, outcome, obs, world);
  io::write_file_atomic(out / "summary.json", s.dump(2) + "\n");
  if (outcome.failed) {
    // Always said, --quiet or not: the run did not do what was asked.
    const bool kept = std::filesystem::exists(out / "checkpoint" / "state.bin");
    fmt::print(stderr, "talus: error: the run failed at {}; {}\n", outcome.stop_reason,
               kept ? "the last good checkpoint is " + (out / "checkpoint" / "state.bin").string()
                    : std::string("no checkpoint was written (output.checkpoint_every = 0)"));
  } else if (!quiet) {
    fmt::print(stderr, "talus: {} ({}) after {} steps; results in {}\n", s["status"].get<std::string>(),
               outcome.stop_reason, outcome.steps, out.string());
  }
  return outcome.completed ? 0 : 1;
}

}  // namespace talus::app
