#include "breakage/line_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace talus::breakage {

const char* to_string(FitKind kind) {
  return kind == FitKind::kX ? "X" : "Y";
}

Fits fit_lines(std::span<const Vec2> points, std::span<const double> weights) {
  Fits f;
  double wsum = 0.0;
  Vec2 acc{};
  for (std::size_t i = 0; i < points.size(); ++i) {
    wsum += weights[i];
    acc += weights[i] * points[i];
  }
  if (!(wsum > 0.0)) return f;
  f.mean = acc / wsum;
  // Centred sums: the raw-moment form sum(w x^2) - W x-bar^2 loses every digit for a compact cluster far
  // from the origin.
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec2 d = points[i] - f.mean;
    f.sxx += weights[i] * d.x * d.x;
    f.syy += weights[i] * d.y * d.y;
    f.sxy += weights[i] * d.x * d.y;
  }
  const double total = f.sxx + f.syy;
  if (!(total > 0.0)) return f;
  if (f.sxx > kDegenerate * total) {
    const double m = f.sxy / f.sxx;
    f.y_fit = Line{FitKind::kY, m, f.mean.y - m * f.mean.x, f.mean, normalized(Vec2{1.0, m})};
  }
  if (f.syy > kDegenerate * total) {
    const double m = f.sxy / f.syy;
    f.x_fit = Line{FitKind::kX, m, f.mean.x - m * f.mean.y, f.mean, normalized(Vec2{m, 1.0})};
  }
  return f;
}

double angle_between(Vec2 direction, double angle) {
  const double c = std::abs(direction.x * std::cos(angle) + direction.y * std::sin(angle));
  return std::acos(std::min(c, 1.0));
}

std::optional<Line> choose_fit(const Fits& fits, std::span<const double> failure_angles) {
  if (failure_angles.empty()) return std::nullopt;
  auto best_angle = [&](const Line& l) {
    double best = std::numeric_limits<double>::infinity();
    for (double a : failure_angles) best = std::min(best, angle_between(l.direction, a));
    return best;
  };
  if (fits.y_fit && fits.x_fit)
    return best_angle(*fits.x_fit) < best_angle(*fits.y_fit) ? fits.x_fit : fits.y_fit;
  return fits.y_fit ? fits.y_fit : fits.x_fit;
}

Line line_through(Vec2 p, double theta) {
  const Vec2 d{std::cos(theta), std::sin(theta)};
  if (std::abs(d.x) >= std::abs(d.y)) {
    const double m = d.y / d.x;
    return {FitKind::kY, m, p.y - m * p.x, p, normalized(Vec2{1.0, m})};
  }
  const double m = d.x / d.y;
  return {FitKind::kX, m, p.x - m * p.y, p, normalized(Vec2{m, 1.0})};
}

}  // namespace talus::breakage
