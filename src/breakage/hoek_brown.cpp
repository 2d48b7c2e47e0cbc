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

double tensile_strength(const HoekBrown& hb) {
  return -hb.s * hb.sigma_c / hb.m_b;
}

double strength_sigma1(const HoekBrown& hb, double sigma3) {
  const double bracket = hb.m_b * sigma3 / hb.sigma_c + hb.s;
  if (bracket <= 0.0) return sigma3;
  // a = 0.5 is the intact-rock case of every reference run: sqrt is exact and much cheaper than pow.
  const double root = hb.a == 0.5 ? std::sqrt(bracket) : std::pow(bracket, hb.a);
  return sigma3 + hb.sigma_c * root;
}

ElementSafety safety(const HoekBrown& hb, double sigma1, double sigma3) {
  const double st = tensile_strength(hb);
  ElementSafety out{FailureMode::kNone, std::numeric_limits<double>::infinity()};
  if (sigma3 < 0.0) out = {FailureMode::kTensile, st / sigma3};
  if (sigma1 > 0.0 && sigma3 > st) {
    // Just above sigma_t the strength sigma1f can be negative: the element has failed, SF = 0 -> floor.
    const double sf = std::max(strength_sigma1(hb, sigma3), 0.0) / sigma1;
    if (sf < out.sf) out = {FailureMode::kShear, sf};
  }
  if (out.mode != FailureMode::kNone) out.sf = std::max(out.sf, kSafetyFloor);
  return out;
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
