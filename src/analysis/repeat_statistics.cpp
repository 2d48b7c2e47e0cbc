#include "analysis/repeat_statistics.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "core/assert.hpp"

namespace talus::analysis {

// Abramowitz and Stegun 26.7.3-4: with theta = atan(t / sqrt(dof)), c = cos^2 theta,
//   odd dof:  A = (2/pi) (theta + sin theta cos theta (1 + (2/3) c + (2 4)/(3 5) c^2 + ...)), dof - 2 the
//             last power of cos theta (A = 2 theta / pi for dof = 1);
//   even dof: A = sin theta (1 + (1/2) c + (1 3)/(2 4) c^2 + ...), dof - 2 the last power of cos theta.
// Every term is positive, so the sums lose nothing to cancellation.
double student_t_central_probability(double t, int dof) {
  TALUS_ASSERT(dof >= 1 && t >= 0.0);
  const double theta = std::atan(t / std::sqrt(static_cast<double>(dof)));
  const double c = std::cos(theta) * std::cos(theta);
  if (dof % 2 == 1) {
    double term = std::cos(theta), sum = 0.0;
    if (dof > 1) sum = term;
    for (int k = 3; k <= dof - 2; k += 2) {
      term *= c * (k - 1) / k;
      sum += term;
    }
    return 2.0 / std::numbers::pi * (theta + std::sin(theta) * sum);
  }
  double term = 1.0, sum = 1.0;
  for (int k = 2; k <= dof - 2; k += 2) {
    term *= c * (k - 1) / k;
    sum += term;
  }
  return std::sin(theta) * sum;
}

// Bisection on the increasing function above: the bracket is doubled until it holds the quantile, then
// halved until it is as narrow as a double allows.
double student_t_quantile(double level, int dof) {
  TALUS_ASSERT(level > 0.0 && level < 1.0 && dof >= 1);
  double lo = 0.0, hi = 1.0;
  while (student_t_central_probability(hi, dof) < level) {
    lo = hi;
    hi *= 2.0;
  }
  for (int i = 0; i < 200 && hi - lo > 4.0 * std::numeric_limits<double>::epsilon() * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (student_t_central_probability(mid, dof) < level ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

RepeatStatistics repeat_statistics(const std::vector<double>& values, double level) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  RepeatStatistics s;
  s.n = values.size();
  s.mean = s.sd = s.ci_low = s.ci_high = kNaN;
  if (s.n == 0) return s;
  const double n = static_cast<double>(s.n);
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / n;
  if (s.n < 2) return s;
  double squares = 0.0;  // about the mean: two passes, so a large mean costs no precision
  for (double v : values) squares += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(squares / (n - 1.0));
  const double half = student_t_quantile(level, static_cast<int>(s.n) - 1) * s.sd / std::sqrt(n);
  s.ci_low = s.mean - half;
  s.ci_high = s.mean + half;
  return s;
}

}  // namespace talus::analysis
