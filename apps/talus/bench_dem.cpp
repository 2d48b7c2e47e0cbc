#include <omp.h>

#include <chrono>

#include "bench.hpp"
#include "protocols/box.hpp"
#include "protocols/run.hpp"

namespace talus::app {

nlohmann::ordered_json run_dem_dense_bench(int n_particles, int threads, int steps) {
  omp_set_num_threads(threads);
  protocols::Case c;
  c.sample.n_particles = n_particles;
  c.sample.seed = 42;
  c.test.kind = protocols::TestKind::kCompression;
  c.dem.local_damping = 0.7;
  // Mass scaling to a 10 us step makes the (untimed) compaction short; the cost of a step does not
  // depend on the masses.
  c.dem.target_dt = 1e-5;
  dem::World world = protocols::build_world(c);
  auto& walls = world.walls();
  // Preparation (not timed): isotropic compaction to 1 MPa. Wall speeds scale with the box so that the
  // preparation takes a similar number of steps at any size; a dynamic compaction is fine here, since
  // only the cost of the dense steps that follow is measured.
  protocols::Compaction k;
  k.target_stress = 1e6;
  k.wall_speed = 20.0 * protocols::box_width(walls);  // m/s
  k.servo_max_speed = 0.5 * k.wall_speed;
  k.tolerance = 0.05;
  k.max_unbalanced = 0.05;
  k.max_steps = 60000;
  // Frictionless compaction packs densely in few steps; the timed steps use the reference friction.
  world.set_friction(0.0);
  const std::int64_t prep_steps = protocols::compact_box(world, k);
  world.set_friction(c.dem.contact.friction);
  // Slow shear: the top wall moves in at a fixed speed, the lateral walls keep their servo.
  walls[protocols::kTop].control = dem::WallControl::kVelocity;
  walls[protocols::kTop].velocity = 0.01 * protocols::box_height(walls);
  walls[protocols::kBottom].control = dem::WallControl::kVelocity;
  walls[protocols::kBottom].velocity = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < steps; ++s) {
    world.step();
    protocols::update_box_lengths(walls);
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::ordered_json j;
  j["scenario"] = "dem-dense-" + std::to_string(n_particles);
  j["particles"] = n_particles;
  j["steps"] = steps;
  j["threads"] = threads;
  j["wall_s"] = wall_s;
  j["particle_steps_per_s"] = static_cast<double>(n_particles) * steps / wall_s;
  j["contacts_per_particle"] = static_cast<double>(world.contacts().size()) / n_particles;
  j["coordination_number"] = world.stats().coordination;
  j["preparation_steps"] = prep_steps;
  double mean_stress = 0.0;
  for (const auto& w : walls) mean_stress += 0.25 * dem::wall_stress(w, c.dem.thickness);
  j["wall_stress_mean_pa"] = mean_stress;
  j["unbalanced_force_ratio"] = world.stats().unbalanced_force_ratio;
  j["neighbour_list_builds"] = world.neighbour_list_builds();
  return j;
}

}  // namespace talus::app
