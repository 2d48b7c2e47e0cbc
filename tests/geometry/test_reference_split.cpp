// The geometry kernel's split of a convex polygon by a line, against Boost.Geometry, and the Feret width,
// polar moment and convexity checks against brute-force sampling and closed forms (the overlap kernel's
// checks are in test_reference.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "core/rng.hpp"
#include "geometry/intersection.hpp"
#include "geometry/polygon.hpp"
#include "geometry/split.hpp"
#include "reference_support.hpp"

using namespace talus;
using namespace talus_test::geometry_reference;

// ---------------------------------------------------------------------------------------------------
// Split by a line.

namespace {

// The half-plane left of the directed line, as a polygon far larger than p.
Polygon left_halfplane(Vec2 point, Vec2 dir, double big) {
  const Vec2 d = normalized(dir);
  const Vec2 n = perp(d);
  return {point - big * d, point + big * d, point + big * d + big * n, point - big * d + big * n};
}

double reference_left_area(std::span<const Vec2> p, Vec2 point, Vec2 dir) {
  return boost_overlap(left_halfplane(point, dir, 100.0 * perimeter(p)), p).area;
}

// Everything a breakage step relies on: both parts are valid convex polygons on their own side, they
// share the cut points, and their areas add up to the parent's.
void check_split(std::span<const Vec2> p, Vec2 point, Vec2 dir, const SplitResult& s) {
  const double parent = area(p);
  const double coord = std::max(max_coordinate(p), max_coordinate(std::span<const Vec2>(&point, 1)));
  const double tol_len = 1e-12 * coord;
  EXPECT_NEAR(area(s.left) + area(s.right), parent, 256.0 * kEps * coord * perimeter(p));
  EXPECT_EQ(check_convex(s.left), PolygonIssue::kNone) << describe(check_convex(s.left));
  EXPECT_EQ(check_convex(s.right), PolygonIssue::kNone) << describe(check_convex(s.right));
  EXPECT_TRUE(is_ccw(s.left));
  EXPECT_TRUE(is_ccw(s.right));
  const Vec2 d = normalized(dir);
  for (Vec2 v : s.left) EXPECT_GE(cross(d, v - point), -tol_len);
  for (Vec2 v : s.right) EXPECT_LE(cross(d, v - point), tol_len);
  for (Vec2 c : {s.cut_a, s.cut_b}) {
    EXPECT_LE(std::abs(cross(d, c - point)), tol_len);
    EXPECT_LE(distance_to_boundary(c, p), tol_len);
    EXPECT_NE(std::find(s.left.begin(), s.left.end(), c), s.left.end());
    EXPECT_NE(std::find(s.right.begin(), s.right.end(), c), s.right.end());
  }
}

}  // namespace

TEST(Split, RandomLinesAgainstBoost) {
  Rng rng(31);
  int cut = 0;
  for (int k = 0; k < 3000; ++k) {
    SCOPED_TRACE(k);
    const double size = rng.uniform(0.1, 2.0);
    const Vec2 c = k % 3 == 0 ? Vec2{1e5, -2e5} : Vec2{rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)};
    const Polygon p = random_particle(rng, size, std::exp(rng.uniform(std::log(1e-3), 0.0)), c);
    const Aabb box = bounding_box(p);
    const Vec2 point{rng.uniform(box.lo.x, box.hi.x), rng.uniform(box.lo.y, box.hi.y)};
    const double th = rng.uniform(0.0, 2.0 * kPi);
    const Vec2 dir{std::cos(th), std::sin(th)};
    const double ref_left = reference_left_area(p, point, dir);
    const double parent = area(p);
    const auto s = split_by_line(p, point, dir);
    if (ref_left > 1e-9 * parent && ref_left < (1.0 - 1e-9) * parent) {
      ASSERT_TRUE(s.has_value());
      ++cut;
      check_split(p, point, dir, *s);
      const double tol = 256.0 * kEps * max_coordinate(p) * perimeter(p);
      EXPECT_NEAR(area(s->left), ref_left, std::max(1e-9 * ref_left, tol));
      EXPECT_NEAR(area(s->right), parent - ref_left, std::max(1e-9 * (parent - ref_left), tol));
    } else if (ref_left == 0.0 || ref_left >= parent * (1.0 - 1e-15)) {
      EXPECT_FALSE(s.has_value());
    }
    if (testing::Test::HasFailure()) break;
  }
  EXPECT_GT(cut, 1500);
}

TEST(Split, ThroughVertices) {
  const Polygon sq = rectangle(1.0, 1.0, {0.5, 0.5});
  // Along the diagonal: two triangles whose cut points are the square's corners.
  auto s = split_by_line(sq, {0.0, 0.0}, {1.0, 1.0});
  ASSERT_TRUE(s.has_value());
  check_split(sq, {0.0, 0.0}, {1.0, 1.0}, *s);
  EXPECT_EQ(s->left.size(), 3u);
  EXPECT_EQ(s->right.size(), 3u);
  EXPECT_NEAR(area(s->left), 0.5, 1e-15);
  // Through one vertex and the opposite edge.
  s = split_by_line(sq, {0.0, 0.0}, {1.0, 0.5});
  ASSERT_TRUE(s.has_value());
  check_split(sq, {0.0, 0.0}, {1.0, 0.5}, *s);
  EXPECT_NEAR(area(s->right), 0.25, 1e-15);
  // Through a vertex of rotated random polygons, towards the interior.
  Rng rng(37);
  for (int k = 0; k < 500; ++k) {
    SCOPED_TRACE(k);
    const Polygon p = random_particle(rng, 1.0, 0.5, {0.3, 0.4});
    const std::size_t i = static_cast<std::size_t>(rng.uniform_int(0, static_cast<int>(p.size()) - 1));
    const Vec2 dir = centroid(p) - p[i];
    s = split_by_line(p, p[i], dir);
    ASSERT_TRUE(s.has_value());
    check_split(p, p[i], dir, *s);
    EXPECT_TRUE(s->cut_a == p[i] || s->cut_b == p[i]);  // the vertex itself, not a near-duplicate
  }
}

TEST(Split, AlongAnEdgeOrMissingReturnsNullopt) {
  const Polygon sq = rectangle(1.0, 1.0, {0.5, 0.5});
  EXPECT_FALSE(split_by_line(sq, {0.0, 0.0}, {1.0, 0.0}).has_value());   // along the bottom edge
  EXPECT_FALSE(split_by_line(sq, {1.0, 3.0}, {0.0, -1.0}).has_value());  // along the right edge
  EXPECT_FALSE(split_by_line(sq, {0.0, 2.0}, {1.0, 0.0}).has_value());   // misses
  EXPECT_FALSE(split_by_line(sq, {0.0, 2.0}, {1.0, 1.0}).has_value());   // touches a corner only
  EXPECT_FALSE(split_by_line(sq, {0.5, 0.5}, {0.0, 0.0}).has_value());   // no direction
  Rng rng(41);
  for (int k = 0; k < 500; ++k) {
    SCOPED_TRACE(k);
    const Vec2 c = k % 2 ? Vec2{1e5, 1e5} : Vec2{};
    const Polygon p = random_particle(rng, rng.uniform(0.01, 1.0), rng.uniform(0.01, 1.0), c);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec2 e = p[(i + 1) % p.size()] - p[i];
      EXPECT_FALSE(split_by_line(p, p[i], e).has_value()) << i;
      EXPECT_FALSE(split_by_line(p, p[i], -e).has_value()) << i;
    }
  }
}

TEST(Split, CutsGrazingAVertex) {
  // Ever thinner tips cut off a triangle. Each call either declines or returns two valid parts: a part
  // that check_convex would reject must never come out of a split.
  const Polygon tri{{0.0, 0.0}, {1.0, 0.0}, {0.4, 0.8}};
  for (double h = 1e-2; h > 1e-17; h *= 0.1) {
    for (double angle : {0.0, 0.3, -0.2}) {
      SCOPED_TRACE(testing::Message() << h << " " << angle);
      const Vec2 point{0.4, 0.8 - h};
      const Vec2 dir{std::cos(angle), std::sin(angle)};
      const auto s = split_by_line(tri, point, dir);
      if (h > 1e-10) {
        EXPECT_TRUE(s.has_value());  // well above round-off the line does cut the interior
      }
      if (s) check_split(tri, point, dir, *s);
    }
  }
}

// ---------------------------------------------------------------------------------------------------
// Feret width and polar moment.

namespace {

// Caliper width in direction u: the extent of the projections on u.
double width_along(std::span<const Vec2> p, Vec2 u) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  for (Vec2 v : p) {
    lo = std::min(lo, dot(v, u));
    hi = std::max(hi, dot(v, u));
  }
  return hi - lo;
}

double diameter(std::span<const Vec2> p) {
  double d = 0.0;
  for (Vec2 v : p)
    for (Vec2 w : p) d = std::max(d, length(v - w));
  return d;
}

// Independent polar moment: fan triangles from vertex 0, each with its own centroidal moment
// A (a^2 + b^2 + c^2) / 36 (sides a, b, c), moved to the polygon's centroid by the parallel-axis theorem.
double fan_polar_moment(std::span<const Vec2> p) {
  const Vec2 o = p[0];
  double total_area = 0.0;
  Vec2 first{};
  double about_o = 0.0;  // sum of J about o, accumulated as J_t + A_t |c_t - o|^2
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const Vec2 a = p[i] - o;
    const Vec2 b = p[i + 1] - o;
    const double at = 0.5 * cross(a, b);
    const Vec2 ct = (a + b) / 3.0;
    const double sides = length_squared(a) + length_squared(b) + length_squared(b - a);
    about_o += at * sides / 36.0 + at * length_squared(ct);
    total_area += at;
    first += at * ct;
  }
  const Vec2 c = first / total_area;
  return std::abs(about_o - total_area * length_squared(c));
}

}  // namespace

TEST(Feret, AgainstRotationSampling) {
  Rng rng(43);
  constexpr int kSamples = 1 << 15;
  for (int k = 0; k < 300; ++k) {
    SCOPED_TRACE(k);
    const Polygon p = random_particle(rng, rng.uniform(0.1, 2.0), rng.uniform(0.01, 1.0),
                                      {rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0)});
    const double w = min_feret_width(p);
    double sampled = std::numeric_limits<double>::infinity();
    for (int i = 0; i < kSamples; ++i) {
      const double th = kPi * i / kSamples;
      const double wi = width_along(p, {std::cos(th), std::sin(th)});
      sampled = std::min(sampled, wi);
      ASSERT_LE(w, wi * (1.0 + 1e-12)) << "a direction narrower than the minimum, at angle " << th;
    }
    // Between samples the width grows at most at rate diameter per radian from the true minimum.
    EXPECT_GE(w, sampled - diameter(p) * kPi / kSamples);
  }
}

TEST(Feret, ClosedForms) {
  EXPECT_NEAR(min_feret_width(rectangle(3.0, 0.2, {1.0, 1.0})), 0.2, 1e-15);
  EXPECT_NEAR(min_feret_width(rotated(rectangle(0.7, 2.0), 0.4)), 0.7, 1e-15);
  for (int n = 3; n <= 12; ++n) {
    const double r = 1.3;
    // Even n: twice the apothem; odd n: apothem plus circumradius.
    const double expected = n % 2 == 0 ? 2.0 * r * std::cos(kPi / n) : r * (1.0 + std::cos(kPi / n));
    EXPECT_NEAR(min_feret_width(regular_polygon(n, r, {0.5, 0.2}, 0.1 * n)), expected, 1e-14) << n;
  }
  const Polygon tri{{0.0, 0.0}, {4.0, 0.0}, {1.0, 1.5}};  // smallest altitude is onto the longest side
  EXPECT_NEAR(min_feret_width(tri), 2.0 * area(tri) / 4.0, 1e-15);
}

TEST(PolarMoment, ClosedForms) {
  const double b = 0.3;
  const double h = 1.7;
  EXPECT_NEAR(polar_moment(rotated(rectangle(b, h, {2.0, -1.0}), 0.6)), b * h * (b * b + h * h) / 12.0,
              1e-14);
  for (int n = 3; n <= 12; ++n) {
    const double r = 0.8;
    const double al = 2.0 * kPi / n;
    // n triangles of apex angle al about the centre: n r^4 sin(al) (2 + cos(al)) / 12.
    const double expected = n * std::pow(r, 4) * std::sin(al) * (2.0 + std::cos(al)) / 12.0;
    EXPECT_NEAR(polar_moment(regular_polygon(n, r, {-0.3, 0.9}, 0.2)), expected, 1e-14) << n;
  }
  // Any triangle: A (a^2 + b^2 + c^2) / 36.
  const Polygon tri{{0.1, 0.2}, {2.0, 0.4}, {0.7, 1.9}};
  const double sides =
      length_squared(tri[1] - tri[0]) + length_squared(tri[2] - tri[1]) + length_squared(tri[0] - tri[2]);
  EXPECT_NEAR(polar_moment(tri), area(tri) * sides / 36.0, 1e-14);
}

TEST(PolarMoment, AgainstTriangleFan) {
  Rng rng(47);
  for (int k = 0; k < 2000; ++k) {
    SCOPED_TRACE(k);
    const double size = std::exp(rng.uniform(std::log(1e-6), std::log(10.0)));
    const Vec2 c{rng.uniform(-3.0, 3.0) * size, rng.uniform(-3.0, 3.0) * size};
    const Polygon p = random_particle(rng, size, rng.uniform(1e-3, 1.0), c);
    const double ref = fan_polar_moment(p);
    EXPECT_NEAR(polar_moment(p), ref, 1e-11 * ref);
    EXPECT_NEAR(polar_moment(make_ccw(Polygon(p.rbegin(), p.rend()))), ref, 1e-11 * ref);
  }
}

// ---------------------------------------------------------------------------------------------------
// check_convex on the inputs it must reject (and a few it must accept).

TEST(CheckConvex, AcceptsValidPolygonsInEitherOrientation) {
  const Polygon sq = rectangle(1.0, 1.0);
  EXPECT_EQ(check_convex(sq), PolygonIssue::kNone);
  const Polygon cw(sq.rbegin(), sq.rend());
  EXPECT_EQ(check_convex(cw), PolygonIssue::kNone);
  EXPECT_FALSE(is_ccw(cw));
  EXPECT_TRUE(is_ccw(make_ccw(cw)));
  EXPECT_EQ(check_convex(Polygon{{0, 0}, {0.5, 0}, {1, 0}, {1, 1}, {0, 1}}),
            PolygonIssue::kNone);                                                  // collinear
  EXPECT_EQ(check_convex(rectangle(1.0, 1e-6, {1e6, 1e6})), PolygonIssue::kNone);  // sliver far away
  EXPECT_EQ(check_convex(regular_polygon(12, 1e-6)), PolygonIssue::kNone);         // tiny
}

TEST(CheckConvex, RejectsConcave) {
  const Polygon chevron{{0, 0}, {1, 0.5}, {2, 0}, {1, 2}};
  EXPECT_EQ(check_convex(chevron), PolygonIssue::kNonConvex);
  EXPECT_EQ(check_convex(Polygon(chevron.rbegin(), chevron.rend())), PolygonIssue::kNonConvex);
  // Barely concave: a dent of 1e-6 in a unit square.
  EXPECT_EQ(check_convex(Polygon{{0, 0}, {0.5, 1e-6}, {1, 0}, {1, 1}, {0, 1}}), PolygonIssue::kNonConvex);
}

TEST(CheckConvex, RejectsSelfIntersecting) {
  // Bow-ties: the symmetric one has zero signed area, the asymmetric one does not; neither is valid.
  EXPECT_NE(check_convex(Polygon{{0, 0}, {1, 1}, {1, 0}, {0, 1}}), PolygonIssue::kNone);
  EXPECT_EQ(check_convex(Polygon{{0, 0}, {2, 2}, {2, 0}, {0, 1}}), PolygonIssue::kNonConvex);
  // Pentagram: every turn goes the same way, but the boundary winds twice.
  const Polygon pent = regular_polygon(5, 1.0);
  const Polygon star{pent[0], pent[2], pent[4], pent[1], pent[3]};
  EXPECT_EQ(check_convex(star), PolygonIssue::kNonConvex);
  EXPECT_EQ(check_convex(Polygon(star.rbegin(), star.rend())), PolygonIssue::kNonConvex);
  // A heptagram {7/2} and a square traversed twice.
  const Polygon hept = regular_polygon(7, 1.0);
  Polygon star7;
  for (std::size_t i = 0; i < 7; ++i) star7.push_back(hept[(2 * i) % 7]);
  EXPECT_EQ(check_convex(star7), PolygonIssue::kNonConvex);
  const Polygon twice{{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_NE(check_convex(twice), PolygonIssue::kNone);
}

TEST(CheckConvex, RejectsDegenerate) {
  EXPECT_EQ(check_convex(Polygon{}), PolygonIssue::kTooFewVertices);
  EXPECT_EQ(check_convex(Polygon{{0, 0}, {1, 0}}), PolygonIssue::kTooFewVertices);
  EXPECT_EQ(check_convex(Polygon{{0, 0}, {1, 0}, {1, 0}, {0, 1}}), PolygonIssue::kRepeatedVertex);
  EXPECT_EQ(check_convex(Polygon{{0, 0}, {1, 0}, {0, 1}, {0, 0}}),
            PolygonIssue::kRepeatedVertex);  // closed ring
  EXPECT_EQ(check_convex(Polygon{{0, 0}, {1, 0}, {2, 0}}), PolygonIssue::kZeroArea);
  EXPECT_EQ(check_convex(Polygon{{0, 0}, {1, 0}, {2, 1e-14}}), PolygonIssue::kZeroArea);
  // A spike: out and back along the same line, which turns by pi without any wrong-way turn.
  EXPECT_NE(check_convex(Polygon{{0, 0}, {2, 0}, {1, 0}, {1, 1}}), PolygonIssue::kNone);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check_convex(Polygon{{0, 0}, {1, nan}, {0, 1}}), PolygonIssue::kNonFinite);
  EXPECT_EQ(check_convex(Polygon{{nan, nan}, {nan, nan}, {nan, nan}}), PolygonIssue::kNonFinite);
  EXPECT_EQ(check_convex(Polygon{{0, 0}, {inf, 0}, {0, 1}}), PolygonIssue::kNonFinite);
  for (PolygonIssue i : {PolygonIssue::kNone, PolygonIssue::kTooFewVertices, PolygonIssue::kNonFinite,
                         PolygonIssue::kRepeatedVertex, PolygonIssue::kZeroArea, PolygonIssue::kNonConvex}) {
    EXPECT_STRNE(describe(i), "unknown");
  }
}
