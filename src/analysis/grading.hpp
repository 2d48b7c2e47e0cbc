#pragma once
// Sieving and grading curves (docs/method.md). Pure functions on plain data, no I/O.
//
// Conventions: sieve openings and grading curves are in ascending order of size (finest first, like
// dem::GradationPoint). A particle of size d (its min Feret width, the width that fits through a slot) is
// retained on the largest sieve whose opening is <= d, and passes every sieve whose opening is > d; a
// particle finer than the finest sieve falls into the pan. Masses are area x thickness x density, so the
// percentages are area fractions (the density is uniform).
#include <numbers>
#include <span>
#include <vector>

#include "core/fields.hpp"
#include "dem/particles.hpp"

namespace talus::analysis {

// A stack of sieves, openings in m, strictly ascending. The pan (everything finer than sizes_m.front()) is
// implied.
struct SieveSeries {
  std::vector<double> sizes_m;
};

// The default series: geometric with ratio `ratio` (sqrt 2), anchored at the comminution limit,
//   s_k = comminution_limit_m * ratio^k,  k = 0 .. K,
// with K the smallest integer for which s_K > largest_size_m (the top sieve retains nothing), plus the pan.
// With the default limit 0.5 mm this is the standard sqrt 2 series 0.5, 0.71, 1, 1.41, 2, 2.83, 4, 5.66 mm.
// If largest_size_m < comminution_limit_m the series is the single sieve {comminution_limit_m}.
// Throws std::invalid_argument unless comminution_limit_m > 0 and ratio > 1.
SieveSeries geometric_sieves(double largest_size_m, double comminution_limit_m,
                             double ratio = std::numbers::sqrt2);

// The default series for a set of particle sizes (m): geometric_sieves(max size, comminution limit).
SieveSeries default_sieves(std::span<const double> size_m, double comminution_limit_m);

// An explicit series: the sizes (m) sorted ascending, duplicates removed. Throws std::invalid_argument if
// it is empty or a size is not positive and finite.
SieveSeries explicit_sieves(std::vector<double> sizes_m);

// The result of sieving a set of particles on a series. Percentages are of the total mass, 0..100; with
// no mass at all every percentage is 0.
struct SieveResult {
  std::vector<double> sieve_size_m;  // the series, ascending
  std::vector<double>
      retained_mass_kg;    // on sieve k: sieve_size_m[k] <= d < sieve_size_m[k + 1] (top: d >= it)
  double pan_mass_kg = 0;  // d < sieve_size_m[0]
  double total_mass_kg = 0;
  std::vector<double> percent_retained;  // per sieve
  double pan_percent = 0;
  std::vector<double> percent_passing;  // per sieve: mass with d < sieve_size_m[k]
};

// Sieves particles of sizes size_m (m) and masses mass_kg (kg). Throws std::invalid_argument if the spans
// differ in length.
SieveResult sieve(const SieveSeries& series, std::span<const double> size_m, std::span<const double> mass_kg);

// Sieves DEM particles: size = min Feret width (Particles::size), mass = area x thickness x density (not
// Particles::mass, which mass scaling may have changed). Every particle counts, free or kinematic.
SieveResult sieve_particles(const SieveSeries& series, const dem::Particles& p, double thickness_m,
                            double density_kg_m3);

// A grading curve: percent passing (by mass, 0..100) at each sieve size (m), ascending in size. This is
// what psd_initial.csv / psd_final.csv hold (INTERFACE.md).
struct GradingCurve {
  std::vector<double> sieve_size_m;
  std::vector<double> percent_passing;
};

// Every field once, with its name (a checkpoint keeps the initial curve; io/binary.hpp).
template <MaybeConst<GradingCurve> S, class F>
void fields(S& s, F&& f) {
  f("sieve_size_m", s.sieve_size_m);
  f("percent_passing", s.percent_passing);
}

GradingCurve grading_curve(const SieveResult& r);

// Percent retained on each sieve of a curve and in the pan: on_sieve[k] = P[k + 1] - P[k] (the top sieve
// retains 100 - P[top]), pan = P[0]. The inverse of grading_curve for a SieveResult.
struct Retained {
  std::vector<double> on_sieve;
  double pan = 0;
};
Retained percent_retained(const GradingCurve& c);

}  // namespace talus::analysis
