#include "protocols/run.hpp"

#include <algorithm>
#include <memory>

#include "protocols/box.hpp"

namespace talus::protocols {

dem::World build_world(const Case& c) {
  const dem::Sample s = dem::generate_sample(c.sample);
  dem::Particles p = particles_from_sample(s, c.dem.density, c.dem.thickness);
  // Deposition gets a lid well above the loose sample; compression closes the box on the outline.
  const double top = c.test.kind == TestKind::kDeposition ? 1.5 * s.height : s.height;
  return dem::World(c.dem, std::move(p), make_box_walls(0.0, s.width, 0.0, top));
}

namespace {

// Steps the world once and runs the breakage check when it is due.
class Stepper {
 public:
  explicit Stepper(const Case& c) : c_(c) {
    if (c.breakage.enabled) crusher_ = std::make_unique<Crusher>(c.breakage);
  }
  void step(dem::World& world, Observer& obs, double axial_strain) {
    world.step();
    if (crusher_ && world.step_count() % c_.breakage.check_every == 0) {
      const std::vector<BreakEvent> events = crusher_->check(world, axial_strain);
      if (!events.empty()) {
        n_events_ += static_cast<std::int64_t>(events.size());
        obs.on_breaks(world, events);
      }
    }
  }
  void fill(RunOutcome& out) const {
    out.n_break_events = n_events_;
    out.n_vetoed_splits = crusher_ ? crusher_->n_vetoed() : 0;
    out.n_mesh_failures = crusher_ ? crusher_->n_mesh_failures() : 0;
  }

 private:
  const Case& c_;
  std::unique_ptr<Crusher> crusher_;
  std::int64_t n_events_ = 0;
};

// The outcome of a run that ended with `reason` ("interrupted" runs are not completed).
RunOutcome finish(const dem::World& world, const Stepper& stepper, std::string reason) {
  RunOutcome out;
  out.completed = reason != "interrupted";
  out.stop_reason = std::move(reason);
  out.steps = world.step_count();
  stepper.fill(out);
  return out;
}

RunOutcome run_deposition(const Case& c, dem::World& world, Observer& obs) {
  Stepper stepper(c);
  double peak = 0.0;
  while (world.step_count() < c.test.max_steps) {
    stepper.step(world, obs, 0.0);
    obs.on_step(world, "deposition");
    const double ke = world.stats().kinetic_energy;
    peak = std::max(peak, ke);
    if (obs.stop_requested()) return finish(world, stepper, "interrupted");
    if (world.step_count() >= c.test.min_steps && ke <= c.test.settle_ratio * peak) {
      return finish(world, stepper, "settled");
    }
  }
  return finish(world, stepper, "max_steps");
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
    compact_box(world, k, [&]() { obs.on_step(world, "compaction"); });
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
    obs.on_step(world, "compression");
    if (obs.stop_requested()) return finish(world, stepper, "interrupted");
    if ((h0 - box_height(walls)) / h0 >= c.test.axial_strain_max)
      return finish(world, stepper, "strain reached");
  }
  return finish(world, stepper, "max_steps");
}

}  // namespace

RunOutcome run_case(const Case& c, dem::World& world, Observer& obs) {
  switch (c.test.kind) {
    case TestKind::kDeposition:
      return run_deposition(c, world, obs);
    case TestKind::kCompression:
      return run_compression(c, world, obs);
  }
  return {};
}

}  // namespace talus::protocols
