// The overlap of a convex polygon with the region behind a membrane segment (geometry/segment_overlap.hpp):
// closed forms, and Boost.Geometry's intersection with the region's three half-planes on random polygons.
#include <gtest/gtest.h>

#include <boost/geometry.hpp>
#include <cmath>

#include "core/rng.hpp"
#include "geometry/polygon.hpp"
#include "geometry/segment_overlap.hpp"
#include "reference_support.hpp"

using namespace talus;
using namespace talus_test::geometry_reference;

namespace {

// A square end (the segment's own direction) at both ends.
SegmentRegion square_ended(Vec2 a, Vec2 b, Vec2 normal) {
  const Vec2 e = normalized(b - a);
  return {a, b, normal, e, e};
}

// The half-plane {x : dot(n, x - o) >= 0} cut to a 2 s x 2 s square on o, counter-clockwise.
Polygon halfplane_square(Vec2 o, Vec2 n, double s) {
  const Vec2 t = perp(n);
  return {o + s * t, o - s * t, o - s * t + 2.0 * s * n, o + s * t + 2.0 * s * n};
}

// Boost's area and centroid of the polygon cut by the region's three half-planes.
Reference boost_region_overlap(const Polygon& poly, const SegmentRegion& r, double s) {
  const Polygon cuts[3] = {halfplane_square(r.a, -r.normal, s), halfplane_square(r.a, r.end_a, s),
                           halfplane_square(r.b, -r.end_b, s)};
  const Frame f = frame_for(poly, poly);
  BMulti cur;
  cur.push_back(to_boost(poly, f));
  for (const Polygon& c : cuts) {
    BMulti next;
    bg::intersection(cur, to_boost(c, f), next);
    cur = next;
  }
  return reference_area(cur, f);
}

// The part of [a, b] inside the polygon, by brute force: the line's crossings with every edge.
double brute_force_chord(const Polygon& poly, const SegmentRegion& r) {
  double lo = 1.0, hi = 0.0;
  const Vec2 e = r.b - r.a;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 p = poly[i];
    const Vec2 q = poly[(i + 1) % poly.size()];
    const double dp = dot(r.normal, p - r.a);
    const double dq = dot(r.normal, q - r.a);
    if ((dp > 0.0) == (dq > 0.0)) continue;
    const double s = dot(p + (dp / (dp - dq)) * (q - p) - r.a, e) / dot(e, e);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  return std::max(0.0, std::min(hi, 1.0) - std::max(lo, 0.0)) * length(e);
}

}  // namespace

TEST(SegmentOverlap, SquareAcrossAShortSegment) {
  // The square [0, 2] x [0, 2] behind the vertical segment x = 1.5, y in [0.5, 1.5], normal -x: the
  // part x >= 1.5 between y = 0.5 and 1.5.
  const Polygon sq = rectangle(2.0, 2.0, {1.0, 1.0});
  SegmentOverlap ov;
  ASSERT_TRUE(segment_overlap(sq, square_ended({1.5, 0.5}, {1.5, 1.5}, {-1.0, 0.0}), ov));
  EXPECT_NEAR(ov.area, 0.5, 1e-15);
  EXPECT_NEAR(ov.centroid.x, 1.75, 1e-15);
  EXPECT_NEAR(ov.centroid.y, 1.0, 1e-15);
  EXPECT_NEAR(ov.chord, 1.0, 1e-15);
  EXPECT_NEAR(ov.chord_a.y, 0.5, 1e-15);  // in the direction a -> b
  EXPECT_NEAR(ov.chord_b.y, 1.5, 1e-15);
  // A segment longer than the square: the chord is the square's side, the overlap its right quarter.
  ASSERT_TRUE(segment_overlap(sq, square_ended({1.5, -1.0}, {1.5, 3.0}, {-1.0, 0.0}), ov));
  EXPECT_NEAR(ov.area, 1.0, 1e-15);
  EXPECT_NEAR(ov.chord, 2.0, 1e-15);
}

TEST(SegmentOverlap, BisectorEndsTileTheOutsideOfAChain) {
  // A chain (0, -1) -> (0, 0) -> (1, 1) with the inside on its left (normals -x, then (-1, 1)/sqrt 2),
  // turning away from the inside at the shared node: a square end at the node would leave a wedge behind
  // it to neither segment. With the bisector the two pieces of any polygon add up to its overlap with the
  // whole outside, here the square [0, 0.5] x [-0.5, 0] and a triangle above y = 0 below the line y = x.
  const Vec2 n0{-1.0, 0.0};
  const Vec2 n1 = normalized(Vec2{-1.0, 1.0});
  const Vec2 e0{0.0, 1.0};
  const Vec2 e1 = normalized(Vec2{1.0, 1.0});
  const Vec2 mid = normalized(e0 + e1);
  const SegmentRegion r0{{0.0, -1.0}, {0.0, 0.0}, n0, e0, mid};
  const SegmentRegion r1{{0.0, 0.0}, {1.0, 1.0}, n1, mid, e1};
  const Polygon sq = rectangle(0.5, 0.5, {0.25, 0.0});  // [0, 0.5] x [-0.25, 0.25]
  SegmentOverlap a, b;
  ASSERT_TRUE(segment_overlap(sq, r0, a));
  ASSERT_TRUE(segment_overlap(sq, r1, b));
  // Outside the chain: x >= 0 for y <= 0, and y <= x for y >= 0: the lower half 0.125 plus the triangle
  // under y = x up to y = 0.25 in [0, 0.5]: 0.5 * 0.25 * 0.25 + 0.25 * 0.25 = 0.09375.
  EXPECT_NEAR(a.area + b.area, 0.125 + 0.09375, 1e-15);
  // The chord on the first segment runs from y = -0.25 to the node.
  EXPECT_NEAR(a.chord, 0.25, 1e-15);
}

TEST(SegmentOverlap, PolygonsApartWhollyBehindOrBeyondTheEnds) {
  const Polygon sq = rectangle(1.0, 1.0, {0.0, 0.0});
  const SegmentRegion r = square_ended({2.0, -1.0}, {2.0, 1.0}, {-1.0, 0.0});
  SegmentOverlap ov;
  EXPECT_FALSE(segment_overlap(sq, r, ov));  // in front of the line
  EXPECT_EQ(ov.area, 0.0);
  // Wholly behind: the whole square, no chord (both ends at the centroid).
  const Polygon behind = rectangle(1.0, 1.0, {3.0, 0.0});
  ASSERT_TRUE(segment_overlap(behind, r, ov));
  EXPECT_NEAR(ov.area, 1.0, 1e-15);
  EXPECT_EQ(ov.chord, 0.0);
  EXPECT_EQ(ov.chord_a, ov.centroid);
  EXPECT_EQ(ov.chord_b, ov.centroid);
  // Across the line but beyond the segment's end.
  EXPECT_FALSE(segment_overlap(rectangle(1.0, 1.0, {2.0, 3.0}), r, ov));
}

TEST(SegmentOverlap, MatchesBoostOnRandomPolygons) {
  Rng rng(7);
  int hits = 0;
  for (int k = 0; k < 4000; ++k) {
    const double size = 1e-3;
    const Polygon poly = random_particle(rng, size, rng.uniform(0.5, 1.0), {0.0, 0.0});
    // A segment near the polygon, with ends tilted up to 40 degrees either way (bisectors of a chain).
    const double phi = rng.uniform(0.0, 2.0 * kPi);
    const Vec2 dir{std::cos(phi), std::sin(phi)};
    const Vec2 n = perp(dir);
    const Vec2 c = rng.uniform(-1.0, 1.0) * size * n + rng.uniform(-1.0, 1.0) * size * dir;
    const double len = rng.uniform(0.3, 2.0) * size;
    auto tilt = [&](double deg) {
      return rotate(dir, std::cos(deg * kPi / 180.0), std::sin(deg * kPi / 180.0));
    };
    const SegmentRegion r{c - 0.5 * len * dir, c + 0.5 * len * dir, n, tilt(rng.uniform(-40.0, 40.0)),
                          tilt(rng.uniform(-40.0, 40.0))};
    SegmentOverlap ov;
    const bool hit = segment_overlap(poly, r, ov);
    const Reference ref = boost_region_overlap(poly, r, 100.0 * size);
    const double tol = 1e-12 * size * size;
    EXPECT_NEAR(hit ? ov.area : 0.0, ref.area, tol + 1e-9 * ref.area) << k;
    if (!hit) continue;
    ++hits;
    if (ref.area > 1e-6 * size * size) {
      EXPECT_NEAR(ov.centroid.x, ref.centroid.x, 1e-9 * size) << k;
      EXPECT_NEAR(ov.centroid.y, ref.centroid.y, 1e-9 * size) << k;
    }
    EXPECT_NEAR(ov.chord, brute_force_chord(poly, r), 1e-12 * size) << k;
    EXPECT_NEAR(length(ov.chord_b - ov.chord_a), ov.chord, 1e-12 * size) << k;
  }
  EXPECT_GT(hits, 1000);
}
