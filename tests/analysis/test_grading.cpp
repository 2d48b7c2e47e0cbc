// Sieve series and sieving (docs/method.md) against hand calculation.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "analysis/grading.hpp"
#include "geometry/polygon.hpp"

using namespace talus;
using namespace talus::analysis;

TEST(Sieves, GeometricSeriesFromTheComminutionLimitToAboveTheLargestParticle) {
  // Limit 0.5 mm, largest particle 3.9 mm: 0.5, 0.707, 1, 1.414, 2, 2.828, 4 mm (4 > 3.9 is the first
  // sieve above it).
  const SieveSeries s = geometric_sieves(3.9e-3, 0.5e-3);
  ASSERT_EQ(s.sizes_m.size(), 7U);
  for (std::size_t k = 0; k < s.sizes_m.size(); ++k) {
    EXPECT_NEAR(s.sizes_m[k], 0.5e-3 * std::pow(std::sqrt(2.0), static_cast<double>(k)), 1e-15) << k;
  }
  EXPECT_EQ(s.sizes_m[6], 4e-3);  // exact powers of two on the sqrt 2 series
  // A particle of exactly 4 mm would be retained on the 4 mm sieve, so the top sieve is 5.66 mm.
  const SieveSeries t = geometric_sieves(4e-3, 0.5e-3);
  ASSERT_EQ(t.sizes_m.size(), 8U);
  EXPECT_NEAR(t.sizes_m.back(), 4e-3 * std::sqrt(2.0), 1e-15);
  EXPECT_GT(t.sizes_m.back(), 4e-3);
  EXPECT_LE(t.sizes_m[t.sizes_m.size() - 2], 4e-3);
  // Everything below the limit: the single sieve at the limit (all in the pan).
  EXPECT_EQ(geometric_sieves(0.3e-3, 0.5e-3).sizes_m, std::vector<double>{0.5e-3});
  // Another ratio.
  const SieveSeries two = geometric_sieves(5e-3, 1e-3, 2.0);
  EXPECT_EQ(two.sizes_m, (std::vector<double>{1e-3, 2e-3, 4e-3, 8e-3}));
  EXPECT_THROW(geometric_sieves(1e-3, 0.0), std::invalid_argument);
  EXPECT_THROW(geometric_sieves(1e-3, 1e-3, 1.0), std::invalid_argument);
}

TEST(Sieves, DefaultSeriesUsesTheLargestSize) {
  const std::vector<double> sizes{1e-3, 2.5e-3, 1.7e-3};
  EXPECT_EQ(default_sieves(sizes, 0.5e-3).sizes_m, geometric_sieves(2.5e-3, 0.5e-3).sizes_m);
  EXPECT_NEAR(default_sieves(sizes, 0.5e-3).sizes_m.back(), 2.828427e-3, 1e-9);
}

TEST(Sieves, ExplicitSeriesIsSortedAndDeduplicated) {
  EXPECT_EQ(explicit_sieves({4e-3, 1e-3, 2e-3, 1e-3}).sizes_m, (std::vector<double>{1e-3, 2e-3, 4e-3}));
  EXPECT_THROW(explicit_sieves({}), std::invalid_argument);
  EXPECT_THROW(explicit_sieves({1e-3, -1e-3}), std::invalid_argument);
}

TEST(Sieving, RetainedAndPassingByHand) {
  // Sieves 1, 2, 4, 8 mm. Particles (size mm, mass kg): (0.5, 1) pan; (1, 2) on 1 (an opening equal to
  // the size retains it); (3, 3) on 2; (4, 4) on 4; (7.9, 10) on 4. Total 20 kg.
  // Retained %: pan 5, sieve 1: 10, sieve 2: 15, sieve 4: 70, sieve 8: 0.
  // Passing %: 1 mm: 5, 2 mm: 5 + 10 = 15, 4 mm: 15 + 15 = 30, 8 mm: 30 + 70 = 100.
  const SieveSeries s = explicit_sieves({1e-3, 2e-3, 4e-3, 8e-3});
  const std::vector<double> d{0.5e-3, 1e-3, 3e-3, 4e-3, 7.9e-3};
  const std::vector<double> m{1, 2, 3, 4, 10};
  const SieveResult r = sieve(s, d, m);
  EXPECT_DOUBLE_EQ(r.total_mass_kg, 20.0);
  EXPECT_DOUBLE_EQ(r.pan_mass_kg, 1.0);
  EXPECT_EQ(r.retained_mass_kg, (std::vector<double>{2, 3, 14, 0}));
  EXPECT_DOUBLE_EQ(r.pan_percent, 5.0);
  const std::vector<double> retained{10, 15, 70, 0};
  const std::vector<double> passing{5, 15, 30, 100};
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_NEAR(r.percent_retained[k], retained[k], 1e-12) << k;
    EXPECT_NEAR(r.percent_passing[k], passing[k], 1e-12) << k;
  }
  // The curve and back.
  const GradingCurve c = grading_curve(r);
  EXPECT_EQ(c.sieve_size_m, s.sizes_m);
  const Retained back = percent_retained(c);
  EXPECT_NEAR(back.pan, 5.0, 1e-12);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_NEAR(back.on_sieve[k], retained[k], 1e-12) << k;
  EXPECT_THROW(sieve(s, d, std::vector<double>{1.0}), std::invalid_argument);
}

TEST(Sieving, ExplicitTopBelowTheLargestParticleRetainsTheRest) {
  // Sieves 1, 2 mm; sizes 1.5 and 3 mm, 1 kg each: 50 % on 1 mm, 50 % on 2 mm (the top), passing 0, 50.
  const SieveResult r =
      sieve(explicit_sieves({1e-3, 2e-3}), std::vector<double>{1.5e-3, 3e-3}, std::vector<double>{1.0, 1.0});
  EXPECT_EQ(r.percent_passing, (std::vector<double>{0.0, 50.0}));
  EXPECT_EQ(r.percent_retained, (std::vector<double>{50.0, 50.0}));
  EXPECT_EQ(percent_retained(grading_curve(r)).on_sieve, (std::vector<double>{50.0, 50.0}));
}

TEST(Sieving, DemParticlesUseAreaTimesThicknessTimesDensity) {
  // A 1 x 1 mm square (size 1 mm, area 1e-6) and a 3 x 3 mm square (size 3 mm, area 9e-6): 10 % and
  // 90 % by mass, whatever Particles::mass says (mass scaling).
  dem::Particles p;
  dem::NewParticle a;
  a.shape_world = rectangle(1e-3, 1e-3, {0.0, 0.0});
  a.id = 0;
  dem::NewParticle b;
  b.shape_world = rectangle(3e-3, 3e-3, {5e-3, 0.0});
  b.id = 1;
  dem::append_particle(p, a, 2500.0, 0.01);
  dem::append_particle(p, b, 2500.0, 0.01);
  p.mass = {1.0, 1.0};
  const SieveSeries s = explicit_sieves({0.5e-3, 2e-3, 4e-3});
  const SieveResult r = sieve_particles(s, p, 0.01, 2500.0);
  EXPECT_NEAR(r.total_mass_kg, 10e-6 * 0.01 * 2500.0, 1e-15);
  EXPECT_NEAR(r.percent_retained[0], 10.0, 1e-9);
  EXPECT_NEAR(r.percent_retained[1], 90.0, 1e-9);
  EXPECT_NEAR(r.percent_passing[2], 100.0, 1e-9);
  EXPECT_NEAR(r.percent_passing[1], 10.0, 1e-9);
}

TEST(Sieving, NoMassGivesZeroPercentages) {
  const SieveResult r = sieve(explicit_sieves({1e-3}), std::vector<double>{}, std::vector<double>{});
  EXPECT_EQ(r.total_mass_kg, 0.0);
  EXPECT_EQ(r.percent_passing, std::vector<double>{0.0});
  EXPECT_EQ(r.pan_percent, 0.0);
}
