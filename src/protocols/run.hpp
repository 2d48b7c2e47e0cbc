#pragma once
// Running a case: the protocol drives a DEM world through its stages and reports every step to an
// observer (which decides what to write; the protocols never touch files).
#include <string_view>

#include <vector>

#include "dem/world.hpp"
#include "protocols/case.hpp"
#include "protocols/crusher.hpp"

namespace talus::protocols {

class Observer {
 public:
  virtual ~Observer() = default;
  // Called after every step with the stage name (e.g. "deposition", "compression").
  virtual void on_step(const dem::World& world, std::string_view stage) = 0;
  // Called after a breakage check that split particles (before on_step of that step).
  virtual void on_breaks(const dem::World& /*world*/, const std::vector<BreakEvent>& /*events*/) {}
  // Polled every step: returning true stops the run (e.g. on a signal).
  virtual bool stop_requested() { return false; }
};

struct RunOutcome {
  bool completed = false;
  std::int64_t steps = 0;
  std::int64_t n_break_events = 0;
  std::int64_t n_vetoed_splits = 0;
  std::int64_t n_mesh_failures = 0;
  std::string stop_reason;  // "settled", "max_steps", "strain reached", "interrupted"
};

// Builds the world of a case: sample, walls and parameters. Exposed for tests and benchmarks.
dem::World build_world(const Case& c);

RunOutcome run_case(const Case& c, dem::World& world, Observer& obs);

}  // namespace talus::protocols
