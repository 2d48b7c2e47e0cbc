#pragma once
// One DEM step of a protocol, with the breakage check when it is due, and the outcome of a run.
#include <memory>
#include <string>

#include "protocols/run.hpp"

namespace talus::protocols {

class Stepper {
 public:
  explicit Stepper(const Case& c) : c_(c) {
    if (c.breakage.enabled) crusher_ = std::make_unique<Crusher>(c.breakage);
  }
  // Turns the breakage check off or on (protocols leave it off while they prepare a sample).
  void set_breakage(bool on) { breakage_on_ = on; }
  void step(dem::World& world, Observer& obs, double axial_strain) {
    world.step();
    if (breakage_on_ && crusher_ && world.step_count() % c_.breakage.check_every == 0) {
      const std::vector<BreakEvent> events = crusher_->check(world, axial_strain);
      if (!events.empty()) {
        n_events_ += static_cast<std::int64_t>(events.size());
        obs.on_breaks(world, events);
      }
    }
  }
  // The outcome of a run that ended with `reason` ("interrupted" runs are not completed).
  RunOutcome finish(const dem::World& world, std::string reason) const {
    RunOutcome out;
    out.completed = reason != "interrupted";
    out.stop_reason = std::move(reason);
    out.steps = world.step_count();
    out.n_break_events = n_events_;
    out.n_vetoed_splits = crusher_ ? crusher_->n_vetoed() : 0;
    out.n_mesh_failures = crusher_ ? crusher_->n_mesh_failures() : 0;
    return out;
  }

 private:
  const Case& c_;
  std::unique_ptr<Crusher> crusher_;
  bool breakage_on_ = true;
  std::int64_t n_events_ = 0;
};

}  // namespace talus::protocols
