// Closed-form checks of the polygon kernels.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "geometry/intersection.hpp"
#include "geometry/polygon.hpp"
#include "geometry/split.hpp"

using namespace talus;

TEST(Polygon, RectangleAreaCentroidMoment) {
  const Polygon r = rectangle(2.0, 3.0, {5.0, -1.0});
  EXPECT_DOUBLE_EQ(area(r), 6.0);
  const Vec2 c = centroid(r);
  EXPECT_NEAR(c.x, 5.0, 1e-14);
  EXPECT_NEAR(c.y, -1.0, 1e-14);
  // J = b h (b^2 + h^2) / 12
  EXPECT_NEAR(polar_moment(r), 2.0 * 3.0 * (4.0 + 9.0) / 12.0, 1e-12);
  EXPECT_NEAR(min_feret_width(r), 2.0, 1e-14);
}

TEST(Polygon, HalfPlaneOverlapOfSquare) {
  const Polygon sq = rectangle(1.0, 1.0);
  Overlap ov;
  // Wall at y = -0.4 with its normal pointing up into the sample: the wall occupies y <= -0.4.
  ASSERT_TRUE(halfplane_overlap(sq, {0.0, -0.4}, {0.0, 1.0}, ov));
  EXPECT_NEAR(ov.area, 0.1, 1e-14);
  EXPECT_NEAR(ov.centroid.y, -0.45, 1e-14);
  EXPECT_EQ(ov.n_crossings, 2);
}

TEST(Polygon, SplitSquare) {
  const Polygon sq = rectangle(1.0, 1.0);
  auto s = split_by_line(sq, {0.1, 0.0}, {0.0, 1.0});
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(area(s->left), 0.6, 1e-14);  // left of an upward line is x < 0.1
  EXPECT_NEAR(area(s->right), 0.4, 1e-14);
}

TEST(Polygon, RegularPolygonArea) {
  for (int n = 3; n <= 12; ++n) {
    const double r = 0.7;
    const double expected = 0.5 * n * r * r * std::sin(2.0 * std::numbers::pi / n);
    EXPECT_NEAR(area(regular_polygon(n, r)), expected, 1e-14) << n;
  }
}
