#pragma once
// The overall percentage and ETA of a run's progress line, across all the stages of its protocol, as pure
// functions of what the observer measured (so that they are tested without running a case).
//
// How the estimate is formed:
//  - Each stage still to run gets a number of steps left. The current stage's comes from a measure that
//    moves steadily toward a target, extrapolated at the pace it moved over the last few seconds:
//      compaction   specific volume toward kDenseSpecificVolume (the walls close at a constant speed, so
//                   the volume falls linearly in steps; the servo's final settling is not predicted);
//      shear,       axial strain toward test.axial_strain_max (the boundary moves at a constant rate);
//      compression
//      deposition   log kinetic energy toward settle_ratio x its peak (it decays about exponentially),
//                   and at least test.min_steps;
//    the stages without such a measure, and those not started, get a prior:
//      relaxation   kRelaxationSteps (the protocol's minimum: a sample that left the compaction's servo in
//                   equilibrium needs no more);
//      confining    2 x test.hold_steps (reaching the target, then holding it for hold_steps);
//      shear,       the strain left over the strain per step, rate x dt (rate: test.strain_rate, or the
//      compression  rate of the target inertial number, which the observer computes as the protocol does).
//  - The percentage is of steps: the steps run over those run plus those left (capped at test.max_steps).
//  - The ETA is the steps left over the current rate (steps/s over the last few seconds). A stage with
//    breakage checks costs more per step than one without; while none has run yet, its steps are counted
//    at the current rate and the ETA is marked as a lower bound.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "protocols/case.hpp"

namespace talus::app {

// A compacted assembly of angular particles ends near this specific volume (the demo's frictionless
// compaction ends at 1.17-1.20, examples/crush_box.toml's with friction 0.5 at 1.21).
inline constexpr double kDenseSpecificVolume = 1.2;
// Steps the biaxial relaxation stage is expected to take (its minimum).
inline constexpr double kRelaxationSteps = 100;

// A measure of the current stage's progress: its value now, its target, and how much it moved per step
// over the last few seconds (0: not measured yet).
struct StageMeasure {
  double value = 0;
  double target = 0;
  double per_step = 0;
};

// Steps until the measure reaches its target at its recent pace: 0 when it is there; negative when it
// cannot be told (no pace yet, or moving away from the target: the caller knows whether it is past it).
double steps_to_target(const StageMeasure& m);

// What the observer measured of the run at one moment.
struct RunMeasurements {
  std::string_view stage;        // the current stage
  std::int64_t step = 0;         // steps run since the start of the run
  std::int64_t stage_steps = 0;  // steps run in the current stage (since the resume, after one)
  double dt = 0;                 // s
  double shear_rate = 0;         // 1/s: the loading stage's axial strain rate (measured or expected)
  double axial_strain = 0;       // of the loading stage so far (0 before it)
  StageMeasure measure;          // of the current stage (see the top of this file)
};

// One stage still to run, as the estimate sees it.
struct StageOutlook {
  std::string name;
  double steps_left = 0;
  bool known = true;  // false: nothing to estimate it from yet
  bool checks_breakage = false;
};

// The current stage and those after it, in order, for the case's protocol.
std::vector<StageOutlook> stage_outlook(const protocols::Case& c, const RunMeasurements& m);

struct ProgressEstimate {
  bool known = false;      // false: some stage cannot be estimated yet (no percentage, no ETA)
  double percent = 0;      // of the run's steps
  bool eta_known = false;  // false: no rate measured yet
  double eta_s = 0;
  bool eta_lower_bound = false;  // stages with breakage checks are still to come at an unmeasured rate
};

// `stages` as stage_outlook gives them (the current first), `rate` in steps/s (<= 0: not measured yet).
ProgressEstimate estimate_progress(std::int64_t step, std::span<const StageOutlook> stages, double rate,
                                   std::int64_t max_steps);

// One sample of the run's progress: the clock, the step, which stage it was in, and the stage's measure.
struct ProgressSample {
  double t = 0;  // s, on this process's clock
  std::int64_t step = 0;
  std::int64_t stage = 0;  // counts the stages the process saw
  double measure = 0;
};

// Steps per second over the samples (oldest first) of `stage` once there are two of them, else over them
// all (a stage that just began, whose cost per step may differ from the last one's); 0 with fewer than two.
// Only differences of steps enter it, so right after a resume it is the rate of the resumed run.
double current_rate(std::span<const ProgressSample> window, std::int64_t stage);

// A duration for a person: "42 s", "3 min 05 s", "2 h 07 min".
std::string format_duration(double seconds);

}  // namespace talus::app
