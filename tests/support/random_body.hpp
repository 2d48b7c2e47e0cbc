#pragma once
// Test support: a convex particle like the DEM's (5-8 vertices at jittered angles on an ellipse, ~1 cm
// across), for the FE and breakage tests that need many different bodies.
#include <cmath>
#include <numbers>

#include "core/rng.hpp"
#include "geometry/polygon.hpp"

namespace talus_test {

inline talus::Polygon random_body(talus::Rng& rng) {
  const int n = rng.uniform_int(5, 8);
  const double aspect = rng.uniform(0.5, 1.0);
  talus::Polygon p;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * (i + rng.uniform(-0.3, 0.3)) / n;
    p.push_back({0.005 * std::cos(a), 0.005 * aspect * std::sin(a)});
  }
  return talus::make_ccw(p);
}

}  // namespace talus_test
