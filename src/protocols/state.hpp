#pragma once
// Everything a protocol carries from one step to the next besides the DEM world: with it and the world
// saved at the end of a step, a run continues exactly where it stopped (checkpoint and resume).
#include <cstdint>
#include <vector>

#include "core/fields.hpp"
#include "coupling/state.hpp"

namespace talus::protocols {

// compact_box's own state.
struct CompactionState {
  bool started = false;
  bool servo = false;          // the walls are servo-controlled (after the approach at constant speed)
  std::vector<double> smooth;  // wall stresses smoothed over ~500 steps, Pa
  std::int64_t steps = 0;
  bool converged = false;  // reached the target (rather than max_steps)
};

// Every field once, with its name, in the order checkpoints store them (io/binary.hpp).
template <MaybeConst<CompactionState> S, class F>
void fields(S& s, F&& f) {
  f("started", s.started);
  f("servo", s.servo);
  f("smooth", s.smooth);
  f("steps", s.steps);
  f("converged", s.converged);
}

struct ProtocolState {
  int stage = 0;                 // the protocol's stage index (see each protocol)
  std::int64_t stage_steps = 0;  // steps taken in the current stage
  CompactionState compaction;
  double peak_kinetic_energy = 0;  // deposition
  // Biaxial test.
  std::int64_t held = 0;  // confining: consecutive steps on target
  double learned_x = 0;   // the PI servos' learned boundary strain rates, 1/s
  double learned_y = 0;
  double h0 = 0;          // height at the start of the loading stage, m
  double shear_rate = 0;  // 1/s
  double inertial_number = -1;
  double max_rate = 0;      // servo cap, 1/s
  double axial_strain = 0;  // of the last step
  bool relaxation_converged = true;
  bool confining_converged = true;
  // The Stepper.
  bool breakage_on = true;
  std::int64_t n_break_events = 0;
  coupling::CrusherState crusher;
  // The steps of the breakage events of the last two avalanche windows, one entry per event
  // (failure_cause.hpp: note_breaks), for naming the likely cause of a failure.
  std::vector<std::int64_t> recent_break_steps;
};

// Every field once, with its name, in the order checkpoints store them (io/binary.hpp).
template <MaybeConst<ProtocolState> S, class F>
void fields(S& s, F&& f) {
  f("stage", s.stage);
  f("stage_steps", s.stage_steps);
  f("compaction", s.compaction);
  f("peak_kinetic_energy", s.peak_kinetic_energy);
  f("held", s.held);
  f("learned_x", s.learned_x);
  f("learned_y", s.learned_y);
  f("h0", s.h0);
  f("shear_rate", s.shear_rate);
  f("inertial_number", s.inertial_number);
  f("max_rate", s.max_rate);
  f("axial_strain", s.axial_strain);
  f("relaxation_converged", s.relaxation_converged);
  f("confining_converged", s.confining_converged);
  f("breakage_on", s.breakage_on);
  f("n_break_events", s.n_break_events);
  f("crusher", s.crusher);
  f("recent_break_steps", s.recent_break_steps);
}

}  // namespace talus::protocols
