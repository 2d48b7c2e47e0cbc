#include "breakage/hoek_brown.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace talus::breakage {

const char* to_string(FailureMode mode) {
  switch (mode) {
    case FailureMode::kTensile:
      return "tensile";
    case FailureMode::kShear:
      return "shear";
    case FailureMode::kNone:
      break;
  }
  return "none";
}

double friction_angle(const HoekBrown& hb, double sigma3n) {
  const double a = hb.a;
  const double base = hb.s + hb.m_b * sigma3n;
  const double term = 6.0 * a * hb.m_b * std::pow(base, a - 1.0);
  return std::asin(term / (2.0 * (1.0 + a) * (2.0 + a) + term));
}

int failure_directions(FailureMode mode, double theta1, double phi, std::array<double, 2>& out) {
  if (mode == FailureMode::kTensile) {
    out[0] = theta1;  // the crack opens against sigma3 and runs along sigma1
    return 1;
  }
  if (mode == FailureMode::kShear) {
    const double half = 0.25 * std::numbers::pi - 0.5 * phi;
    out[0] = theta1 + half;
    out[1] = theta1 - half;
    return 2;
  }
  return 0;
}

}  // namespace talus::breakage
