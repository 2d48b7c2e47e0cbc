#include "protocols/run.hpp"

#include <algorithm>

#include "protocols/biaxial.hpp"
#include "protocols/box.hpp"
#include "protocols/stepper.hpp"

namespace talus::protocols {

dem::World build_world(const Case& c) {
  const dem::Sample s = dem::generate_sample(c.sample);
  dem::Particles p = particles_from_sample(s, c.dem.density, c.dem.thickness);
  // Deposition gets a lid well above the loose sample; compression closes the box on the outline.
  const double top = c.test.kind == TestKind::kDeposition ? 1.5 * s.height : s.height;
  return dem::World(c.dem, std::move(p), make_box_walls(0.0, s.width, 0.0, top));
}

namespace {

RunOutcome run_deposition(const Case& c, dem::World& world, Observer& obs) {
  Stepper stepper(c);
  double peak = 0.0;
  while (world.step_count() < c.test.max_steps) {
    stepper.step(world, obs, 0.0);
    obs.on_step(world, {"deposition"});
    const double ke = world.stats().kinetic_energy;
    peak = std::max(peak, ke);
    if (obs.stop_requested()) return stepper.finish(world, "interrupted");
    if (world.step_count() >= c.test.min_steps && ke <= c.test.settle_ratio * peak) {
      return stepper.finish(world, "settled");
    }
  }
  return stepper.finish(world, "max_steps");
}

RunOutcome run_compression(const Case& c, dem::World& world, Observer& obs) {
  Stepper stepper(c);
  auto& walls = world.walls();
  if (c.test.confining_pressure > 0.0) {
    Compaction k;
    k.target_stress = c.test.confining_pressure;
    k.wall_speed = 5.0 * box_width(walls);  // 1/s times the box: a few thousand steps to close the voids
    k.servo_max_speed = 0.5 * k.wall_speed;
    k.max_steps = c.test.max_steps;
    if (c.test.compaction_friction >= 0.0) world.set_friction(c.test.compaction_friction);
    if (compact_box(world, k, [&]() {
          obs.on_step(world, {"compaction"});
          return !obs.stop_requested();
        }) < 0) {
      return stepper.finish(world, "interrupted");
    }
    world.set_friction(c.dem.contact.friction);
    // Oedometric loading from here: side and bottom walls fixed.
    for (auto& w : walls) {
      w.control = dem::WallControl::kVelocity;
      w.velocity = 0.0;
    }
  }
  const double h0 = box_height(walls);
  walls[kTop].velocity = c.test.strain_rate * h0;
  while (world.step_count() < c.test.max_steps) {
    stepper.step(world, obs, (h0 - box_height(walls)) / h0);
    update_box_lengths(walls);
    obs.on_step(world, {"compression", c.test.strain_rate});
    if (obs.stop_requested()) return stepper.finish(world, "interrupted");
    if ((h0 - box_height(walls)) / h0 >= c.test.axial_strain_max)
      return stepper.finish(world, "strain reached");
  }
  return stepper.finish(world, "max_steps");
}

}  // namespace

RunOutcome run_case(const Case& c, dem::World& world, Observer& obs) {
  switch (c.test.kind) {
    case TestKind::kDeposition:
      return run_deposition(c, world, obs);
    case TestKind::kCompression:
      return run_compression(c, world, obs);
    case TestKind::kBiaxial:
      return run_biaxial(c, world, obs);
  }
  return {};
}

}  // namespace talus::protocols
