#pragma once
// Statistics of repeated runs of one configuration (the seeds of a sweep): the mean, the sample standard
// deviation and the confidence interval of the mean from Student's t distribution with n - 1 degrees of
// freedom, the interval for a mean of a few normal samples whose spread is estimated from the samples.
#include <cstddef>
#include <vector>

namespace talus::analysis {

struct RepeatStatistics {
  std::size_t n = 0;
  double mean = 0;    // NaN when n = 0
  double sd = 0;      // sample standard deviation (divisor n - 1); NaN when n < 2
  double ci_low = 0;  // mean -+ t(level, n - 1) sd / sqrt(n); NaN when n < 2
  double ci_high = 0;
};

// P(|T| < t) for Student's t with `dof` >= 1 degrees of freedom, t >= 0 (exact finite sums for integer
// degrees of freedom).
double student_t_central_probability(double t, int dof);

// The t with P(|T| < t) = level, e.g. level 0.95 gives the 97.5 % quantile (12.706 for 1 degree of freedom,
// 2.776 for 4, 1.960 in the limit). level in (0, 1), dof >= 1.
double student_t_quantile(double level, int dof);

// The statistics of `values` with a two-sided confidence interval of the mean at `level` (0.95: 95 %).
RepeatStatistics repeat_statistics(const std::vector<double>& values, double level = 0.95);

}  // namespace talus::analysis
