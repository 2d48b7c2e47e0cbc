#pragma once
// Failure of one element by the Hoek-Brown criterion for intact rock (docs/fem.md).
// Compression positive, sigma1 >= sigma3, Pa. Pure functions. safety() is the one evaluation of the
// criterion: the analysis calls it for every element of every check (decide.cpp, in a vectorised loop),
// and the single-element form below is the same kernel with strength factor 1.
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

// Lower bound on every reported safety factor (the line fit bounds its weights further: weight_floor).
inline constexpr double kSafetyFloor = 1e-3;

// Tensile strength sigma_t = -s sigma_c / m_b (negative: a tension), Pa.
inline double tensile_strength(const HoekBrown& hb) {
  return -hb.s * hb.sigma_c / hb.m_b;
}

// The criterion in one element of strength factor f (1 outside weak zones): sigma_c' = f sigma_c and
// sigma_t' = f sigma_t, with the rock's m_b and s. The bracket m_b sigma3 / sigma_c' + s is evaluated as
// (m_b / sigma_c) sigma3 (1 / f): the rock's quotient and the element's reciprocal factor are formed once,
// so an element costs no division for it.
struct ElementStrength {
  double sigma_c = 0.0;          // f sigma_c, Pa
  double sigma_t = 0.0;          // f sigma_t, Pa (< 0)
  double m_b = 0.0;              // the rock's m_b
  double s = 0.0;                // the rock's s
  double m_b_per_sigma_c = 0.0;  // m_b / sigma_c of the rock, 1/Pa
  double inv_f = 1.0;            // 1 / f
};
inline ElementStrength element_strength(const HoekBrown& rock, double f, double inv_f) {
  return {rock.sigma_c * f, tensile_strength(rock) * f, rock.m_b, rock.s, rock.m_b / rock.sigma_c, inv_f};
}

// The bracket's power x^a (x >= 0). a = 0.5, the intact rock of every reference run, is the square root:
// exact, one instruction, and an element loop over it vectorises; any other a takes std::pow.
struct SquareRoot {
  double operator()(double x) const { return std::sqrt(x); }
};
struct Power {
  double a;
  double operator()(double x) const { return std::pow(x, a); }
};

// sigma1f = sigma3 + sigma_c' (m_b sigma3 / sigma_c' + s)^a. Where the bracket is <= 0 (sigma3 at or below
// sigma_t') the power is taken as 0 and sigma1f = sigma3.
template <class Root>
inline double strength_sigma1(const ElementStrength& k, double sigma3, Root root) {
  const double bracket = k.m_b_per_sigma_c * sigma3 * k.inv_f + k.s;
  return bracket <= 0.0 ? sigma3 : sigma3 + k.sigma_c * root(bracket > 0.0 ? bracket : 0.0);
}

struct ElementSafety {
  FailureMode mode = FailureMode::kNone;
  double sf = 0.0;  // +infinity when neither mode applies (an unstressed element); else >= kSafetyFloor
};

// The safety of an element with principal stresses sigma1 >= sigma3 (Pa, compression positive):
//   tension, where sigma3 < 0:                        SF_t = sigma_t' / sigma3
//   shear, where sigma1 > 0 and sigma3 > sigma_t':     SF_s = max(sigma1f(sigma3), 0) / sigma1
// (just above sigma_t' sigma1f is negative: the element has failed, SF_s = 0). The smaller applicable one
// is the element's safety factor and its mode (tension on a tie), floored at kSafetyFloor; +inf and kNone
// when neither applies. Both factors are formed and then selected, without a branch, so that a loop over
// the elements vectorises (the divisions of the unused one are harmless: floating-point exceptions are not
// trapped). SF_s is rounded to the absolute precision of 1 + SF_s, as (SF_s + 1) - 1: a change of at most
// half an ulp of 1 + SF_s, and part of the arithmetic every Talus result is reproduced with.
template <class Root>
inline ElementSafety safety(const ElementStrength& k, double sigma1, double sigma3, Root root) {
  constexpr double kNotApplicable = std::numeric_limits<double>::infinity();
  const double sf_t = sigma3 < 0.0 ? k.sigma_t / sigma3 : kNotApplicable;
  const double s1f = strength_sigma1(k, sigma3, root);
  const double sf_s = sigma1 > 0.0 && sigma3 > k.sigma_t ? (s1f > 0.0 ? s1f : 0.0) / sigma1 : kNotApplicable;
  const bool shear = sf_s < sf_t;
  const double sf = shear ? (sf_s + 1.0) - 1.0 : sf_t;
  const bool none = sf == kNotApplicable;
  return {none    ? FailureMode::kNone
          : shear ? FailureMode::kShear
                  : FailureMode::kTensile,
          none ? sf : std::max(sf, kSafetyFloor)};
}

// The kernel for an element of the rock itself (strength factor 1), with the rock's exponent.
inline ElementSafety safety(const HoekBrown& rock, double sigma1, double sigma3) {
  const ElementStrength k = element_strength(rock, 1.0, 1.0);
  return rock.a == 0.5 ? safety(k, sigma1, sigma3, SquareRoot{}) : safety(k, sigma1, sigma3, Power{rock.a});
}
inline double strength_sigma1(const HoekBrown& rock, double sigma3) {
  const ElementStrength k = element_strength(rock, 1.0, 1.0);
  return rock.a == 0.5 ? strength_sigma1(k, sigma3, SquareRoot{}) : strength_sigma1(k, sigma3, Power{rock.a});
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
