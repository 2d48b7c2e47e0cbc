#include "analysis/grading.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace talus::analysis {

namespace {

// limit * ratio^k; exact powers of two for the sqrt 2 series (so that e.g. 4 mm is exactly 8 x 0.5 mm).
double series_size(double limit, double ratio, int k) {
  if (ratio == std::numbers::sqrt2) {
    const double even = std::ldexp(limit, k / 2);
    return k % 2 == 0 ? even : even * std::numbers::sqrt2;
  }
  return limit * std::pow(ratio, k);
}

}  // namespace

SieveSeries geometric_sieves(double largest_size_m, double comminution_limit_m, double ratio) {
  if (!(comminution_limit_m > 0.0) || !std::isfinite(comminution_limit_m) || !(ratio > 1.0) ||
      !std::isfinite(ratio)) {
    throw std::invalid_argument("geometric_sieves: need a positive comminution limit and a ratio > 1");
  }
  SieveSeries s;
  for (int k = 0;; ++k) {
    const double size = series_size(comminution_limit_m, ratio, k);
    s.sizes_m.push_back(size);
    if (size > largest_size_m || k > 400) break;  // k cap: guards a non-finite largest size
  }
  return s;
}

SieveSeries default_sieves(std::span<const double> size_m, double comminution_limit_m) {
  double largest = 0.0;
  for (double d : size_m) largest = std::max(largest, d);
  return geometric_sieves(largest, comminution_limit_m);
}

SieveSeries explicit_sieves(std::vector<double> sizes_m) {
  if (sizes_m.empty()) throw std::invalid_argument("explicit_sieves: no sieve");
  for (double d : sizes_m) {
    if (!(d > 0.0) || !std::isfinite(d)) throw std::invalid_argument("explicit_sieves: sizes must be > 0");
  }
  std::sort(sizes_m.begin(), sizes_m.end());
  sizes_m.erase(std::unique(sizes_m.begin(), sizes_m.end()), sizes_m.end());
  return SieveSeries{std::move(sizes_m)};
}

SieveResult sieve(const SieveSeries& series, std::span<const double> size_m,
                  std::span<const double> mass_kg) {
  if (size_m.size() != mass_kg.size())
    throw std::invalid_argument("sieve: sizes and masses differ in length");
  const std::vector<double>& s = series.sizes_m;
  const std::size_t n = s.size();
  SieveResult r;
  r.sieve_size_m = s;
  r.retained_mass_kg.assign(n, 0.0);
  for (std::size_t i = 0; i < size_m.size(); ++i) {
    // Number of openings <= d: 0 means the pan, k means retained on sieve k - 1.
    const auto k = static_cast<std::size_t>(std::upper_bound(s.begin(), s.end(), size_m[i]) - s.begin());
    if (k == 0) {
      r.pan_mass_kg += mass_kg[i];
    } else {
      r.retained_mass_kg[k - 1] += mass_kg[i];
    }
    r.total_mass_kg += mass_kg[i];
  }
  r.percent_retained.assign(n, 0.0);
  r.percent_passing.assign(n, 0.0);
  if (r.total_mass_kg > 0.0) {
    const double to_percent = 100.0 / r.total_mass_kg;
    r.pan_percent = r.pan_mass_kg * to_percent;
    double passing = r.pan_mass_kg;  // mass finer than sieve k
    for (std::size_t k = 0; k < n; ++k) {
      r.percent_passing[k] = passing * to_percent;
      r.percent_retained[k] = r.retained_mass_kg[k] * to_percent;
      passing += r.retained_mass_kg[k];
    }
  }
  return r;
}

SieveResult sieve_particles(const SieveSeries& series, const dem::Particles& p, double thickness_m,
                            double density_kg_m3) {
  std::vector<double> mass(p.area.size());
  for (std::size_t i = 0; i < mass.size(); ++i) mass[i] = p.area[i] * thickness_m * density_kg_m3;
  return sieve(series, p.size, mass);
}

GradingCurve grading_curve(const SieveResult& r) {
  return {r.sieve_size_m, r.percent_passing};
}

Retained percent_retained(const GradingCurve& c) {
  Retained out;
  const std::size_t n = c.percent_passing.size();
  if (n == 0) return out;
  out.pan = c.percent_passing[0];
  out.on_sieve.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double above = k + 1 < n ? c.percent_passing[k + 1] : 100.0;
    out.on_sieve[k] = above - c.percent_passing[k];
  }
  return out;
}

}  // namespace talus::analysis
