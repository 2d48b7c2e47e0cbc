#pragma once
// Contacts on a body's boundary as the DEM gives them (a zone around a boundary point, the force), turned
// into the breakage analysis's contact loads: shared by the screen's tests.
#include <vector>

#include "breakage/analyse.hpp"
#include "fem/body_model.hpp"

namespace talus_test {

struct BoundaryContact {
  double s, half;     // arc position and half-width of the zone, m
  talus::Vec2 force;  // N
};

inline std::vector<talus::breakage::ContactLoad> loads_of(const talus::fem::BodyModel& m,
                                                          const std::vector<BoundaryContact>& cs) {
  std::vector<talus::breakage::ContactLoad> out;
  for (const BoundaryContact& c : cs) {
    const talus::Vec2 a = m.boundary().point(c.s - c.half), b = m.boundary().point(c.s + c.half);
    const talus::Vec2 inward =
        c.half > 0.0 ? talus::perp(talus::normalized(b - a)) : talus::perp(m.boundary().tangent(c.s));
    out.push_back({0.5 * (a + b) + 1e-6 * inward, c.force, a, b});
  }
  return out;
}

}  // namespace talus_test
