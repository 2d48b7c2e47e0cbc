#include "protocols/failure_cause.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace talus::protocols {

const char* to_string(FailureCause c) {
  switch (c) {
    case FailureCause::kNone:
      return "";
    case FailureCause::kTimeStep:
      return "time_step";
    case FailureCause::kBreakageAvalanche:
      return "breakage_avalanche";
    case FailureCause::kParticleLeftSpecimen:
      return "particle_left_specimen";
  }
  return "";
}

void note_breaks(std::vector<std::int64_t>& recent, std::int64_t step, std::int64_t n) {
  const auto old = std::upper_bound(recent.begin(), recent.end(), step - 2 * kAvalancheWindow);
  recent.erase(recent.begin(), old);
  recent.insert(recent.end(), static_cast<std::size_t>(n), step);
}

std::optional<Avalanche> detect_avalanche(std::span<const std::int64_t> recent, std::int64_t now) {
  // Events at steps in (now - W, now] are recent, in (now - 2W, now - W] before.
  auto after = [&](std::int64_t s) { return std::upper_bound(recent.begin(), recent.end(), s); };
  const auto end = after(now);
  const auto split = after(now - kAvalancheWindow);
  Avalanche a;
  a.recent = end - split;
  a.before = split - after(now - 2 * kAvalancheWindow);
  if (a.recent >= kAvalancheMinEvents && a.recent >= kAvalancheRise * a.before) return a;
  return std::nullopt;
}

std::string avalanche_cause(const Avalanche& a) {
  return fmt::format(
      "a breakage avalanche ({} breakage events in the last {} steps against {} in the {} before: fragments "
      "breaking on the loads they inherited), not the time step (raise breakage.fragment_settle_steps or "
      "breakage.min_fragment_size, or load more slowly: a lower test.inertial_number or test.strain_rate)",
      a.recent, kAvalancheWindow, a.before, kAvalancheWindow);
}

}  // namespace talus::protocols
