#pragma once
// Failure of one element by the Hoek-Brown criterion for intact rock (METHOD.md section 6).
// Compression positive, sigma1 >= sigma3, Pa. Pure functions.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace talus::breakage {

struct HoekBrown {
  double sigma_c = 300e6;  // uniaxial compressive strength, Pa
  double m_b = 25.0;
  double s = 1.0;
  double a = 0.5;
};

enum class FailureMode { kNone, kTensile, kShear };
const char* to_string(FailureMode mode);

// Lower bound on every safety factor, so that the line-fit weights 1/SF stay finite.
inline constexpr double kSafetyFloor = 1e-3;

// Tensile strength sigma_t = -s sigma_c / m_b (negative: a tension), Pa.
inline double tensile_strength(const HoekBrown& hb) {
  return -hb.s * hb.sigma_c / hb.m_b;
}
// sigma1f = sigma3 + sigma_c (m_b sigma3 / sigma_c + s)^a for sigma3 > sigma_t; sigma3 at or below sigma_t
// returns sigma3 (the bracket is zero there).
inline double strength_sigma1(const HoekBrown& hb, double sigma3) {
  const double bracket = hb.m_b * sigma3 / hb.sigma_c + hb.s;
  if (bracket <= 0.0) return sigma3;
  // a = 0.5 is the intact-rock case of every reference run: sqrt is exact and much cheaper than pow.
  const double root = hb.a == 0.5 ? std::sqrt(bracket) : std::pow(bracket, hb.a);
  return sigma3 + hb.sigma_c * root;
}

struct ElementSafety {
  FailureMode mode = FailureMode::kNone;
  double sf = 0.0;  // +infinity when neither mode applies (an unstressed element); else >= kSafetyFloor
};
// SF_t = sigma_t / sigma3 when sigma3 < 0; SF_s = max(sigma1f, 0) / sigma1 when sigma1 > 0 and
// sigma3 > sigma_t. The smaller applicable one wins (tensile on a tie), floored at kSafetyFloor.
// Inline: it runs for every element of every particle at every check.
inline ElementSafety safety(const HoekBrown& hb, double sigma1, double sigma3) {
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

// Friction angle (rad) of the generalised criterion at normalised minor stress sigma3n = sigma3 / sigma_c
// (Hoek, Carranza-Torres & Corkum 2002).
double friction_angle(const HoekBrown& hb, double sigma3n);

// How the friction angle's sigma3n is taken: from the element's own sigma3 (max(sigma3, 0) / sigma_c,
// the default) or always zero (the unconfined value).
enum class FrictionStress { kElement, kZero };

// Crack traces in the element, as directions (rad from the x axis, modulo pi). Tensile: one, along sigma1.
// Shear: two, at theta1 +- (pi/4 - phi/2). Returns the number of directions written (0, 1 or 2).
int failure_directions(FailureMode mode, double theta1, double phi, std::array<double, 2>& out);

}  // namespace talus::breakage
