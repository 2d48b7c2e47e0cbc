#include "case_runner.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "io/files.hpp"
#include "io/results.hpp"
#include "progress_estimate.hpp"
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

// A friction angle in degrees from the peak of sin phi (0 before any loading row).
double phi_deg(double sin_phi) {
  return sin_phi >= 0.0 ? std::asin(std::min(sin_phi, 1.0)) * 180.0 / std::numbers::pi : 0.0;
}

// The 95th percentile of |x| (0 for none): the value 95 % of the rows stay within.
double p95_abs(std::vector<double> x) {
  if (x.empty()) return 0.0;
  for (double& v : x) v = std::abs(v);
  std::sort(x.begin(), x.end());
  const auto k = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(x.size()))) - 1;
  return x[std::min(k, x.size() - 1)];
}

double mean(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v;
  return x.empty() ? 0.0 : s / static_cast<double>(x.size());
}

// The quasi-static figures of a biaxial shear stage (docs/method.md) and their verdict: the effective
// inertial number at most kMaxInertial on every row, and past 1 % axial strain the mean gap of the internal
// lateral stress within kMaxGap of the confining pressure and of the boundary's lateral stress.
constexpr double kMaxInertial = 1e-3;
// Above this share of the sample in the ring a run warns (a ring takes about 3.6 sqrt(n) of n particles:
// 19 % of 500, 25 % of 200, 46 % of 60).
constexpr double kMaxBoundaryShare = 0.3;
constexpr double kMaxGap = 0.02;
void add_quasi_static(const QuasiStaticRecord& q, nlohmann::ordered_json& s) {
  const double i_mean = q.rows ? q.inertial_number_sum / static_cast<double>(q.rows) : 0.0;
  s["effective_inertial_number"] = q.inertial_number_max;
  s["effective_inertial_number_mean"] = i_mean;
  s["stress_gap_mean"] = mean(q.target_gaps);
  s["stress_gap_p95"] = p95_abs(q.target_gaps);
  s["boundary_stress_gap_mean"] = mean(q.boundary_gaps);
  s["boundary_stress_gap_p95"] = p95_abs(q.boundary_gaps);
  s["quasi_static_rows"] = q.target_gaps.size();
  s["quasi_static"] = !q.target_gaps.empty() && q.inertial_number_max <= kMaxInertial &&
                      std::abs(mean(q.target_gaps)) <= kMaxGap && std::abs(mean(q.boundary_gaps)) <= kMaxGap;
}

// The distribution of the fragments' lifetimes (steps from birth to their own break): count, min, the
// nearest-rank median and 90th percentile (the smallest value at least that share of lifetimes reach),
// max (null without any), and how many broke within kQuickBreak steps of birth (the fragments that
// break on the load they inherited, docs/fem.md).
constexpr std::int64_t kQuickBreak = 10;
void add_fragment_lifetimes(std::vector<std::int64_t> t, nlohmann::ordered_json& s) {
  std::sort(t.begin(), t.end());
  auto rank = [&](double q) -> nlohmann::ordered_json {
    if (t.empty()) return nullptr;
    const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(t.size())));
    return t[std::clamp<std::size_t>(k, 1, t.size()) - 1];
  };
  s["fragment_lifetime_count"] = t.size();
  s["fragment_lifetime_min_steps"] = rank(0.0);
  s["fragment_lifetime_median_steps"] = rank(0.5);
  s["fragment_lifetime_p90_steps"] = rank(0.9);
  s["fragment_lifetime_max_steps"] = rank(1.0);
  s["fragment_breaks_within_10_steps"] =
      std::count_if(t.begin(), t.end(), [](std::int64_t v) { return v <= kQuickBreak; });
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
  if (outcome.failed) {
    s["failure_cause"] = protocols::to_string(outcome.failure_cause);
  } else {
    s["failure_cause"] = nullptr;
  }
  s["steps"] = outcome.steps;
  s["wall_time_s"] = obs.wall_time_s();
  s["threads"] = c.threads;
  const PeakFigures& peak = obs.peak();
  if (c.test.kind != protocols::TestKind::kDeposition) {
    s["confining_pressure_pa"] = c.test.confining_pressure;
    s["phi_max_deg"] = phi_deg(peak.sin_phi_max);
    s["axial_strain_at_phi_max"] = peak.axial_strain_at_phi_max;
    s["q_max_pa"] = peak.q_max;
    s["shear_strain_rate_per_s"] = peak.axial_rate;
    s["mass_scaling_factor_final"] = mass_scaling_factor(world, c.dem.density);
  }
  if (c.test.kind == protocols::TestKind::kBiaxial) {
    s["servo_stress"] = c.test.servo_stress == protocols::ServoStress::kInternal ? "internal" : "boundary";
    s["phi_max_internal_deg"] = phi_deg(peak.sin_phi_max_internal);
    s["phi_max_boundary_deg"] = phi_deg(peak.sin_phi_max_boundary);
    s["inertial_number_target"] = peak.inertial_number;
    add_quasi_static(obs.quasi_static(), s);
    s["void_ratio_start_of_shear"] = peak.void_ratio_start;
    s["specific_volume_start_of_shear"] = peak.specific_volume_start;
    s["breakage_percent_start_of_shear"] = peak.breakage_percent_start;
    s["marsal_bg_start_of_shear"] = peak.marsal_bg_start;
  }
  s["breakage_percent_final"] = peak.breakage_percent;
  s["marsal_bg_final"] = peak.marsal_bg;
  if (c.test.kind == protocols::TestKind::kBiaxial) {
    s["n_boundary_particles"] = outcome.n_boundary_particles;
    s["boundary_particle_share"] =
        static_cast<double>(outcome.n_boundary_particles) / std::max(c.sample.n_particles, 1);
    s["compaction_converged"] = outcome.compaction_converged;
    s["relaxation_converged"] = outcome.relaxation_converged;
    s["confining_converged"] = outcome.confining_converged;
  }
  s["n_particles_initial"] = c.sample.n_particles;
  s["n_particles_final"] = world.particles().size_n();
  s["n_break_events"] = outcome.n_break_events;
  s["n_vetoed_splits"] = outcome.n_vetoed_splits;
  add_fragment_lifetimes(obs.fragment_lifetimes(), s);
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

// The one line that ends a run that did not fail: how it ended, where the results are, and for an
// interrupted run how to continue it.
std::string stop_message(const protocols::RunOutcome& outcome, const CaseObserver& obs,
                         const std::filesystem::path& out) {
  if (!outcome.completed) {
    return fmt::format(
        "talus: interrupted at step {} ({} stage) after {}; the checkpoint is saved: "
        "`talus resume {}` continues the run",
        outcome.steps, obs.stage(), format_duration(obs.wall_time_s()), out.string());
  }
  return fmt::format("talus: completed in {} ({} steps, {}); results in {}",
                     format_duration(obs.wall_time_s()), outcome.steps, outcome.stop_reason, out.string());
}

}  // namespace

CaseEnd run_case_into(const protocols::Case& c, const std::filesystem::path& out, const RunHooks& hooks,
                      io::Checkpoint* resume) {
  omp_set_num_threads(c.threads);
  // 1. The world and the observer: new, or restored from the checkpoint.
  std::optional<ObserverState> restored;
  if (resume) restored = decode_observer_state(resume->observer);
  dem::World world = resume ? io::restore_world(*resume) : protocols::build_world(c);
  CaseObserver obs(c, out, hooks, restored ? &*restored : nullptr);
  // 2. The protocol, from its start or from where the checkpoint left it.
  const protocols::RunOutcome outcome =
      protocols::run_case(c, world, obs, resume ? &resume->protocol : nullptr);
  obs.finish(world);
  // 3. Final results.
  io::write_file_atomic(out / "particles_final.csv", io::particles_csv(world.particles()));
  const nlohmann::ordered_json s = summary(c, outcome, obs, world);
  io::write_file_atomic(out / "summary.json", s.dump(2) + "\n");
  CaseEnd end{outcome.completed ? 0 : 1, {}};
  if (outcome.failed) {
    // Always said, --quiet or not: the run did not do what was asked.
    const bool kept = std::filesystem::exists(out / "checkpoint" / "state.bin");
    const std::int64_t every = c.output.checkpoint_every;
    end.error = fmt::format(
        "the run failed at {}; {}", outcome.stop_reason,
        kept ? "the last good checkpoint is " + (out / "checkpoint" / "state.bin").string()
        : every == 0
            ? std::string("no checkpoint was written (output.checkpoint_every = 0)")
            : fmt::format("no checkpoint was written (the first was due at step {}, output.checkpoint_every)",
                          every));
    fmt::print(stderr, "talus: error: {}\n", end.error);
  } else if (s.contains("quasi_static") && !s["quasi_static"].get<bool>() && outcome.completed) {
    // Always said: the figures of this run carry the sample's inertia, not only the material's.
    fmt::print(stderr,
               "talus: warning: the shear was not quasi-static (effective inertial number {:.2g}, internal "
               "lateral stress {:+.1f} % from the confining pressure and {:+.1f} % from the boundary's); "
               "lower test.inertial_number\n",
               s["effective_inertial_number"].get<double>(), 100.0 * s["stress_gap_mean"].get<double>(),
               100.0 * s["boundary_stress_gap_mean"].get<double>());
  }
  if (s.contains("boundary_particle_share") &&
      s["boundary_particle_share"].get<double>() > kMaxBoundaryShare) {
    // Always said: a ring that takes this much of the sample leaves few particles to measure.
    fmt::print(
        stderr,
        "talus: warning: {} of the {} particles ({:.0f} %) are boundary members of the ring (more than "
        "{:.0f} %): a larger sample measures the material better\n",
        outcome.n_boundary_particles, c.sample.n_particles,
        100.0 * s["boundary_particle_share"].get<double>(), 100.0 * kMaxBoundaryShare);
  }
  if (!outcome.failed && !hooks.quiet) fmt::print(stderr, "{}\n", stop_message(outcome, obs, out));
  return end;
}

}  // namespace talus::app
