#pragma once
// The breakage line through the plastic elements (docs/fem.md): weighted least-squares Y-fit
// y = m x + b and X-fit x = m' y + b' in centred form, the choice by the first plastic element's failure
// directions, and the degenerate cases. Lengths in m, angles in rad. Pure functions.
#include <optional>
#include <span>

#include "core/vec2.hpp"

namespace talus::breakage {

enum class FitKind { kY, kX };  // kY: y = m x + b;  kX: x = m y + b
const char* to_string(FitKind kind);

struct Line {
  FitKind kind = FitKind::kY;
  double m = 0.0;  // slope (dimensionless)
  double b = 0.0;  // intercept, m
  Vec2 point;      // a point on the line (the weighted mean of the fitted points), m
  Vec2 direction;  // unit direction
};

struct Fits {
  Vec2 mean;                               // weighted means (x-bar, y-bar)
  double sxx = 0.0, syy = 0.0, sxy = 0.0;  // weighted centred sums, m^2
  std::optional<Line> y_fit;               // absent when S_xx ~ 0 (points on a vertical line)
  std::optional<Line> x_fit;               // absent when S_yy ~ 0 (points on a horizontal line)
};

// Relative size below which S_xx (or S_yy) counts as zero: S <= kDegenerate (S_xx + S_yy).
inline constexpr double kDegenerate = 1e-12;

// Weighted fits of the points (weights w > 0). With fewer than two distinct points neither fit exists.
Fits fit_lines(std::span<const Vec2> points, std::span<const double> weights);

// Undirected angle between a line direction and a direction given as an angle (rad), in [0, pi/2].
double angle_between(Vec2 direction, double angle);

// The fit (of those present) whose direction makes the smallest angle with any of `failure_angles`;
// the Y-fit wins a tie. nullopt if neither fit exists or no angle is given.
std::optional<Line> choose_fit(const Fits& fits, std::span<const double> failure_angles);

// The line through p with direction angle theta, written as a Y-fit when it is nearer horizontal than
// vertical and as an X-fit otherwise (so the slope stays finite).
Line line_through(Vec2 p, double theta);

}  // namespace talus::breakage
