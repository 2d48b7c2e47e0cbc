#pragma once
// Numerical health of a DEM state (issue: a run must stop, not produce nonsense): a non-finite value, a
// contact deeper than half the smaller particle, or a particle moving more than a quarter of its size
// in one step (the explicit scheme is then unstable or the contacts are about to be missed).
// A contact with a kinematic boundary particle is judged by a looser depth limit, a whole particle size:
// boundary particles move with the affine field whatever their contact forces, and along the sides of a
// sheared sample neighbouring boundary particles close in on each other (by the axial strain), so a
// small fragment caught in a gap of the boundary is squeezed by imposed motion, not by an unstable
// time step (seen at 4 MPa with breakage: a 0.6 mm fragment at the comminution limit pinched 0.3 mm deep
// by two boundary particles while the integration was stable). Its depth still shows in
// max_overlap_ratio.
#include <cstdint>
#include <optional>
#include <string>

#include "dem/world.hpp"

namespace talus::dem {

struct HealthIssue {
  std::int64_t step = 0;
  std::string what;   // what went wrong and which particles
  std::string cause;  // the likely cause this state shows: the time step against kn and the masses
  // One line: what, then "; likely cause: " and the cause.
  std::string message() const { return what + "; likely cause: " + cause; }
};

// The first problem of the world's current state, if any. O(particles + contacts).
std::optional<HealthIssue> check_health(const World& w);

}  // namespace talus::dem
