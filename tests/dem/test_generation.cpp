// Particle generation and placement (docs/method.md).
#include <gtest/gtest.h>

#include "dem/generation.hpp"
#include "geometry/intersection.hpp"

using namespace talus;
using namespace talus::dem;

TEST(Generation, ShapesMatchTheRequest) {
  GenerationParams g;
  g.n_particles = 400;
  g.seed = 3;
  const Sample s = generate_sample(g);
  ASSERT_EQ(s.shapes.size(), 400U);
  for (const Polygon& p : s.shapes) {
    EXPECT_EQ(check_convex(p), PolygonIssue::kNone);
    EXPECT_TRUE(is_ccw(p));
    EXPECT_GE(static_cast<int>(p.size()), g.vertices_min);
    EXPECT_LE(static_cast<int>(p.size()), g.vertices_max);
    const double d = min_feret_width(p);
    EXPECT_GE(d, g.d_min * (1 - 1e-12));
    EXPECT_LE(d, g.d_max * (1 + 1e-12));
  }
}

TEST(Generation, PlacementIsLooseAndInsideTheOutline) {
  GenerationParams g;
  g.n_particles = 300;
  g.seed = 11;
  const Sample s = generate_sample(g);
  Overlap ov;
  for (std::size_t i = 0; i < s.shapes.size(); ++i) {
    const Aabb b = bounding_box(s.shapes[i]);
    EXPECT_GE(b.lo.x, 0.0);
    EXPECT_GE(b.lo.y, 0.0);
    EXPECT_LE(b.hi.x, s.width);
    EXPECT_LE(b.hi.y, s.height);
    for (std::size_t j = i + 1; j < s.shapes.size(); ++j) {
      EXPECT_FALSE(convex_overlap(s.shapes[i], s.shapes[j], ov)) << i << " " << j;
    }
  }
}

TEST(Generation, SameSeedSameSampleOtherSeedOther) {
  GenerationParams g;
  g.n_particles = 50;
  const Sample a = generate_sample(g);
  const Sample b = generate_sample(g);
  g.seed = 2;
  const Sample c = generate_sample(g);
  EXPECT_EQ(a.shapes, b.shapes);
  EXPECT_NE(a.shapes, c.shapes);
}

TEST(Generation, GradationByMassIsReproduced) {
  // Half the mass below 3 mm, half above (2..3 mm and 3..4 mm): the mass share of the sample below
  // 3 mm must come out near 50 % (area ~ mass at uniform density).
  GenerationParams g;
  g.n_particles = 4000;
  g.distribution = SizeDistribution::kGradation;
  g.gradation = {{0.002, 0.0}, {0.003, 50.0}, {0.004, 100.0}};
  Rng rng(5);
  double below = 0.0;
  double total = 0.0;
  for (int k = 0; k < g.n_particles; ++k) {
    const double d = draw_size(rng, g);
    ASSERT_GE(d, 0.002);
    ASSERT_LE(d, 0.004);
    total += d * d;
    if (d < 0.003) below += d * d;
  }
  EXPECT_NEAR(below / total, 0.5, 0.03);
}
