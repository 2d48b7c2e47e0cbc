// Marsal's Bg, Hardin's Br, Einav's Br* and the breakage percentage against hand calculation.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "analysis/breakage_factors.hpp"

using namespace talus::analysis;

namespace {

// Sieves 1, 2, 4, 8 mm: one octave apart, so on a log2 axis the nodes are 1 apart and each trapezoid is
// the mean of its two ends (x log10 2 to get Hardin's decades, x ln 2 for Einav's natural-log areas).
// Initial P0 = 0, 0, 20, 100 %; current P1 = 5, 10, 35, 100 %.
GradingCurve initial_curve() {
  return {{1e-3, 2e-3, 4e-3, 8e-3}, {0, 0, 20, 100}};
}
GradingCurve current_curve() {
  return {{1e-3, 2e-3, 4e-3, 8e-3}, {5, 10, 35, 100}};
}

}  // namespace

TEST(Marsal, HandCurves) {
  // Retained % (pan, 1, 2, 4, 8 mm): initial 0, 0, 20, 80, 0; current 5, 5, 25, 65, 0.
  // dW = initial - current: -5, -5, -5, +15, 0, so Bg = 15.
  EXPECT_NEAR(marsal_bg(initial_curve(), current_curve()), 15.0, 1e-12);
}

TEST(Marsal, IdenticalCurvesGiveZero) {
  EXPECT_EQ(marsal_bg(initial_curve(), initial_curve()), 0.0);
  EXPECT_EQ(marsal_bg(current_curve(), current_curve()), 0.0);
}

TEST(Marsal, DifferentSeriesAreRejected) {
  GradingCurve other = current_curve();
  other.sieve_size_m[3] = 9e-3;
  EXPECT_THROW(marsal_bg(initial_curve(), other), std::invalid_argument);
  GradingCurve bad = current_curve();
  bad.percent_passing.pop_back();
  EXPECT_THROW(marsal_bg(initial_curve(), bad), std::invalid_argument);
}

TEST(Hardin, HandCurvesFromTheFinestSieve) {
  // Cut-off = finest sieve (1 mm), top 8 mm. Per octave, (100 - P0) / 100 at the nodes: 1, 1, 0.8, 0:
  //   Bp = (1 + 1)/2 + (1 + 0.8)/2 + (0.8 + 0)/2 = 1 + 0.9 + 0.4 = 2.3 octaves = 2.3 log10 2 decades.
  // (P1 - P0) / 100: 0.05, 0.10, 0.15, 0:
  //   Bt = 0.075 + 0.125 + 0.075 = 0.275 octaves = 0.275 log10 2 decades.
  //   Br = 0.275 / 2.3 = 11 / 92.
  const HardinBreakage h = hardin_br(initial_curve(), current_curve());
  EXPECT_NEAR(h.bp, 2.3 * std::log10(2.0), 1e-12);
  EXPECT_NEAR(h.bt, 0.275 * std::log10(2.0), 1e-12);
  EXPECT_NEAR(h.br, 11.0 / 92.0, 1e-12);
  // An explicit cut-off at the finest sieve or below it is the same.
  EXPECT_NEAR(hardin_br(initial_curve(), current_curve(), 1e-3).br, 11.0 / 92.0, 1e-12);
  EXPECT_NEAR(hardin_br(initial_curve(), current_curve(), 0.1e-3).br, 11.0 / 92.0, 1e-12);
}

TEST(Hardin, CutOffBetweenSieves) {
  // Cut-off 2 sqrt 2 mm: half an octave above 2 mm. Linear in log d: P0 = 10, P1 = 22.5 there.
  //   Bp = 0.5 (0.9 + 0.8)/2 + (0.8 + 0)/2 = 0.425 + 0.4 = 0.825 octaves;
  //   Bt = 0.5 (0.125 + 0.15)/2 + (0.15 + 0)/2 = 0.06875 + 0.075 = 0.14375 octaves;
  //   Br = 0.14375 / 0.825 = 23 / 132.
  const HardinBreakage h = hardin_br(initial_curve(), current_curve(), 2e-3 * std::sqrt(2.0));
  EXPECT_NEAR(h.bp, 0.825 * std::log10(2.0), 1e-12);
  EXPECT_NEAR(h.bt, 0.14375 * std::log10(2.0), 1e-12);
  EXPECT_NEAR(h.br, 23.0 / 132.0, 1e-12);
  // A cut-off at 2 mm: Bp = 0.9 + 0.4 = 1.3, Bt = 0.125 + 0.075 = 0.2, Br = 2 / 13.
  EXPECT_NEAR(hardin_br(initial_curve(), current_curve(), 2e-3).br, 2.0 / 13.0, 1e-12);
}

TEST(Hardin, IdenticalCurvesGiveZeroAndFullCrushingGivesOne) {
  EXPECT_EQ(hardin_br(initial_curve(), initial_curve()).br, 0.0);
  // Everything finer than the cut-off: P = 100 everywhere above it, Bt = Bp.
  const GradingCurve dust{{1e-3, 2e-3, 4e-3, 8e-3}, {100, 100, 100, 100}};
  EXPECT_NEAR(hardin_br(initial_curve(), dust).br, 1.0, 1e-12);
}

TEST(Einav, HandCurvesWithAlphaTwo) {
  // alpha = 2: F_u = 100 d / 8 mm = 12.5, 25, 50, 100 at 1, 2, 4, 8 mm (d_M = top sieve).
  // F_u - P0 = 12.5, 25, 30, 0: Bp = (12.5 + 25)/2 + (25 + 30)/2 + 30/2 = 18.75 + 27.5 + 15 = 61.25 octaves.
  // P1 - P0 = 5, 10, 15, 0:     B = 7.5 + 12.5 + 7.5 = 27.5 octaves.
  // Br* = 27.5 / 61.25 = 22 / 49. (Octaves x ln 2 = the natural-log areas returned.)
  EinavOptions o;
  o.alpha = 2.0;
  const EinavBreakage e = einav_br(initial_curve(), current_curve(), o);
  EXPECT_NEAR(e.bp, 61.25 * std::log(2.0), 1e-10);
  EXPECT_NEAR(e.b, 27.5 * std::log(2.0), 1e-10);
  EXPECT_NEAR(e.br, 22.0 / 49.0, 1e-12);
}

TEST(Einav, HandCurvesWithTheDefaultAlpha) {
  // alpha = 2.6: F_u = 100 2^(-0.4 k) with k = 3, 2, 1, 0 octaves below 8 mm:
  // 43.528, 57.435, 75.786, 100. F_u - P0 = u1, u2, u3 - 20, 0;
  //   Bp = (u1 + u2)/2 + (u2 + u3 - 20)/2 + (u3 - 20)/2 = 134.984 octaves; B = 27.5 octaves as above;
  //   Br* = 27.5 / 134.984 = 0.20373.
  const double u1 = 100.0 * std::pow(2.0, -1.2);
  const double u2 = 100.0 * std::pow(2.0, -0.8);
  const double u3 = 100.0 * std::pow(2.0, -0.4);
  const double bp = 0.5 * (u1 + u2) + 0.5 * (u2 + u3 - 20.0) + 0.5 * (u3 - 20.0);
  EXPECT_NEAR(bp, 134.984, 1e-3);
  const EinavBreakage e = einav_br(initial_curve(), current_curve());
  EXPECT_NEAR(e.br, 27.5 / bp, 1e-12);
  EXPECT_NEAR(e.br, 0.20373, 1e-5);
}

TEST(Einav, UltimateCurveGivesOneAndIdenticalGivesZero) {
  const GradingCurve c0 = initial_curve();
  const GradingCurve ult = ultimate_gradation(c0.sieve_size_m, 8e-3);
  EXPECT_NEAR(ult.percent_passing[0], 100.0 * std::pow(1.0 / 8.0, 0.4), 1e-12);
  EXPECT_EQ(ult.percent_passing[3], 100.0);
  EXPECT_NEAR(einav_br(c0, ult).br, 1.0, 1e-12);
  EXPECT_EQ(einav_br(c0, c0).br, 0.0);
  // Another exponent and a cut-off between sieves (1.5 mm): F_u is read with the same interpolation,
  // still exactly 1.
  EinavOptions o;
  o.alpha = 2.5;
  o.lower_size_m = 1.5e-3;
  EXPECT_NEAR(einav_br(c0, ultimate_gradation(c0.sieve_size_m, 8e-3, 2.5), o).br, 1.0, 1e-12);
  // d_M = 10 mm above the top sieve: the current curve (F_u at the sieves) stays flat above 8 mm while
  // F_u rises to 100 % at 10 mm, so it falls short of the ultimate gradation.
  o.max_size_m = 10e-3;
  const double br = einav_br(c0, ultimate_gradation(c0.sieve_size_m, 10e-3, 2.5), o).br;
  EXPECT_GT(br, 0.5);
  EXPECT_LT(br, 1.0);
  o.alpha = 3.0;
  EXPECT_THROW(einav_br(c0, ult, o), std::invalid_argument);
}

TEST(BreakagePercent, OriginalsBrokenAtLeastOnce) {
  // 5 originals (ids 0..4). Now: originals 0, 2, 4 intact; 1 split into two fragments (generation 1);
  // 3 split twice (one fragment of generation 1, two of generation 2). Broken originals: {1, 3}: 40 %.
  const std::vector<std::int64_t> origin{0, 2, 4, 1, 1, 3, 3, 3};
  const std::vector<int> generation{0, 0, 0, 1, 1, 1, 2, 2};
  EXPECT_EQ(count_broken_originals(origin, generation), 2);
  EXPECT_DOUBLE_EQ(breakage_percent(origin, generation, 5), 40.0);
  EXPECT_EQ(breakage_percent(origin, generation, 0), 0.0);
  EXPECT_EQ(breakage_percent(std::vector<std::int64_t>{0, 1}, std::vector<int>{0, 0}, 2), 0.0);
  EXPECT_THROW(breakage_percent(origin, std::vector<int>{0}, 5), std::invalid_argument);
}
