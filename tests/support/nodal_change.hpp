#pragma once
// sum_k |f_k - f_ref,k| max_e b_ek for two boundary nodal force vectors of a body: the change every
// statics bound of the breakage screen must cover (shared by the screen's level tests).
#include <cmath>
#include <vector>

#include "screen/bounds.hpp"

namespace talus_test {

inline double solved_change(const talus::screen::Bounds& bounds, const std::vector<double>& f,
                            const std::vector<double>& ref) {
  const auto top = bounds.node_bounds();
  double b = 0.0;
  for (std::size_t k = 0; 2 * k < f.size(); ++k)
    b += std::hypot(f[2 * k] - ref[2 * k], f[2 * k + 1] - ref[2 * k + 1]) * top[k];
  return b;
}

}  // namespace talus_test
