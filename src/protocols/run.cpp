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

// Deposition, one stage: steps until the kinetic energy has fallen by settle_ratio from its peak (after
// min_steps), or max_steps.
RunOutcome run_deposition(const Case& c, dem::World& world, Observer& obs, ProtocolState& st) {
  Stepper stepper(c, st);
  while (world.step_count() < c.test.max_steps) {
    const double ke = world.stats().kinetic_energy;
    if (world.step_count() >= c.test.min_steps && world.step_count() > 0 &&
        ke <= c.test.settle_ratio * st.peak_kinetic_energy) {
      return stepper.finish(world, "settled");
    }
    stepper.step(world, obs, 0.0);
    st.peak_kinetic_energy = std::max(st.peak_kinetic_energy, world.stats().kinetic_energy);
    if (!stepper.report(world, obs, {"deposition"})) return stepper.finish(world, "interrupted");
  }
  return stepper.finish(world, "max_steps");
}

// Compression, stages 0 (isotropic compaction by the four walls, if a confining pressure is given) and
// 1 (the top wall moves down at strain_rate with the other walls fixed).
RunOutcome run_compression(const Case& c, dem::World& world, Observer& obs, ProtocolState& st) {
  Stepper stepper(c, st);
  auto& walls = world.walls();
  if (st.stage == 0 && c.test.confining_pressure > 0.0) {
    Compaction k;
    k.target_stress = c.test.confining_pressure;
    k.wall_speed = 5.0 * box_width(walls);  // 1/s times the box: a few thousand steps to close the voids
    k.servo_max_speed = 0.5 * k.wall_speed;
    k.max_steps = c.test.max_steps;
    if (!st.compaction.started && c.test.compaction_friction >= 0.0)
      world.set_friction(c.test.compaction_friction);
    if (!compact_box(world, k, st.compaction, [&]() { return stepper.report(world, obs, {"compaction"}); }))
      return stepper.finish(world, "interrupted");
  }
  if (st.stage == 0) {
    world.set_friction(c.dem.contact.friction);
    // Oedometric loading from here: side and bottom walls fixed, the top wall moving down.
    for (auto& w : walls) {
      w.control = dem::WallControl::kVelocity;
      w.velocity = 0.0;
    }
    st.h0 = box_height(walls);
    walls[kTop].velocity = c.test.strain_rate * st.h0;
    stepper.next_stage();
  }
  while (world.step_count() < c.test.max_steps) {
    if ((st.h0 - box_height(walls)) / st.h0 >= c.test.axial_strain_max)
      return stepper.finish(world, "strain reached");
    stepper.step(world, obs, (st.h0 - box_height(walls)) / st.h0);
    update_box_lengths(walls);
    if (!stepper.report(world, obs, {"compression", c.test.strain_rate}))
      return stepper.finish(world, "interrupted");
  }
  return stepper.finish(world, "max_steps");
}

}  // namespace

RunOutcome run_case(const Case& c, dem::World& world, Observer& obs, const ProtocolState* resume) {
  ProtocolState st = resume ? *resume : ProtocolState{};
  switch (c.test.kind) {
    case TestKind::kDeposition:
      return run_deposition(c, world, obs, st);
    case TestKind::kCompression:
      return run_compression(c, world, obs, st);
    case TestKind::kBiaxial:
      return run_biaxial(c, world, obs, st);
  }
  return {};
}

}  // namespace talus::protocols
