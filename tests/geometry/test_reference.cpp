// The overlap kernel checked against an independent reference, Boost.Geometry (a test-only dependency),
// on thousands of random pairs and on the degenerate inputs a DEM meets in practice. Splits, the Feret
// width, the polar moment and the convexity checks: test_reference_split.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/geometry.hpp>
#include <cmath>
#include <cstdint>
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

namespace {

struct Tolerances {
  double area;    // absolute area tolerance (m^2)
  double point;   // distance tolerance for points that should lie on a boundary (m)
  double length;  // size of the pair, for relative centroid checks (m)
};

// Round-off scales: the kernel works in absolute coordinates, so every computed point carries an error
// of a few ulps of the largest coordinate; areas then err by that times the perimeter.
Tolerances tolerances_for(std::span<const Vec2> a, std::span<const Vec2> b) {
  const double coord = std::max(max_coordinate(a), max_coordinate(b));
  const double len = std::max(perimeter(a), perimeter(b));
  Tolerances t;
  t.point = 1e-12 * coord;
  t.area = 256.0 * kEps * coord * len;
  t.length = len;
  return t;
}

// Checks one pair against the reference; returns the overlap for further case-specific checks.
Overlap check_pair(std::span<const Vec2> a, std::span<const Vec2> b) {
  const Tolerances tol = tolerances_for(a, b);
  const Reference ref = boost_overlap(a, b);
  Overlap ov;
  Polygon clipped;
  const bool hit = convex_overlap(a, b, ov, &clipped);
  const double area_tol = std::max(1e-9 * ref.area, tol.area);
  EXPECT_NEAR(hit ? ov.area : 0.0, ref.area, area_tol);
  if (!hit) {
    EXPECT_LE(ref.area, area_tol);
    return ov;
  }
  EXPECT_NEAR(area(clipped), ov.area, area_tol);
  if (ref.area > 1e3 * area_tol) {
    const double c_tol = 1e-9 * tol.length + 4.0 * tol.area * tol.length / ref.area;
    EXPECT_NEAR(ov.centroid.x, ref.centroid.x, c_tol);
    EXPECT_NEAR(ov.centroid.y, ref.centroid.y, c_tol);
  }
  if (ov.n_crossings >= 2) {
    EXPECT_LE(distance_to_boundary(ov.p1, a), tol.point);
    EXPECT_LE(distance_to_boundary(ov.p1, b), tol.point);
    EXPECT_LE(distance_to_boundary(ov.p2, a), tol.point);
    EXPECT_LE(distance_to_boundary(ov.p2, b), tol.point);
  }
  return ov;
}

// For transversal crossings the kernel must report exactly the brute-force crossings and, as p1/p2,
// the two farthest apart.
void check_generic_crossings(std::span<const Vec2> a, std::span<const Vec2> b, const Overlap& ov) {
  const std::vector<Vec2> ref = brute_force_crossings(a, b);
  EXPECT_EQ(ov.n_crossings, static_cast<int>(ref.size()));
  if (ref.size() < 2 || ov.n_crossings < 2) return;
  double best = -1.0;
  Vec2 r1;
  Vec2 r2;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (length_squared(ref[i] - ref[j]) > best) {
        best = length_squared(ref[i] - ref[j]);
        r1 = ref[j];
        r2 = ref[i];
      }
    }
  }
  const Tolerances t = tolerances_for(a, b);
  const double tol = 1e-9 * t.length + t.point;
  const double same = std::max(length(ov.p1 - r1), length(ov.p2 - r2));
  const double swapped = std::max(length(ov.p1 - r2), length(ov.p2 - r1));
  EXPECT_LE(std::min(same, swapped), tol);
}

struct PairStats {
  int overlapping = 0;
  int generic_two = 0;
  int contained = 0;
};

// Random pairs around `centre` with sizes in [size_lo, size_hi] and aspect in [aspect_lo, 1].
PairStats run_random_pairs(std::uint64_t seed, int count, Vec2 centre, double size_lo, double size_hi,
                           double aspect_lo) {
  Rng rng(seed);
  PairStats stats;
  for (int k = 0; k < count; ++k) {
    SCOPED_TRACE(testing::Message() << "seed " << seed << " pair " << k);
    const RandomPair pair = random_pair(rng, centre, size_lo, size_hi, aspect_lo);
    const Polygon& a = pair.a;
    const Polygon& b = pair.b;
    const Overlap ov = check_pair(a, b);
    if (ov.area > 0.0) ++stats.overlapping;
    if (ov.area > 0.0 && vertex_clearance(a, b) > 1e-6 * pair.min_width) {
      check_generic_crossings(a, b, ov);
      if (ov.n_crossings == 2) ++stats.generic_two;
      if (ov.n_crossings == 0) ++stats.contained;
    }
    if (testing::Test::HasFailure()) break;  // one reported pair is enough to debug
  }
  return stats;
}

}  // namespace

TEST(Reference, RandomPairsAgainstBoost) {
  const PairStats s = run_random_pairs(20261213, 8000, {0.0, 0.0}, 0.2, 2.0, 0.05);
  // The sample must exercise what it claims to.
  EXPECT_GT(s.overlapping, 3000);
  EXPECT_GT(s.generic_two, 1500);
  EXPECT_GT(s.contained, 20);
}

TEST(Reference, RandomSliversAgainstBoost) {
  EXPECT_GT(run_random_pairs(7, 1500, {0.3, -0.2}, 0.5, 1.0, 1e-6).overlapping, 300);
}

TEST(Reference, RandomHugeCoordinatesAgainstBoost) {
  // Millimetre particles a thousand kilometres from the origin.
  EXPECT_GT(run_random_pairs(11, 1500, {1e6, -1e6}, 1e-3, 5e-3, 0.1).overlapping, 400);
}

TEST(Reference, RandomTinyPolygonsAgainstBoost) {
  EXPECT_GT(run_random_pairs(13, 1500, {0.0, 0.0}, 1e-6, 3e-6, 0.1).overlapping, 400);
  EXPECT_GT(run_random_pairs(17, 1500, {2e-6, 1e-6}, 1e-6, 3e-6, 0.1).overlapping, 400);
}

// ---------------------------------------------------------------------------------------------------
// Overlap: hard cases.

namespace {

// The kernel clips a by b, so the two argument orders take different code paths; both must be right.
Overlap check_both_orders(const Polygon& a, const Polygon& b) {
  const Overlap ba = check_pair(b, a);
  const Overlap ab = check_pair(a, b);
  EXPECT_NEAR(ab.area, ba.area, 1e-12 * std::max(area(a), area(b)));
  EXPECT_EQ(ab.n_crossings >= 2, ba.n_crossings >= 2);
  return ab;
}

bool overlaps(const Polygon& a, const Polygon& b) {
  Overlap ov;
  return convex_overlap(a, b, ov);
}

Polygon shifted(Polygon p, Vec2 t) {
  for (Vec2& v : p) v += t;
  return p;
}

void expect_crossings_are(const Overlap& ov, Vec2 q1, Vec2 q2, double tol) {
  ASSERT_EQ(ov.n_crossings, 2);
  const bool same = length(ov.p1 - q1) <= tol && length(ov.p2 - q2) <= tol;
  const bool swapped = length(ov.p1 - q2) <= tol && length(ov.p2 - q1) <= tol;
  EXPECT_TRUE(same || swapped) << ov.p1.x << "," << ov.p1.y << " " << ov.p2.x << "," << ov.p2.y;
}

}  // namespace

TEST(OverlapHard, TouchingVertexToVertexHasNoOverlap) {
  const Polygon a = rectangle(1.0, 1.0);
  const Polygon b = rectangle(1.0, 1.0, {1.0, 1.0});  // shares the corner (0.5, 0.5)
  EXPECT_FALSE(overlaps(a, b));
  EXPECT_FALSE(overlaps(b, a));
  const Polygon t1{{0.0, 0.0}, {1.0, -0.5}, {1.0, 0.5}};
  const Polygon t2{{0.0, 0.0}, {-1.0, 0.3}, {-1.0, -0.7}};  // tip to tip at the origin
  EXPECT_FALSE(overlaps(t1, t2));
  EXPECT_FALSE(overlaps(t2, t1));
  check_both_orders(t1, t2);
}

TEST(OverlapHard, VertexOnEdge) {
  const Polygon sq = rectangle(1.0, 1.0, {0.5, 0.5});
  // A downward triangle whose apex touches the top edge from outside: no overlap.
  const Polygon touching{{0.5, 1.0}, {0.8, 2.0}, {0.2, 2.0}};
  EXPECT_FALSE(overlaps(sq, touching));
  EXPECT_FALSE(overlaps(touching, sq));
  // Pushed in by h: the overlap is the tip, area 0.3 h^2, crossing the top edge at x = 0.5 -+ 0.3 h.
  for (double h : {1e-1, 1e-4, 1e-8}) {
    SCOPED_TRACE(h);
    const Polygon tip = shifted(touching, {0.0, -h});
    const Overlap ov = check_both_orders(sq, tip);
    EXPECT_NEAR(ov.area, 0.3 * h * h, 1e-12 * h * h + 1e-16);
    expect_crossings_are(ov, {0.5 - 0.3 * h, 1.0}, {0.5 + 0.3 * h, 1.0}, 1e-15);
  }
  // A triangle inside the square with its apex on the square's edge: still "inside", fewer than 2
  // crossings, and the overlap is the whole triangle.
  const Polygon inner{{0.5, 1.0}, {0.3, 0.2}, {0.7, 0.2}};
  const Overlap ov = check_both_orders(sq, make_ccw(inner));
  EXPECT_NEAR(ov.area, area(inner), 1e-15);
  EXPECT_LT(ov.n_crossings, 2);
}

TEST(OverlapHard, CollinearAndParallelEdges) {
  const Polygon a = rectangle(1.0, 1.0, {0.5, 0.5});
  // Side by side, sharing part of an edge: zero area.
  EXPECT_FALSE(overlaps(a, rectangle(1.0, 1.0, {1.5, 0.8})));
  EXPECT_FALSE(overlaps(rectangle(1.0, 1.0, {1.5, 0.8}), a));
  // Overlapping with collinear top and bottom edges: area and centroid exact; each shared stretch is one
  // crossing at its middle, so the chord is perpendicular to the aligned faces.
  Overlap ov = check_both_orders(a, rectangle(1.0, 1.0, {1.0, 0.5}));
  EXPECT_NEAR(ov.area, 0.5, 1e-15);
  EXPECT_NEAR(ov.centroid.x, 0.75, 1e-15);
  expect_crossings_are(ov, {0.75, 0.0}, {0.75, 1.0}, 1e-15);
  // A collinear right edge only: b crosses a's top at (0.5, 1) and shares a's right edge from 0.25 to 1.
  ov = check_both_orders(a, rectangle(0.5, 1.25, {0.75, 0.875}));
  EXPECT_NEAR(ov.area, 0.375, 1e-15);
  expect_crossings_are(ov, {0.5, 1.0}, {1.0, 0.625}, 1e-15);
  // Inside b and sharing three of its edges: a tangency, not a crossing.
  ov = check_both_orders(a, rectangle(2.0, 1.0, {1.0, 0.5}));
  EXPECT_NEAR(ov.area, 1.0, 1e-15);
  EXPECT_EQ(ov.n_crossings, 0);
  // Parallel edges overlapping by a depth d: a thin rectangle, crossing at (1, 0.3) and (1 - d, 1).
  for (double d : {1e-2, 1e-6, 1e-10}) {
    SCOPED_TRACE(d);
    ov = check_both_orders(a, rectangle(1.0, 1.0, {1.5 - d, 0.8}));
    EXPECT_NEAR(ov.area, 0.7 * d, 1e-15);
    expect_crossings_are(ov, {1.0, 0.3}, {1.0 - d, 1.0}, 1e-15);
  }
  // The same configuration rotated, so nothing is axis-aligned any more.
  for (double angle : {0.3, 1.1, 2.5}) {
    SCOPED_TRACE(angle);
    ov = check_both_orders(rotated(a, angle), rotated(rectangle(1.0, 1.0, {1.5 - 1e-3, 0.8}), angle));
    EXPECT_NEAR(ov.area, 0.7e-3, 1e-14);
    EXPECT_EQ(ov.n_crossings, 2);
  }
}

TEST(OverlapHard, AlignedFacesGiveAPerpendicularChord) {
  // Face-to-face squares pressed together by d: the chord joins the middles of the shared top and
  // bottom stretches, so the contact normal is exactly the face normal whatever the round-off.
  for (double d : {1e-2, 1e-5}) {
    for (double y : {0.0, 0.3}) {
      SCOPED_TRACE(testing::Message() << d << " " << y);
      const Polygon a = rectangle(1.0, 1.0);
      const Polygon b = rectangle(1.0, 1.0, {1.0 - d, y});
      const Overlap ov = check_both_orders(a, b);
      EXPECT_NEAR(ov.area, d * (1.0 - y), 1e-15);
      const double x = 0.5 - 0.5 * d;
      if (y == 0.0) {
        expect_crossings_are(ov, {x, -0.5}, {x, 0.5}, 1e-15);
      } else {
        // Offset along the faces nothing is shared: b's left face crosses a's top and b's bottom crosses
        // a's right face, a generic pair.
        expect_crossings_are(ov, {0.5 - d, 0.5}, {0.5, y - 0.5}, 1e-15);
      }
    }
  }
}

TEST(OverlapHard, IdenticalPolygons) {
  Rng rng(5);
  for (int k = 0; k < 200; ++k) {
    SCOPED_TRACE(k);
    const Vec2 c = k < 100 ? Vec2{rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)} : Vec2{1e6, 1e6};
    const double size = k < 100 ? 1.0 : 1e-3;
    const Polygon p = random_particle(rng, size, rng.uniform(0.1, 1.0), c);
    const Overlap ov = check_pair(p, p);
    EXPECT_NEAR(ov.area, area(p), 1e-13 * area(p));
    EXPECT_EQ(ov.n_crossings, 0);  // the boundaries coincide everywhere: nothing crosses
    EXPECT_NEAR(ov.centroid.x, centroid(p).x, 1e-12 * std::max(1.0, std::abs(c.x)));
    EXPECT_NEAR(ov.centroid.y, centroid(p).y, 1e-12 * std::max(1.0, std::abs(c.y)));
  }
}

TEST(OverlapHard, OneInsideTheOther) {
  const Polygon outer = regular_polygon(7, 1.0, {0.2, -0.1}, 0.3);
  const Polygon inner = regular_polygon(5, 0.3, {0.4, 0.1}, 1.0);
  const Overlap ov = check_both_orders(outer, inner);
  EXPECT_NEAR(ov.area, area(inner), 1e-15);
  EXPECT_NEAR(ov.centroid.x, 0.4, 1e-15);
  EXPECT_NEAR(ov.centroid.y, 0.1, 1e-15);
  EXPECT_EQ(ov.n_crossings, 0);
  Overlap rev;
  ASSERT_TRUE(convex_overlap(inner, outer, rev));
  EXPECT_EQ(rev.n_crossings, 0);
}

TEST(OverlapHard, CrossedSlivers) {
  // Two needles of aspect 1e-6 crossing at various angles: a tiny parallelogram with 4 crossings.
  const Polygon needle = rectangle(1.0, 1e-6);
  for (double angle : {kPi / 2, 0.7, 0.01, 1e-4}) {
    SCOPED_TRACE(angle);
    const Polygon other = rotated(needle, angle);
    const Overlap ov = check_both_orders(needle, other);
    EXPECT_NEAR(ov.area, 1e-12 / std::sin(angle), 1e-9 * 1e-12 / std::sin(angle));
    check_generic_crossings(needle, other, ov);
    EXPECT_EQ(ov.n_crossings, 4);
  }
}

TEST(OverlapHard, HugeAndTinyCoordinates) {
  for (const auto& [c, size] : {std::pair{Vec2{1e6, -1e6}, 1e-3}, std::pair{Vec2{0.0, 0.0}, 1e-6},
                                std::pair{Vec2{1e-3, 2e-3}, 1e-6}, std::pair{Vec2{-1e6, 3e5}, 1.0}}) {
    SCOPED_TRACE(testing::Message() << c.x << " " << size);
    const Polygon a = rectangle(size, size, c);
    const Polygon b = rectangle(size, size, c + Vec2{0.25 * size, 0.5 * size});
    const Overlap ov = check_both_orders(a, b);
    const double ulp_area = 8.0 * kEps * std::max({std::abs(c.x), std::abs(c.y), size}) * size;
    EXPECT_NEAR(ov.area, 0.375 * size * size, ulp_area);
    expect_crossings_are(ov, c + Vec2{0.5 * size, 0.0}, c + Vec2{-0.25 * size, 0.5 * size},
                         1e-9 * size + ulp_area / size);
  }
}

TEST(OverlapHard, LargePolygonsBeyondTheStackBuffers) {
  // Fine discretisations (e.g. of a disc) exceed the kernel's fixed stack buffers and take its heap path.
  Rng rng(29);
  for (int k = 0; k < 50; ++k) {
    SCOPED_TRACE(k);
    const Polygon a = regular_polygon(rng.uniform_int(40, 300), 1.0, {}, rng.uniform(0.0, 1.0));
    const Polygon b = random_convex(rng, rng.uniform_int(30, 200), 0.8, 0.6, {rng.uniform(-1.5, 1.5), 0.3});
    check_both_orders(a, b);
    Overlap ov;
    ASSERT_TRUE(halfplane_overlap(a, {0.0, 0.2}, {0.0, 1.0}, ov));
    EXPECT_EQ(ov.n_crossings, 2);
  }
}

TEST(OverlapHard, InvalidInputsGiveNoOverlap) {
  const Polygon sq = rectangle(1.0, 1.0);
  const Polygon none;
  const Polygon segment{{-1.0, 0.0}, {1.0, 0.0}};
  const Polygon point{{0.0, 0.0}};
  for (const Polygon* bad : {&none, &segment, &point}) {
    EXPECT_FALSE(overlaps(sq, *bad));
    EXPECT_FALSE(overlaps(*bad, sq));
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Overlap ov;
  convex_overlap(sq, Polygon{{0.0, 0.0}, {nan, 0.0}, {0.0, 1.0}}, ov);  // must not crash; result unspecified
  EXPECT_FALSE(halfplane_overlap(none, {0.0, 0.0}, {0.0, 1.0}, ov));
}

TEST(OverlapHard, HalfPlaneAgainstBoost) {
  Rng rng(23);
  for (int k = 0; k < 2000; ++k) {
    SCOPED_TRACE(k);
    const Polygon p = random_particle(rng, rng.uniform(0.1, 1.0), rng.uniform(0.05, 1.0), {0.0, 0.0});
    const double th = rng.uniform(0.0, 2.0 * kPi);
    const Vec2 n{std::cos(th), std::sin(th)};
    const Vec2 point = rng.uniform(-1.0, 1.0) * n;
    // The wall's half-plane as a big square behind the line.
    const Vec2 t = perp(n);
    const Polygon wall{point + 10.0 * t, point - 10.0 * t, point - 10.0 * t - 20.0 * n,
                       point + 10.0 * t - 20.0 * n};
    const Reference ref = boost_overlap(make_ccw(wall), p);
    Overlap ov;
    const bool hit = halfplane_overlap(p, point, n, ov);
    EXPECT_NEAR(hit ? ov.area : 0.0, ref.area, 1e-12);
    if (hit && ref.area > 1e-9) {
      EXPECT_NEAR(ov.centroid.x, ref.centroid.x, 1e-9);
      EXPECT_NEAR(ov.centroid.y, ref.centroid.y, 1e-9);
    }
    if (hit && ov.area < area(p) * (1.0 - 1e-9) && ov.area > 1e-9) {
      EXPECT_EQ(ov.n_crossings, 2);
      EXPECT_NEAR(dot(ov.p1 - point, n), 0.0, 1e-14);
      EXPECT_NEAR(dot(ov.p2 - point, n), 0.0, 1e-14);
      EXPECT_LE(distance_to_boundary(ov.p1, p), 1e-14);
      EXPECT_LE(distance_to_boundary(ov.p2, p), 1e-14);
    }
    if (testing::Test::HasFailure()) break;
  }
}
