#pragma once
// The likely cause of a run the numerical health check stops (issue: an avalanche of fragments breaking
// on the loads they inherited blows a run up as surely as a time step too large, and the knobs that help
// differ). The Stepper keeps the steps of the recent breakage events; when the check fails, a sharp rise
// of them names breakage as the cause instead of the time step.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace talus::protocols {

// What stopped a failed run (summary.json `failure_cause`).
enum class FailureCause {
  kNone,                  // the run did not fail
  kTimeStep,              // the health check, with no breakage avalanche: the time step against kn and masses
  kBreakageAvalanche,     // the health check, right after a sharp rise of the breakage events
  kParticleLeftSpecimen,  // a protocol's own check: a particle outside the specimen
};
const char* to_string(FailureCause c);  // "", "time_step", "breakage_avalanche", "particle_left_specimen"

// Steps: the recent window the events are counted over, and the one before it that they are compared with
// (about 30 contact periods at the mass floor: long enough to hold a cascade of fragments breaking a few
// periods after their birth, short against the thousands of steps between an assembly's ordinary breaks).
inline constexpr std::int64_t kAvalancheWindow = 1000;
// An avalanche: at least this many events in the recent window, and at least kAvalancheRise times as many
// as in the window before (a run at a steady breakage rate never meets both).
inline constexpr std::int64_t kAvalancheMinEvents = 20;
inline constexpr std::int64_t kAvalancheRise = 3;

// Records `n` breakage events at `step` in `recent` (ascending steps, one entry per event), dropping those
// older than the two windows.
void note_breaks(std::vector<std::int64_t>& recent, std::int64_t step, std::int64_t n);

struct Avalanche {
  std::int64_t recent = 0;  // events in the last kAvalancheWindow steps, up to `now`
  std::int64_t before = 0;  // in the kAvalancheWindow steps before those
};

// The avalanche that `recent` (as note_breaks keeps it) shows at step `now`, if any.
std::optional<Avalanche> detect_avalanche(std::span<const std::int64_t> recent, std::int64_t now);

// The "likely cause" text of a failure in an avalanche, with the knobs that help.
std::string avalanche_cause(const Avalanche& a);

}  // namespace talus::protocols
