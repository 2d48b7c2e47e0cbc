#include "analysis/breakage_factors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace talus::analysis {

namespace {

void check_curve(const GradingCurve& c, const char* what) {
  if (c.sieve_size_m.empty() || c.sieve_size_m.size() != c.percent_passing.size()) {
    throw std::invalid_argument(std::string(what) + ": a grading curve needs one passing value per sieve");
  }
  for (std::size_t k = 0; k < c.sieve_size_m.size(); ++k) {
    if (!(c.sieve_size_m[k] > 0.0) || (k > 0 && !(c.sieve_size_m[k] > c.sieve_size_m[k - 1]))) {
      throw std::invalid_argument(std::string(what) + ": sieve sizes must be positive and ascending");
    }
  }
}

void check_pair(const GradingCurve& a, const GradingCurve& b, const char* what) {
  check_curve(a, what);
  check_curve(b, what);
  if (a.sieve_size_m != b.sieve_size_m) {
    throw std::invalid_argument(std::string(what) + ": the curves are on different sieve series");
  }
}

// Percent passing at d >= the finest sieve: linear in ln d between sieves, flat above the top sieve.
double passing_at(const GradingCurve& c, double d) {
  const std::vector<double>& s = c.sieve_size_m;
  const std::vector<double>& p = c.percent_passing;
  if (d <= s.front()) return p.front();
  if (d >= s.back()) return p.back();
  const auto hi = static_cast<std::size_t>(std::upper_bound(s.begin(), s.end(), d) - s.begin());
  const std::size_t lo = hi - 1;
  const double w = std::log(d / s[lo]) / std::log(s[hi] / s[lo]);
  return p[lo] + w * (p[hi] - p[lo]);
}

// Integration nodes in [lo, hi]: the two ends and every sieve strictly between them.
std::vector<double> nodes(const std::vector<double>& sieves, double lo, double hi) {
  std::vector<double> x{lo};
  for (double s : sieves) {
    if (s > lo && s < hi) x.push_back(s);
  }
  x.push_back(hi);
  return x;
}

// Trapezoid rule of f sampled at x, on a ln(x) axis.
double trapezoid_log(const std::vector<double>& x, const std::vector<double>& f) {
  double sum = 0.0;
  for (std::size_t k = 1; k < x.size(); ++k) sum += 0.5 * (f[k] + f[k - 1]) * std::log(x[k] / x[k - 1]);
  return sum;
}

double ultimate_at(double d, double d_max, double alpha) {
  return d >= d_max ? 100.0 : 100.0 * std::pow(d / d_max, 3.0 - alpha);
}

}  // namespace

double marsal_bg(const GradingCurve& initial, const GradingCurve& current) {
  check_pair(initial, current, "marsal_bg");
  const Retained a = percent_retained(initial);
  const Retained b = percent_retained(current);
  double bg = std::max(a.pan - b.pan, 0.0);
  for (std::size_t k = 0; k < a.on_sieve.size(); ++k) bg += std::max(a.on_sieve[k] - b.on_sieve[k], 0.0);
  return bg;
}

HardinBreakage hardin_br(const GradingCurve& initial, const GradingCurve& current, double lower_size_m) {
  check_pair(initial, current, "hardin_br");
  const std::vector<double>& s = initial.sieve_size_m;
  const double lo = std::max(lower_size_m, s.front());
  const double hi = s.back();
  HardinBreakage h;
  if (!(hi > lo)) return h;
  const std::vector<double> x = nodes(s, lo, hi);
  std::vector<double> potential(x.size());
  std::vector<double> total(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double p0 = passing_at(initial, x[k]);
    potential[k] = (100.0 - p0) / 100.0;
    total[k] = (passing_at(current, x[k]) - p0) / 100.0;
  }
  // ln -> log10: divide by ln 10.
  h.bp = trapezoid_log(x, potential) / std::numbers::ln10;
  h.bt = trapezoid_log(x, total) / std::numbers::ln10;
  h.br = h.bp > 0.0 ? h.bt / h.bp : 0.0;
  return h;
}

EinavBreakage einav_br(const GradingCurve& initial, const GradingCurve& current, const EinavOptions& o) {
  check_pair(initial, current, "einav_br");
  if (!(o.alpha < 3.0)) throw std::invalid_argument("einav_br: the fractal dimension must be < 3");
  const std::vector<double>& s = initial.sieve_size_m;
  const double lo = std::max(o.lower_size_m, s.front());
  const double hi = o.max_size_m > 0.0 ? o.max_size_m : s.back();
  EinavBreakage e;
  if (!(hi > lo)) return e;
  // F_u as a curve on the sieves and d_M, read with the same interpolation as the measured curves.
  std::vector<double> u_sizes;
  for (double d : s) {
    if (d < hi) u_sizes.push_back(d);
  }
  u_sizes.push_back(hi);
  const GradingCurve ultimate = ultimate_gradation(u_sizes, hi, o.alpha);
  const std::vector<double> x = nodes(s, lo, hi);
  std::vector<double> potential(x.size());
  std::vector<double> done(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double p0 = passing_at(initial, x[k]);
    potential[k] = passing_at(ultimate, x[k]) - p0;
    done[k] = passing_at(current, x[k]) - p0;
  }
  e.bp = trapezoid_log(x, potential);
  e.b = trapezoid_log(x, done);
  e.br = e.bp > 0.0 ? e.b / e.bp : 0.0;
  return e;
}

GradingCurve ultimate_gradation(std::span<const double> sieve_size_m, double d_max_m, double alpha) {
  GradingCurve c;
  c.sieve_size_m.assign(sieve_size_m.begin(), sieve_size_m.end());
  for (double d : sieve_size_m) c.percent_passing.push_back(ultimate_at(d, d_max_m, alpha));
  return c;
}

std::int64_t count_broken_originals(std::span<const std::int64_t> origin_id,
                                    std::span<const int> generation) {
  if (origin_id.size() != generation.size()) {
    throw std::invalid_argument("count_broken_originals: origin ids and generations differ in length");
  }
  std::vector<std::int64_t> origins;
  for (std::size_t i = 0; i < origin_id.size(); ++i) {
    if (generation[i] > 0) origins.push_back(origin_id[i]);
  }
  std::sort(origins.begin(), origins.end());
  return std::unique(origins.begin(), origins.end()) - origins.begin();
}

double breakage_percent(std::span<const std::int64_t> origin_id, std::span<const int> generation,
                        std::int64_t n_initial) {
  const std::int64_t broken = count_broken_originals(origin_id, generation);
  return n_initial > 0 ? 100.0 * static_cast<double>(broken) / static_cast<double>(n_initial) : 0.0;
}

}  // namespace talus::analysis
