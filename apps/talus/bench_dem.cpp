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
  // Mass scaling to a 2 us step makes the (untimed) compaction short; the cost of a step does not
  // depend on the masses.
  c.dem.target_dt = 2e-6;
  dem::World world = protocols::build_world(c);
  auto& walls = world.walls();
  // Preparation: all four walls servo to 1 MPa until the assembly is dense (not timed).
  for (auto& w : walls) {
    w.control = dem::WallControl::kServo;
    w.target_stress = 1e6;
    w.max_speed = 1.0;
  }
  const int prep_steps = 10000;
  for (int s = 0; s < prep_steps; ++s) {
    world.step();
    protocols::update_box_lengths(walls);
  }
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
  return j;
}

}  // namespace talus::app
