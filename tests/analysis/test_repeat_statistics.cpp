// Student's t quantiles against closed forms (1 and 2 degrees of freedom) and published table values, and
// the statistics of repeats against a hand computation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analysis/repeat_statistics.hpp"

using namespace talus::analysis;

TEST(StudentT, ClosedFormsForOneAndTwoDegreesOfFreedom) {
  // dof 1 (Cauchy): P(|T| < t) = (2/pi) atan t; dof 2: P(|T| < t) = t / sqrt(t^2 + 2).
  for (double t : {0.1, 1.0, 3.0, 30.0}) {
    EXPECT_NEAR(student_t_central_probability(t, 1), 2.0 / std::numbers::pi * std::atan(t), 1e-15);
    EXPECT_NEAR(student_t_central_probability(t, 2), t / std::sqrt(t * t + 2.0), 1e-15);
  }
  EXPECT_NEAR(student_t_quantile(0.95, 1), std::tan(0.95 * std::numbers::pi / 2.0), 1e-11);
  EXPECT_NEAR(student_t_quantile(0.95, 2), std::sqrt(2.0 * 0.95 * 0.95 / (1.0 - 0.95 * 0.95)), 1e-12);
  EXPECT_NEAR(student_t_quantile(0.5, 1), 1.0, 1e-14);  // the Cauchy quartile
}

TEST(StudentT, QuantilesEqualPublishedTables) {
  // Two-sided 95 % (the 97.5 % quantile), to ten digits as the standard tables give them.
  const struct {
    int dof;
    double t;
  } table[] = {{3, 3.182446305},  {4, 2.776445105},  {9, 2.262157163},   {10, 2.228138852},
               {29, 2.045229642}, {30, 2.042272456}, {100, 1.983971518}, {1000, 1.962339081}};
  for (const auto& r : table) EXPECT_NEAR(student_t_quantile(0.95, r.dof), r.t, 1e-9) << r.dof;
  EXPECT_NEAR(student_t_quantile(0.99, 5), 4.032142984, 1e-9);  // the 99.5 % quantile
  // Towards the normal distribution's 1.959963985 from above.
  EXPECT_GT(student_t_quantile(0.95, 5000), 1.959963985);
  EXPECT_NEAR(student_t_quantile(0.95, 5000), 1.959963985, 5e-4);
}

TEST(RepeatStatistics, MeanSdAndIntervalByHand) {
  // 1, 2, 3, 4: mean 2.5, squares about the mean 5, sd sqrt(5/3); half-width t(3) sd / 2.
  const RepeatStatistics s = repeat_statistics({1.0, 2.0, 3.0, 4.0});
  EXPECT_EQ(s.n, 4U);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.sd, std::sqrt(5.0 / 3.0));
  const double half = 3.182446305284263 * std::sqrt(5.0 / 3.0) / 2.0;
  EXPECT_NEAR(s.ci_low, 2.5 - half, 1e-9);
  EXPECT_NEAR(s.ci_high, 2.5 + half, 1e-9);
}

TEST(RepeatStatistics, OneOrNoValue) {
  const RepeatStatistics one = repeat_statistics({7.0});
  EXPECT_EQ(one.n, 1U);
  EXPECT_EQ(one.mean, 7.0);
  EXPECT_TRUE(std::isnan(one.sd) && std::isnan(one.ci_low) && std::isnan(one.ci_high));
  const RepeatStatistics none = repeat_statistics({});
  EXPECT_EQ(none.n, 0U);
  EXPECT_TRUE(std::isnan(none.mean));
}

TEST(RepeatStatistics, ALargeMeanLosesNoPrecision) {
  // Spread 1 about 1e9: a one-pass sum of squares would lose most of its digits here.
  const RepeatStatistics s = repeat_statistics({1e9 - 1.0, 1e9, 1e9 + 1.0});
  EXPECT_DOUBLE_EQ(s.mean, 1e9);
  EXPECT_DOUBLE_EQ(s.sd, 1.0);
}
