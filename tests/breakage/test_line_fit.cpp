// Breakage line: weighted fits against independent minimisations, choice rule, degenerate cases.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "breakage/line_fit.hpp"
#include "core/rng.hpp"

using namespace talus;
using namespace talus::breakage;

namespace {
double y_objective(const std::vector<Vec2>& p, const std::vector<double>& w, double m, double b) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) s += w[i] * std::pow(p[i].y - m * p[i].x - b, 2);
  return s;
}
}  // namespace

TEST(LineFit, EqualsDirectMinimisation) {
  Rng rng(7);
  std::vector<Vec2> p;
  std::vector<double> w;
  // A cluster far from the origin (1 km away) to exercise the centred form.
  for (int i = 0; i < 40; ++i) {
    const double x = rng.uniform(-0.01, 0.01);
    p.push_back({1000.0 + x, -500.0 + 0.7 * x + rng.uniform(-0.002, 0.002)});
    w.push_back(rng.uniform(0.5, 50.0));
  }
  const Fits f = fit_lines(p, w);
  ASSERT_TRUE(f.y_fit && f.x_fit);
  // Independent reference: the normal equations in coordinates relative to the first point, solved by
  // Cramer's rule, then shifted back.
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = p[i].x - p[0].x, y = p[i].y - p[0].y;
    sw += w[i], sx += w[i] * x, sy += w[i] * y, sxx += w[i] * x * x, sxy += w[i] * x * y, syy += w[i] * y * y;
  }
  const double m = (sw * sxy - sx * sy) / (sw * sxx - sx * sx);
  const double b_local = (sy - m * sx) / sw;
  const double b = p[0].y + b_local - m * p[0].x;
  EXPECT_NEAR(f.y_fit->m, m, 1e-7);
  EXPECT_NEAR(f.y_fit->b, b, 1e-6);
  const double mx = (sw * sxy - sx * sy) / (sw * syy - sy * sy);
  EXPECT_NEAR(f.x_fit->m, mx, 1e-7);
  // Numerical: every small step in (m, b) from the fit increases the objective.
  const double j0 = y_objective(p, w, f.y_fit->m, f.y_fit->b);
  for (double dm : {-1e-5, 0.0, 1e-5})
    for (double db : {-1e-7, 0.0, 1e-7}) {
      if (dm == 0.0 && db == 0.0) continue;
      EXPECT_GT(y_objective(p, w, f.y_fit->m + dm, f.y_fit->b + db - dm * 1000.0), j0);
    }
  // Both fits pass through the weighted mean.
  EXPECT_NEAR(f.y_fit->m * f.mean.x + f.y_fit->b, f.mean.y, 1e-9);
  EXPECT_NEAR(f.x_fit->m * f.mean.y + f.x_fit->b, f.mean.x, 1e-9);
}

TEST(LineFit, DegenerateCases) {
  // Vertical line of points: S_xx = 0, only the X-fit (x = 0 y + 2).
  Fits f = fit_lines(std::vector<Vec2>{{2, 0}, {2, 1}, {2, 3}}, std::vector<double>{1, 2, 3});
  EXPECT_FALSE(f.y_fit);
  ASSERT_TRUE(f.x_fit);
  EXPECT_NEAR(f.x_fit->m, 0.0, 1e-15);
  EXPECT_NEAR(f.x_fit->b, 2.0, 1e-15);
  // Horizontal: only the Y-fit.
  f = fit_lines(std::vector<Vec2>{{0, -1}, {1, -1}, {5, -1}}, std::vector<double>{1, 1, 1});
  EXPECT_FALSE(f.x_fit);
  ASSERT_TRUE(f.y_fit);
  EXPECT_NEAR(f.y_fit->b, -1.0, 1e-15);
  // One point: neither.
  f = fit_lines(std::vector<Vec2>{{0.3, 0.2}}, std::vector<double>{4});
  EXPECT_FALSE(f.x_fit || f.y_fit);
  EXPECT_FALSE(choose_fit(f, std::vector<double>{0.0}));
  // line_through keeps the slope finite
  const Line v = line_through({0.3, 0.2}, std::numbers::pi / 2);
  EXPECT_EQ(v.kind, FitKind::kX);
  EXPECT_NEAR(v.m, 0.0, 1e-15);
  EXPECT_NEAR(v.b, 0.3, 1e-15);
  const Line h = line_through({0.3, 0.2}, 0.1);
  EXPECT_EQ(h.kind, FitKind::kY);
  EXPECT_NEAR(h.m, std::tan(0.1), 1e-15);
}

TEST(LineFit, ChoiceRuleTensileCase) {
  // Plastic elements in a band that is wider than tall (the bottom of a bent beam), tensile failure with
  // sigma1 vertical: the crack runs vertically, so the X-fit (near vertical) must be chosen over the Y-fit
  // (near horizontal), although the Y-fit fits the cloud better.
  std::vector<Vec2> p;
  std::vector<double> w;
  for (int i = -5; i <= 5; ++i)
    for (int j = 0; j < 3; ++j) {
      p.push_back({0.001 * i, -0.004 + 0.0005 * j});
      w.push_back(1.0 / (0.2 + 0.05 * std::abs(i) + 0.1 * j));
    }
  const Fits f = fit_lines(p, w);
  const std::vector<double> dirs{std::numbers::pi / 2};
  const auto line = choose_fit(f, dirs);
  ASSERT_TRUE(line);
  EXPECT_EQ(line->kind, FitKind::kX);
  EXPECT_LT(std::abs(line->direction.x), 1e-12);
}

TEST(LineFit, ChoiceRuleShearCase) {
  // A cloud along a 30-degree line with scatter; shear failure with sigma1 at 0 and phi = 30 degrees:
  // traces at +-30 degrees. The Y-fit's direction is near 30 degrees, the X-fit's steeper (regression of
  // x on y over-estimates the slope); the rule must pick the one nearer a trace.
  Rng rng(3);
  std::vector<Vec2> p;
  std::vector<double> w;
  for (int i = 0; i < 60; ++i) {
    const double s = rng.uniform(-1.0, 1.0);
    p.push_back(s * Vec2{std::cos(0.5236), std::sin(0.5236)} +
                0.3 * Vec2{rng.uniform(-1, 1), rng.uniform(-1, 1)});
    w.push_back(1.0);
  }
  const Fits f = fit_lines(p, w);
  const double phi = std::numbers::pi / 6;
  const std::vector<double> dirs{std::numbers::pi / 4 - phi / 2, -(std::numbers::pi / 4 - phi / 2)};
  const auto line = choose_fit(f, dirs);
  ASSERT_TRUE(line && f.x_fit && f.y_fit);
  auto best = [&](const Line& l) {
    return std::min(angle_between(l.direction, dirs[0]), angle_between(l.direction, dirs[1]));
  };
  const FitKind expect = best(*f.x_fit) < best(*f.y_fit) ? FitKind::kX : FitKind::kY;
  EXPECT_EQ(line->kind, expect);
  EXPECT_EQ(expect, FitKind::kY);  // by construction the Y-fit is within a few degrees of 30
  EXPECT_NEAR(std::atan(f.y_fit->m), std::numbers::pi / 6, 0.15);
}
