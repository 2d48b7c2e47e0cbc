#pragma once
// Numerical health of a DEM state (issue: a run must stop, not produce nonsense): a non-finite value, a
// contact deeper than half the smaller particle, or a particle moving more than a quarter of its size
// in one step (the explicit scheme is then unstable or the contacts are about to be missed).
#include <cstdint>
#include <optional>
#include <string>

#include "dem/world.hpp"

namespace talus::dem {

struct HealthIssue {
  std::int64_t step = 0;
  std::string what;  // one line: what went wrong, which particles, the likely cause
};

// The first problem of the world's current state, if any. O(particles + contacts).
std::optional<HealthIssue> check_health(const World& w);

}  // namespace talus::dem
