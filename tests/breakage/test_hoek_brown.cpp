// Hoek-Brown strength, safety factors and modes, friction angle: docs/fem.md worked values.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "breakage/hoek_brown.hpp"

using namespace talus::breakage;

namespace {
constexpr double kMPa = 1e6;
constexpr double kDeg = std::numbers::pi / 180.0;
const HoekBrown kRef{300e6, 25.0, 1.0, 0.5};
}  // namespace

TEST(HoekBrown, WorkedStrengthValues) {
  EXPECT_NEAR(tensile_strength(kRef) / kMPa, -12.0, 1e-12);
  // docs/fem.md: sigma3 = 0 -> 300, 5 -> 362.071, 20 -> 509.898 MPa (printed to 3 decimals)
  EXPECT_NEAR(strength_sigma1(kRef, 0.0) / kMPa, 300.0, 1e-9);
  EXPECT_NEAR(strength_sigma1(kRef, 5 * kMPa) / kMPa, 362.071, 5e-4);
  EXPECT_NEAR(strength_sigma1(kRef, 20 * kMPa) / kMPa, 509.898, 5e-4);
  // and to 1e-6 relative against the formula evaluated by hand: 5 + 300 sqrt(25 * 5 / 300 + 1)
  EXPECT_NEAR(strength_sigma1(kRef, 5 * kMPa) / kMPa, 5.0 + 300.0 * std::sqrt(1.0 + 125.0 / 300.0),
              362.0 * 1e-6);
  EXPECT_NEAR(strength_sigma1(kRef, 20 * kMPa) / kMPa, 20.0 + 300.0 * std::sqrt(1.0 + 500.0 / 300.0),
              510.0 * 1e-6);
  // a != 0.5 uses the power: a = 1 makes the criterion linear, sigma1f = sigma3 + m_b sigma3 + s sigma_c
  HoekBrown lin = kRef;
  lin.a = 1.0;
  EXPECT_NEAR(strength_sigma1(lin, 2 * kMPa) / kMPa, 2.0 + 50.0 + 300.0, 1e-9);
}

TEST(HoekBrown, WorkedFrictionAngles) {
  EXPECT_NEAR(friction_angle(kRef, 0.0) / kDeg, 65.380, 5e-4);
  EXPECT_NEAR(friction_angle(kRef, 5.0 / 300.0) / kDeg, 63.334, 5e-4);
  EXPECT_NEAR(friction_angle(kRef, 20.0 / 300.0) / kDeg, 59.274, 5e-4);
  // sigma3n = 0, a = 0.5: sin(phi) = 3 m_b / (7.5 + 3 m_b) = 75 / 82.5, to 1e-6
  EXPECT_NEAR(friction_angle(kRef, 0.0), std::asin(75.0 / 82.5), 1e-6 * 1.14);
}

TEST(HoekBrown, ModesAndSafetyFactors) {
  // Pure compression: shear only, SF = sigma1f / sigma1.
  ElementSafety s = safety(kRef, 150 * kMPa, 5 * kMPa);
  EXPECT_EQ(s.mode, FailureMode::kShear);
  EXPECT_NEAR(s.sf, 362.0714 / 150.0, 1e-6);
  // Pure tension: tensile only, SF = sigma_t / sigma3.
  s = safety(kRef, -2 * kMPa, -6 * kMPa);
  EXPECT_EQ(s.mode, FailureMode::kTensile);
  EXPECT_NEAR(s.sf, 2.0, 1e-12);
  // Mixed (sigma1 > 0 > sigma3 > sigma_t): the smaller of the two.
  s = safety(kRef, 200 * kMPa, -6 * kMPa);  // SF_t = 2, SF_s = (-6 + 300 sqrt(0.5)) / 200 = 1.0307
  EXPECT_EQ(s.mode, FailureMode::kShear);
  EXPECT_NEAR(s.sf, (-6.0 + 300.0 * std::sqrt(0.5)) / 200.0, 1e-9);
  s = safety(kRef, 10 * kMPa, -9 * kMPa);  // SF_t = 1.3333 < SF_s
  EXPECT_EQ(s.mode, FailureMode::kTensile);
  EXPECT_NEAR(s.sf, 12.0 / 9.0, 1e-12);
  // Just above sigma_t sigma1f < 0: the element has failed in shear, SF floored.
  s = safety(kRef, 1 * kMPa, -11.99 * kMPa);
  EXPECT_EQ(s.mode, FailureMode::kShear);
  EXPECT_EQ(s.sf, kSafetyFloor);
  // Below sigma_t: tensile failure, SF < 1; far below it the floor applies.
  s = safety(kRef, 1 * kMPa, -24 * kMPa);
  EXPECT_EQ(s.mode, FailureMode::kTensile);
  EXPECT_NEAR(s.sf, 0.5, 1e-12);
  s = safety(kRef, 0.0, -1e6 * kMPa);
  EXPECT_EQ(s.sf, kSafetyFloor);
  // Unstressed: no mode applies.
  s = safety(kRef, 0.0, 0.0);
  EXPECT_EQ(s.mode, FailureMode::kNone);
  EXPECT_TRUE(std::isinf(s.sf));
}

TEST(HoekBrown, FailureDirections) {
  std::array<double, 2> d{};
  EXPECT_EQ(failure_directions(FailureMode::kTensile, 0.3, 1.0, d), 1);
  EXPECT_DOUBLE_EQ(d[0], 0.3);
  const double phi = 60 * kDeg;
  ASSERT_EQ(failure_directions(FailureMode::kShear, 0.0, phi, d), 2);
  // traces at +-(45 - 30) = +-15 degrees from sigma1; they enclose 90 - phi
  EXPECT_NEAR(d[0] / kDeg, 15.0, 1e-12);
  EXPECT_NEAR(d[1] / kDeg, -15.0, 1e-12);
  EXPECT_NEAR((d[0] - d[1]) / kDeg, 90.0 - 60.0, 1e-12);
  EXPECT_EQ(failure_directions(FailureMode::kNone, 0.0, phi, d), 0);
}
