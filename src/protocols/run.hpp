#pragma once
// Running a case: the protocol drives a DEM world through its stages and reports every step to an
// observer (which decides what to write; the protocols never touch files).
#include <string_view>

#include <vector>

#include "coupling/crusher.hpp"
#include "dem/world.hpp"
#include "protocols/case.hpp"
#include "protocols/failure_cause.hpp"
#include "protocols/state.hpp"

namespace talus::protocols {

// What a breakage check reports to the observer (coupling/crusher.hpp).
using BreakEvent = coupling::BreakEvent;

// What a protocol tells its observer after each step.
struct StepInfo {
  std::string_view stage;       // e.g. "deposition", "compression", "confining", "shear"
  double axial_rate = 0;        // engineering axial strain rate imposed in this stage, 1/s (0: none)
  double inertial_number = -1;  // of the imposed axial rate at the confining pressure (< 0: not defined)
  double axial_strain = -1;     // of the loading stage after this step (< 0: not measured by the protocol)
};

class Observer {
 public:
  virtual ~Observer() = default;
  // Called after every step, and once more before the first step of a stage whose strains are measured
  // from its initial state (the shear stage of the biaxial test).
  virtual void on_step(const dem::World& world, const StepInfo& info) = 0;
  // Called after a breakage check that split particles (before on_step of that step).
  virtual void on_breaks(const dem::World& /*world*/, const std::vector<BreakEvent>& /*events*/) {}
  // Called at the end of a step when `output.checkpoint_every` makes one due, with the protocol's state:
  // run_case(c, world restored, obs, &state) continues the run exactly from there.
  virtual void on_checkpoint(const dem::World& /*world*/, const ProtocolState& /*state*/) {}
  // Polled every step: returning true stops the run (e.g. on a signal).
  virtual bool stop_requested() { return false; }
};

struct RunOutcome {
  bool completed = false;
  bool failed = false;  // stopped by the numerical health check or a protocol's check; stop_reason says why
  FailureCause failure_cause = FailureCause::kNone;
  std::int64_t steps = 0;
  std::int64_t n_break_events = 0;
  std::int64_t n_vetoed_splits = 0;
  std::int64_t n_mesh_failures = 0;
  std::string stop_reason;  // "settled", "max_steps", "strain reached", "interrupted"
  // Protocol figures for summary.json (biaxial: whether the preparation stages met their targets).
  bool compaction_converged = true;
  bool relaxation_converged = true;
  bool confining_converged = true;
  std::int64_t n_boundary_particles = 0;
};

// Builds the world of a case: sample, walls and parameters. Exposed for tests and benchmarks.
dem::World build_world(const Case& c);

// Runs a case from its start, or, with `resume`, from the state of a checkpoint (the world restored to
// the same step).
RunOutcome run_case(const Case& c, dem::World& world, Observer& obs, const ProtocolState* resume = nullptr);

}  // namespace talus::protocols
