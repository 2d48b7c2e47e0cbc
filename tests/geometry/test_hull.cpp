// The convex hull of a point set (the outline of a biaxial sample's particle ring): hand-made cases whose
// hull is known, and random point sets checked for the defining properties (every input point inside or
// on the hull, every vertex an input point, strictly convex and counter-clockwise) and against
// Boost.Geometry's convex_hull as an independent reference for the area and the vertex set.
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/geometry.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/rng.hpp"
#include "geometry/hull.hpp"
#include "geometry/polygon.hpp"

using namespace talus;

namespace {

namespace bg = boost::geometry;
using BPoint = bg::model::d2::point_xy<double>;
using BPoly = bg::model::polygon<BPoint, false, true>;  // counter-clockwise, closed ring
using BMulti = bg::model::multi_point<BPoint>;

constexpr double kPi = std::numbers::pi;

// A fixed permutation of the input, so the result cannot depend on the order the points come in.
Polygon shuffled(Polygon p, std::uint64_t seed) {
  Rng rng(seed);
  for (std::size_t i = p.size(); i > 1; --i) {
    const auto j = static_cast<std::size_t>(rng.uniform_int(0, static_cast<int>(i) - 1));
    std::swap(p[i - 1], p[j]);
  }
  return p;
}

bool same_point(Vec2 a, Vec2 b) {
  return a.x == b.x && a.y == b.y;
}

// Shoelace area by hand (not the library's signed_area), positive for counter-clockwise order.
double shoelace(const Polygon& p) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) s += cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * s;
}

// Boost's hull of the same points, as an open counter-clockwise list.
Polygon boost_hull(const Polygon& pts) {
  BMulti mp;
  for (Vec2 v : pts) mp.emplace_back(v.x, v.y);
  BPoly hull;
  bg::convex_hull(mp, hull);
  Polygon out;
  for (const BPoint& b : hull.outer()) out.push_back({b.x(), b.y()});
  if (out.size() > 1 && same_point(out.front(), out.back())) out.pop_back();
  return out;
}

}  // namespace

TEST(Hull, SquareWithInteriorAndEdgePointsGivesItsCorners) {
  // The unit square's corners plus interior points and points on each edge: the hull is the four corners,
  // counter-clockwise from the lowest-x (then lowest-y) corner (0, 0); the edge points are collinear and
  // dropped.
  const Polygon pts = shuffled({{1, 1},
                                {0.5, 0.5},
                                {0, 1},
                                {0.2, 0.7},
                                {0.5, 0},
                                {1, 0.3},
                                {0.4, 1},
                                {0, 0.6},
                                {0, 0},
                                {0.9, 0.1},
                                {1, 0},
                                {0.25, 0},
                                {1, 0.75}},
                               7);
  const Polygon h = convex_hull(pts);
  const Polygon expected{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  ASSERT_EQ(h.size(), expected.size());
  for (std::size_t i = 0; i < h.size(); ++i) {
    EXPECT_TRUE(same_point(h[i], expected[i])) << i << ": (" << h[i].x << ", " << h[i].y << ")";
  }
}

TEST(Hull, StartsAtLowestXThenLowestYAndRunsCounterClockwise) {
  // A triangle with two points at the lowest x: the hull starts at the lower one, (0, 0), then (3, 1)
  // (counter-clockwise), then (0, 2).
  const Polygon h = convex_hull(Polygon{{0, 2}, {3, 1}, {0, 0}, {1, 1}});
  ASSERT_EQ(h.size(), 3U);
  EXPECT_TRUE(same_point(h[0], {0, 0}));
  EXPECT_TRUE(same_point(h[1], {3, 1}));
  EXPECT_TRUE(same_point(h[2], {0, 2}));
  // A diamond away from the origin with negative coordinates: starts at its leftmost vertex.
  const Polygon d = convex_hull(Polygon{{-1, 5}, {-3, 3}, {-1, 1}, {1, 3}, {-1, 3}});
  ASSERT_EQ(d.size(), 4U);
  EXPECT_TRUE(same_point(d[0], {-3, 3}));
  EXPECT_TRUE(same_point(d[1], {-1, 1}));
  EXPECT_TRUE(same_point(d[2], {1, 3}));
  EXPECT_TRUE(same_point(d[3], {-1, 5}));
}

TEST(Hull, CollinearPointsGiveTheTwoExtremes) {
  const Polygon diag = convex_hull(shuffled({{2, 2}, {0, 0}, {3, 3}, {1, 1}, {1.5, 1.5}}, 3));
  ASSERT_EQ(diag.size(), 2U);
  EXPECT_TRUE(same_point(diag[0], {0, 0}));
  EXPECT_TRUE(same_point(diag[1], {3, 3}));
  // Vertical (all x equal) and horizontal lines.
  const Polygon vert = convex_hull(Polygon{{1, 2}, {1, 5}, {1, 0}, {1, 3}});
  ASSERT_EQ(vert.size(), 2U);
  EXPECT_TRUE(same_point(vert[0], {1, 0}));
  EXPECT_TRUE(same_point(vert[1], {1, 5}));
  const Polygon horiz = convex_hull(Polygon{{4, -1}, {-2, -1}, {0, -1}});
  ASSERT_EQ(horiz.size(), 2U);
  EXPECT_TRUE(same_point(horiz[0], {-2, -1}));
  EXPECT_TRUE(same_point(horiz[1], {4, -1}));
}

TEST(Hull, DuplicatesAreMerged) {
  // Every corner of a rectangle three times, and an interior point twice: the four corners once each.
  Polygon pts;
  for (int k = 0; k < 3; ++k) {
    for (Vec2 v : Polygon{{0, 0}, {2, 0}, {2, 1}, {0, 1}}) pts.push_back(v);
  }
  pts.push_back({1, 0.5});
  pts.push_back({1, 0.5});
  const Polygon h = convex_hull(shuffled(pts, 11));
  const Polygon expected{{0, 0}, {2, 0}, {2, 1}, {0, 1}};
  ASSERT_EQ(h.size(), 4U);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_TRUE(same_point(h[i], expected[i])) << i;
  // One point many times: that point; two points many times: both, lowest x first.
  const Polygon one = convex_hull(Polygon{{0.5, 0.25}, {0.5, 0.25}, {0.5, 0.25}});
  ASSERT_EQ(one.size(), 1U);
  EXPECT_TRUE(same_point(one[0], {0.5, 0.25}));
  const Polygon two = convex_hull(Polygon{{3, 1}, {-1, 2}, {3, 1}, {-1, 2}, {3, 1}});
  ASSERT_EQ(two.size(), 2U);
  EXPECT_TRUE(same_point(two[0], {-1, 2}));
  EXPECT_TRUE(same_point(two[1], {3, 1}));
}

TEST(Hull, OneAndZeroPoints) {
  const Polygon one = convex_hull(Polygon{{7, -3}});
  ASSERT_EQ(one.size(), 1U);
  EXPECT_TRUE(same_point(one[0], {7, -3}));
  EXPECT_TRUE(convex_hull(Polygon{}).empty());
}

TEST(Hull, RandomPointSetsHaveTheHullProperties) {
  // 1000 point sets of 3 to 60 points of four kinds: uniform in a square; in a thin, rotated ellipse;
  // on a circle (every point a hull vertex, up to round-off); on a small integer grid (many exact
  // duplicates and exactly collinear triples). Coordinates are offset and scaled like sample outlines
  // (metres, centimetre-sized, away from the origin).
  Rng rng(2024);
  int grid_sets = 0;
  int max_vertices = 0;
  for (int set = 0; set < 1000; ++set) {
    SCOPED_TRACE(testing::Message() << "set " << set);
    const int n = rng.uniform_int(3, 60);
    const int kind = set % 4;
    const double scale = 0.01 * rng.uniform(0.5, 2.0);
    const Vec2 origin{rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2)};
    const double phi = rng.uniform(0.0, 2.0 * kPi);
    Polygon pts;
    for (int k = 0; k < n; ++k) {
      Vec2 u;
      if (kind == 0) {
        u = {rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)};
      } else if (kind == 1) {
        const double r = std::sqrt(rng.uniform());
        const double t = rng.uniform(0.0, 2.0 * kPi);
        u = rotate({r * std::cos(t), 0.05 * r * std::sin(t)}, std::cos(phi), std::sin(phi));
      } else if (kind == 2) {
        const double t = rng.uniform(0.0, 2.0 * kPi);
        u = {std::cos(t), std::sin(t)};
      } else {
        u = {0.25 * rng.uniform_int(-4, 4), 0.25 * rng.uniform_int(-4, 4)};
      }
      // The grid stays exact (quarters of a power-of-two scale, no offset), so its collinear triples are
      // exactly collinear.
      pts.push_back(kind == 3 ? 0.0078125 * u : origin + scale * u);
    }
    const Polygon h = convex_hull(pts);
    const Aabb box = bounding_box(pts);
    const double extent = std::max(box.hi.x - box.lo.x, box.hi.y - box.lo.y);
    // Every vertex is one of the input points, and none twice.
    for (std::size_t i = 0; i < h.size(); ++i) {
      EXPECT_TRUE(std::any_of(pts.begin(), pts.end(), [&](Vec2 p) { return same_point(p, h[i]); })) << i;
      for (std::size_t j = 0; j < i; ++j) EXPECT_FALSE(same_point(h[i], h[j])) << i << " " << j;
    }
    if (h.size() < 3) {
      // Only exactly collinear grid sets may give a segment.
      EXPECT_EQ(kind, 3);
      continue;
    }
    max_vertices = std::max(max_vertices, static_cast<int>(h.size()));
    grid_sets += kind == 3;
    // Starts at the lowest x, then lowest y.
    for (Vec2 p : pts) EXPECT_TRUE(h[0].x < p.x || (h[0].x == p.x && h[0].y <= p.y));
    // Strictly convex and counter-clockwise: every turn strictly to the left, and the turning angles add
    // up to one full turn (a star-shaped list would turn left everywhere yet wind twice).
    double turning = 0.0;
    for (std::size_t i = 0; i < h.size(); ++i) {
      const Vec2 a = h[i];
      const Vec2 b = h[(i + 1) % h.size()];
      const Vec2 c = h[(i + 2) % h.size()];
      EXPECT_GT(cross(b - a, c - b), 0.0) << "vertex " << (i + 1) % h.size();
      turning += std::atan2(cross(b - a, c - b), dot(b - a, c - b));
    }
    EXPECT_NEAR(turning, 2.0 * kPi, 1e-9);
    // Every input point inside or on the hull: on the left of (or on) every edge, up to round-off
    // (relative 1e-12 of the extent squared; exact zero is allowed for points on an edge).
    const double eps = 1e-12 * extent * extent;
    for (Vec2 p : pts) {
      for (std::size_t i = 0; i < h.size(); ++i) {
        const Vec2 a = h[i];
        const Vec2 b = h[(i + 1) % h.size()];
        EXPECT_GE(cross(b - a, p - a), -eps);
      }
    }
    // The independent reference: Boost.Geometry's hull of the same points has the same area, and the
    // same vertices once its collinear ones (if any) are dropped.
    const Polygon ref = boost_hull(pts);
    const double area_ref = std::abs(shoelace(ref));
    EXPECT_GT(shoelace(h), 0.0);
    EXPECT_NEAR(shoelace(h), area_ref, 1e-12 * extent * extent);
    Polygon ref_strict;
    for (std::size_t i = 0; i < ref.size(); ++i) {
      const Vec2 a = ref[(i + ref.size() - 1) % ref.size()];
      const Vec2 b = ref[i];
      const Vec2 c = ref[(i + 1) % ref.size()];
      if (cross(b - a, c - b) != 0.0) ref_strict.push_back(b);
    }
    EXPECT_EQ(h.size(), ref_strict.size());
    for (Vec2 v : ref_strict) {
      EXPECT_TRUE(std::any_of(h.begin(), h.end(), [&](Vec2 q) { return same_point(q, v); }))
          << "Boost vertex (" << v.x << ", " << v.y << ") missing";
    }
  }
  // The test saw what it was meant to see: grid sets with a proper hull, and hulls with many vertices.
  EXPECT_GT(grid_sets, 200);
  EXPECT_GT(max_vertices, 30);
}
