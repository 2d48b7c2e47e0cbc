#pragma once
// Breakage factors of a grading (docs/method.md): Marsal's Bg, Hardin's Br, Einav's Br*, and the
// breakage percentage. Pure functions on plain data, no I/O.
//
// Hardin's and Einav's factors are areas between grading curves on a logarithmic size axis. The curves are
// known at their sieves only; between two sieves the percent passing is taken linear in log d (the
// straight segments of the usual semi-log plot) and the areas are integrated exactly on that interpolant
// (the trapezoid rule in log d, with the cut-offs inserted as extra nodes). Above the top sieve a curve
// is taken flat at its top value (100 % when the top sieve retains nothing, as on the default series).
#include <cstdint>
#include <span>

#include "analysis/grading.hpp"

namespace talus::analysis {

// Marsal's breakage factor, in percent: with W_k the percent retained on sieve k (and in the pan) of a
// curve, dW_k = W_k(initial) - W_k(current) and
//   Bg = sum_k max(dW_k, 0),
// over every sieve and the pan (the pan term only counts if fines were lost). Both curves must be on the
// same sieve series; throws std::invalid_argument otherwise.
double marsal_bg(const GradingCurve& initial, const GradingCurve& current);

// Hardin's relative breakage. With P(d) the percent passing and u = log10 d (Hardin's breakage potential
// b_p = log10(d / d_cut) per unit mass fraction), between the cut-off d_cut and the top sieve d_top:
//   Bp = integral_{d_cut}^{d_top} (100 - P_initial(d)) / 100 du          (breakage potential)
//   Bt = integral_{d_cut}^{d_top} (P_current(d) - P_initial(d)) / 100 du (total breakage)
//   Br = Bt / Bp   (0 when Bp <= 0)
// Bp and Bt are in decades (log10 units) x mass fraction. Hardin's cut-off is 0.074 mm (the No. 200
// sieve); here it is `lower_size_m`, by default (<= 0) the finest sieve, which on the default series is
// the comminution limit. A cut-off below the finest sieve is raised to it (the curves are not known
// there). Bt is the signed area, which equals the area between the curves when breakage only raises the
// passing curve (always so for fragments of a particle: no fragment is wider than its parent).
// Same sieve series required; throws std::invalid_argument otherwise.
struct HardinBreakage {
  double bp = 0;
  double bt = 0;
  double br = 0;
};
HardinBreakage hardin_br(const GradingCurve& initial, const GradingCurve& current, double lower_size_m = 0.0);

// Einav's relative breakage Br* with the fractal ultimate gradation
//   F_u(d) = 100 (d / d_M)^(3 - alpha)   (percent passing by mass, d <= d_M),
//   Bp = integral (F_u - P_initial) d(ln d),  B = integral (P_current - P_initial) d(ln d),
//   Br* = B / Bp   (0 when Bp <= 0),
// integrated from `lower_size_m` (default <= 0: the finest sieve, the comminution limit on the default
// series; raised to the finest sieve if below it) to d_M = `max_size_m` (default <= 0: the top sieve).
// Exponent convention in 2D: alpha is the 3D fractal dimension of the literature (Einav 2007; default
// 2.6), so that the exponent 3 - alpha (0.4) is the one measured on crushed rock. A 2D assembly read as a
// planar section of a 3D one has the section's fractal dimension alpha - 1 (the dimension of a section
// of a fractal set drops by one), and its area fraction passing is (d / d_M)^(2 - (alpha - 1)), the same
// exponent; masses here are area x t x density, so the 2D area fraction is the mass fraction. Pass
// alpha = alpha_2d + 1 to use a 2D fractal dimension instead.
// F_u is taken as a grading curve too, known at the sieves below d_M and at d_M, and read and integrated
// the same way as the measured curves (linear in log d between its points), so Br* is exactly 1 when the
// current curve is F_u at the sieves and d_M is the top sieve (the default), whatever the cut-off.
// Same sieve series required; throws std::invalid_argument otherwise, or unless alpha < 3.
struct EinavOptions {
  double alpha = 2.6;
  double lower_size_m = 0.0;
  double max_size_m = 0.0;
};
struct EinavBreakage {
  double bp = 0;  // percent x ln units
  double b = 0;
  double br = 0;
};
EinavBreakage einav_br(const GradingCurve& initial, const GradingCurve& current, const EinavOptions& o = {});

// The fractal ultimate gradation of Einav's Br*, percent passing at each size of `sieve_size_m`.
GradingCurve ultimate_gradation(std::span<const double> sieve_size_m, double d_max_m, double alpha = 2.6);

// Originals broken at least once: distinct origin_id of the particles with generation > 0.
std::int64_t count_broken_originals(std::span<const std::int64_t> origin_id, std::span<const int> generation);
// Breakage percentage (docs/method.md): originals broken at least once / initial count x 100 (0 if
// n_initial <= 0). Throws std::invalid_argument if the spans differ in length.
double breakage_percent(std::span<const std::int64_t> origin_id, std::span<const int> generation,
                        std::int64_t n_initial);

}  // namespace talus::analysis
