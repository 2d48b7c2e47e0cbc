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

namespace talus::protocols {

class ScriptedTest {
 public:
  // Generates the sample of `c` (sample.*, the DEM and breakage settings; test.* is not used) in its box.
  explicit ScriptedTest(Case c);
  // `n` DEM steps; after each, the wall lengths follow the box, and the breakage check runs every
  // breakage.check_every steps while the check is on. Throws RunError when the numerical health check
  // fails (checked every 50 steps, as in the protocols).
  void step(std::int64_t n);
  // The breakage check on or off (on at the start when breakage.enabled; no effect otherwise).
  void set_breakage(bool on) { breakage_on_ = on; }
  bool breakage_on() const { return breakage_on_ && crusher_ != nullptr; }
  // The box's axial strain (compression positive) from its height at construction or at the last
  // reset_axial_strain(), the strain the breakage events record.
  double axial_strain() const;
  void reset_axial_strain();
  const Case& config() const { return case_; }
  dem::World& world() { return world_; }
  const dem::World& world() const { return world_; }
  // Every breakage event so far, in order.
  const std::vector<coupling::BreakEvent>& breaks() const { return breaks_; }

 private:
  Case case_;
  dem::World world_;
  std::unique_ptr<coupling::Crusher> crusher_;
  bool breakage_on_ = true;
  double h0_ = 0;  // m
  std::vector<coupling::BreakEvent> breaks_;
};

}  // namespace talus::protocols
