#pragma once
// One DEM step of a protocol, with the breakage check when it is due, and the outcome of a run. The
// Stepper keeps its counters in the protocol's state, so that a checkpoint holds them.
#include <memory>
#include <string>

#include "dem/health.hpp"
#include "protocols/failure_cause.hpp"
#include "protocols/run.hpp"
#include "protocols/state.hpp"

namespace talus::protocols {

class Stepper {
 public:
  // `st` is the run's state (fresh, or restored from a checkpoint) and must outlive the Stepper.
  Stepper(const Case& c, ProtocolState& st) : c_(c), st_(st) {
    if (c.breakage.enabled) {
      crusher_ = std::make_unique<coupling::Crusher>(c.breakage);
      crusher_->load(st.crusher);
    }
  }
  // Turns the breakage check off or on (protocols leave it off while they prepare a sample).
  void set_breakage(bool on) { st_.breakage_on = on; }
  void step(dem::World& world, Observer& obs, double axial_strain) {
    world.step();
    ++st_.stage_steps;
    if (st_.breakage_on && crusher_ && world.step_count() % c_.breakage.check_every == 0) {
      const std::vector<BreakEvent> events = crusher_->check(world, axial_strain);
      if (!events.empty()) {
        st_.n_break_events += static_cast<std::int64_t>(events.size());
        note_breaks(st_.recent_break_steps, world.step_count(), static_cast<std::int64_t>(events.size()));
        obs.on_breaks(world, events);
      }
    }
  }
  // Reports the step to the observer, checks the numerical health every kHealthEvery steps, hands the
  // observer a checkpoint when one is due or the run is asked to stop (at the end of the step, with the
  // state complete), and says whether the run may go on. A failed health check stops the run without a
  // checkpoint: the last one written is the last good state. Its message names a breakage avalanche as
  // the likely cause when the recent breakage events show one, else the cause the state shows.
  bool report(const dem::World& world, Observer& obs, const StepInfo& info) {
    obs.on_step(world, info);
    if (!failure_.empty()) return false;
    if (world.step_count() % kHealthEvery == 0) {
      if (auto issue = dem::check_health(world)) {
        const auto avalanche = detect_avalanche(st_.recent_break_steps, world.step_count());
        failure_ = "step " + std::to_string(issue->step) + ": " + issue->what +
                   "; likely cause: " + (avalanche ? avalanche_cause(*avalanche) : issue->cause);
        cause_ = avalanche ? FailureCause::kBreakageAvalanche : FailureCause::kTimeStep;
        return false;
      }
    }
    const bool stop = obs.stop_requested();
    const std::int64_t every = c_.output.checkpoint_every;
    if (stop || (every > 0 && world.step_count() % every == 0)) {
      if (crusher_) st_.crusher = crusher_->save();
      obs.on_checkpoint(world, st_);
    }
    return !stop;
  }
  // Ends the run as failed for `why` (a protocol's own check, e.g. a particle that left the specimen):
  // the next report() stops it, and finish() reports it as the health check's failures are.
  void fail(std::string why, FailureCause cause) {
    failure_ = std::move(why);
    cause_ = cause;
  }
  // Starts the next stage of the protocol.
  void next_stage() {
    ++st_.stage;
    st_.stage_steps = 0;
  }
  // The outcome of a run that ended with `reason` ("interrupted" runs are not completed).
  // A failed health check overrides `reason`.
  RunOutcome finish(const dem::World& world, std::string reason) const {
    RunOutcome out;
    out.failed = !failure_.empty();
    out.completed = !out.failed && reason != "interrupted";
    out.stop_reason = out.failed ? failure_ : std::move(reason);
    out.failure_cause = out.failed ? cause_ : FailureCause::kNone;
    out.steps = world.step_count();
    out.n_break_events = st_.n_break_events;
    out.n_vetoed_splits = crusher_ ? crusher_->n_vetoed() : 0;
    out.n_mesh_failures = crusher_ ? crusher_->n_mesh_failures() : 0;
    out.compaction_converged = st_.compaction.converged || !st_.compaction.started;
    out.relaxation_converged = st_.relaxation_converged;
    out.confining_converged = st_.confining_converged;
    return out;
  }

 private:
  static constexpr std::int64_t kHealthEvery = 50;  // steps: a blow-up grows over far more steps than this
  const Case& c_;
  ProtocolState& st_;
  std::string failure_;
  FailureCause cause_ = FailureCause::kNone;
  std::unique_ptr<coupling::Crusher> crusher_;
};

}  // namespace talus::protocols
