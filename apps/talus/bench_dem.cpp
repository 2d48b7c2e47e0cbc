#include <omp.h>

#include <time.h>

#include <algorithm>
#include <chrono>
#include <string>

#include "bench.hpp"
#include "protocols/box.hpp"
#include "protocols/crusher.hpp"
#include "protocols/run.hpp"

namespace talus::app {

namespace {

// A dense sample of n particles: frictionless compaction to `stress` (Pa) by servo walls (not timed).
// Mass scaling to a 10 us step makes the preparation short; the cost of a step does not depend on masses.
dem::World dense_sample(int n_particles, double stress, std::int64_t* prep_steps) {
  protocols::Case c;
  c.sample.n_particles = n_particles;
  c.sample.seed = 42;
  c.test.kind = protocols::TestKind::kCompression;
  c.dem.local_damping = 0.7;
  c.dem.target_dt = 1e-5;
  dem::World world = protocols::build_world(c);
  // Wall speeds scale with the box so that the preparation takes a similar number of steps at any size;
  // a dynamic compaction is fine here, since only the cost of the dense steps that follow is measured.
  protocols::Compaction k;
  k.target_stress = stress;
  k.wall_speed = 20.0 * protocols::box_width(world.walls());  // m/s
  k.servo_max_speed = 0.5 * k.wall_speed;
  k.tolerance = 0.05;
  k.max_unbalanced = 0.05;
  k.max_steps = 60000;
  world.set_friction(0.0);
  *prep_steps = protocols::compact_box(world, k);
  world.set_friction(c.dem.contact.friction);
  return world;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// CPU time of the whole process (all threads), s: on a shared machine it is not inflated by waiting for
// a core, so the per-CPU-second rates are the steadier figure.
double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The fields every scenario reports (INTERFACE.md: scenario, particles, steps, threads, wall_s,
// particle_steps_per_s), plus the CPU-time figures.
nlohmann::ordered_json bench_record(const std::string& name, int n_particles, int steps, int threads,
                                    double wall_s, double cpu_s) {
  nlohmann::ordered_json j;
  j["scenario"] = name;
  j["particles"] = n_particles;
  j["steps"] = steps;
  j["threads"] = threads;
  j["wall_s"] = wall_s;
  j["particle_steps_per_s"] = static_cast<double>(n_particles) * steps / wall_s;
  j["cpu_s"] = cpu_s;
  j["particle_steps_per_cpu_s"] = static_cast<double>(n_particles) * steps / cpu_s;
  return j;
}

}  // namespace

nlohmann::ordered_json run_dem_dense_bench(int n_particles, int threads, int steps) {
  omp_set_num_threads(threads);
  std::int64_t prep_steps = 0;
  dem::World world = dense_sample(n_particles, 1e6, &prep_steps);
  auto& walls = world.walls();
  const double thickness = world.params().thickness;
  // Slow shear: the top wall moves in at a fixed speed, the lateral walls keep their servo.
  walls[protocols::kTop].control = dem::WallControl::kVelocity;
  walls[protocols::kTop].velocity = 0.01 * protocols::box_height(walls);
  walls[protocols::kBottom].control = dem::WallControl::kVelocity;
  walls[protocols::kBottom].velocity = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = process_cpu_s();
  for (int s = 0; s < steps; ++s) {
    world.step();
    protocols::update_box_lengths(walls);
  }
  const double wall_s = seconds_since(t0);
  const double cpu_s = process_cpu_s() - c0;
  nlohmann::ordered_json j =
      bench_record("dem-dense-" + std::to_string(n_particles), n_particles, steps, threads, wall_s, cpu_s);
  j["contacts_per_particle"] = static_cast<double>(world.contacts().size()) / n_particles;
  j["coordination_number"] = world.stats().coordination;
  j["preparation_steps"] = prep_steps;
  double mean_stress = 0.0;
  for (const auto& w : walls) mean_stress += 0.25 * dem::wall_stress(w, thickness);
  j["wall_stress_mean_pa"] = mean_stress;
  j["unbalanced_force_ratio"] = world.stats().unbalanced_force_ratio;
  j["neighbour_list_builds"] = world.neighbour_list_builds();
  return j;
}

namespace {

struct CheckedSteps {
  double wall_s = 0.0;
  double cpu_s = 0.0;
  std::int64_t analysed = 0;
  std::int64_t screened = 0;
  std::int64_t events = 0;
  std::uint64_t hash = 0;
};

// `steps` DEM steps of `world`, each followed by a breakage check.
CheckedSteps checked_steps(dem::World world, protocols::Crusher& crusher, int steps) {
  CheckedSteps out;
  const std::int64_t analysed0 = crusher.n_analysed(), screened0 = crusher.n_screened();
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = process_cpu_s();
  for (int s = 0; s < steps; ++s) {
    world.step();
    out.events += static_cast<std::int64_t>(crusher.check(world, 0.0).size());
  }
  out.wall_s = seconds_since(t0);
  out.cpu_s = process_cpu_s() - c0;
  out.analysed = crusher.n_analysed() - analysed0;
  out.screened = crusher.n_screened() - screened0;
  out.hash = world.state_hash();
  return out;
}

}  // namespace

nlohmann::ordered_json run_breakage_bench(int n_particles, int threads, int steps) {
  omp_set_num_threads(threads);
  std::int64_t prep_steps = 0;
  dem::World world = dense_sample(n_particles, 2e6, &prep_steps);
  protocols::BreakageConfig b;
  b.enabled = true;
  b.model.elastic.thickness = world.params().thickness;
  protocols::Crusher crusher(b);
  crusher.check(world, 0.0);  // builds every loaded particle's FE model (not timed)
  const std::size_t models = crusher.n_models();
  // The same number of steps without checks, with checks (the breakage screen on, as in a run) and with
  // every check a full analysis (the screen off), all from this state and with the same FE models.
  dem::World without = world;
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = process_cpu_s();
  for (int s = 0; s < steps; ++s) without.step();
  const double dem_s = seconds_since(t0);
  const double dem_cpu_s = process_cpu_s() - c0;
  const CheckedSteps wb = checked_steps(world, crusher, steps);
  dem::World again = world;
  crusher.check(again, 0.0);  // models of any particle that split in the screened run (not timed)
  crusher.set_screening(false);
  const CheckedSteps exact = checked_steps(world, crusher, steps);
  nlohmann::ordered_json j = bench_record("biaxial-wb-" + std::to_string(n_particles), n_particles, steps,
                                          threads, wb.wall_s, wb.cpu_s);
  j["checks_per_s"] = static_cast<double>(wb.analysed) / wb.wall_s;
  j["dem_only_wall_s"] = dem_s;
  j["step_cost_ratio"] = wb.wall_s / dem_s;
  j["dem_only_cpu_s"] = dem_cpu_s;
  j["step_cost_ratio_cpu"] = wb.cpu_s / dem_cpu_s;
  j["analysed_per_step"] = static_cast<double>(wb.analysed) / steps;
  j["screened_fraction"] =
      static_cast<double>(wb.screened) / static_cast<double>(std::max<std::int64_t>(1, wb.analysed));
  j["exact_wall_s"] = exact.wall_s;
  j["step_cost_ratio_exact"] = exact.wall_s / dem_s;
  j["step_cost_ratio_exact_cpu"] = exact.cpu_s / dem_cpu_s;
  j["screen_speedup_cpu"] = exact.cpu_s / wb.cpu_s;
  j["same_result_with_and_without_screen"] = wb.hash == exact.hash && wb.events == exact.events;
  j["fe_models"] = models;
  j["break_events"] = wb.events;
  j["preparation_steps"] = prep_steps;
  return j;
}

}  // namespace talus::app
