#pragma once
// A test scripted step by step by its caller (the Python module's talus.Simulation): a case's sample
// generated in its box of four walls (protocols/box.hpp: left, right, bottom, top), stepped by the DEM
// with the breakage check of the case when it is due, the walls driven as the caller sets them between
// steps. It runs no protocol of its own: compaction, loading paths and cycles are the caller's.
#include <cstdint>
#include <memory>
#include <vector>

#include "coupling/crusher.hpp"
#include "dem/world.hpp"
#include "protocols/case.hpp"
#include "protocols/state.hpp"
#include "protocols/stepper.hpp"

namespace talus::protocols {

class ScriptedTest {
 public:
  // Generates the sample of `c` (sample.*, the DEM and breakage settings; test.* is not used) in its box.
  explicit ScriptedTest(Case c);
  // The Stepper holds references to the case and the state: the test stays where it was made.
  ScriptedTest(const ScriptedTest&) = delete;
  ScriptedTest& operator=(const ScriptedTest&) = delete;
  // `n` DEM steps through the protocols' Stepper: the breakage check every breakage.check_every steps
  // while the check is on, the numerical health check every 50; after each step the wall lengths follow
  // the box. Throws RunError with the Stepper's message (and likely cause) when the health check fails.
  void step(std::int64_t n);
  // The breakage check on or off (on at the start when breakage.enabled; no effect otherwise).
  void set_breakage(bool on) { stepper_.set_breakage(on); }
  bool breakage_on() const { return state_.breakage_on && case_.breakage.enabled; }
  // The box's axial strain (compression positive) from its height at construction or at the last
  // reset_axial_strain(), the strain the breakage events record.
  double axial_strain() const;
  void reset_axial_strain();
  const Case& config() const { return case_; }
  dem::World& world() { return world_; }
  const dem::World& world() const { return world_; }
  // Every breakage event so far, in order.
  const std::vector<coupling::BreakEvent>& breaks() const { return breaks_.events; }

 private:
  // What the Stepper reports that the caller reads: the breakage events.
  struct BreakLog : Observer {
    std::vector<coupling::BreakEvent> events;
    void on_step(const dem::World&, const StepInfo&) override {}
    void on_breaks(const dem::World&, const std::vector<coupling::BreakEvent>& e) override {
      events.insert(events.end(), e.begin(), e.end());
    }
  };
  Case case_;
  dem::World world_;
  ProtocolState state_;
  Stepper stepper_;
  BreakLog breaks_;
  double h0_ = 0;  // m
};

}  // namespace talus::protocols
