// The geometry kernel checked against independent references: Boost.Geometry for overlaps and splits
// (test-only dependency), brute-force sampling for the Feret width, closed forms and a differently
// organised triangle-fan sum for the polar moment, plus the degenerate inputs a DEM meets in practice.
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

using namespace talus;

namespace {

namespace bg = boost::geometry;
using BPoint = bg::model::d2::point_xy<double>;
using BPoly = bg::model::polygon<BPoint, false, true>;  // counter-clockwise, closed ring
using BMulti = bg::model::multi_polygon<BPoly>;

constexpr double kPi = std::numbers::pi;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// The reference works in a local frame: relative to `origin` and divided by a power of two near the
// polygons' size, so both steps are exact. Boost's own round-off then stays negligible for coordinates
// of 1e6 m, and its absolute epsilons (which misjudge micrometre-sized input) see unit-sized polygons.
struct Frame {
  Vec2 origin;
  int exponent = 0;  // local = (x - origin) * 2^-exponent
};

Frame frame_for(std::span<const Vec2> a, std::span<const Vec2> b) {
  const Aabb ba = bounding_box(a);
  const Aabb bb = bounding_box(b);
  const double extent =
      std::max({ba.hi.x - ba.lo.x, ba.hi.y - ba.lo.y, bb.hi.x - bb.lo.x, bb.hi.y - bb.lo.y});
  int e = 0;
  std::frexp(extent, &e);
  return {a[0], e};
}

BPoly to_boost(std::span<const Vec2> p, const Frame& f) {
  BPoly out;
  for (Vec2 v : p)
    out.outer().emplace_back(std::ldexp(v.x - f.origin.x, -f.exponent),
                             std::ldexp(v.y - f.origin.y, -f.exponent));
  out.outer().push_back(out.outer().front());
  return out;
}

struct Reference {
  double area = 0.0;
  Vec2 centroid;
};

Reference reference_area(const BMulti& result, const Frame& f) {
  Reference ref;
  ref.area = std::ldexp(bg::area(result), 2 * f.exponent);
  if (ref.area > 0.0) {
    BPoint c{0.0, 0.0};
    bg::centroid(result, c);
    ref.centroid = Vec2{std::ldexp(c.x(), f.exponent), std::ldexp(c.y(), f.exponent)} + f.origin;
  }
  return ref;
}

Reference boost_overlap(std::span<const Vec2> a, std::span<const Vec2> b) {
  const Frame f = frame_for(a, b);
  BMulti result;
  bg::intersection(to_boost(a, f), to_boost(b, f), result);
  return reference_area(result, f);
}

double max_coordinate(std::span<const Vec2> p) {
  double s = 0.0;
  for (Vec2 v : p) s = std::max({s, std::abs(v.x), std::abs(v.y)});
  return s;
}

double perimeter(std::span<const Vec2> p) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) s += length(p[(i + 1) % p.size()] - p[i]);
  return s;
}

double distance_to_segment(Vec2 x, Vec2 s0, Vec2 s1) {
  const Vec2 e = s1 - s0;
  const double l2 = length_squared(e);
  const double t = l2 > 0.0 ? std::clamp(dot(x - s0, e) / l2, 0.0, 1.0) : 0.0;
  return length(x - (s0 + t * e));
}

double distance_to_boundary(Vec2 x, std::span<const Vec2> p) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i)
    d = std::min(d, distance_to_segment(x, p[i], p[(i + 1) % p.size()]));
  return d;
}

// Smallest distance from a vertex of either polygon to the other's boundary: when it is well above
// round-off, the boundaries cross transversally and the crossing count is unambiguous.
double vertex_clearance(std::span<const Vec2> a, std::span<const Vec2> b) {
  double d = std::numeric_limits<double>::infinity();
  for (Vec2 v : a) d = std::min(d, distance_to_boundary(v, b));
  for (Vec2 v : b) d = std::min(d, distance_to_boundary(v, a));
  return d;
}

// Brute-force boundary crossings: every pair of edges that properly intersect (generic inputs only).
std::vector<Vec2> brute_force_crossings(std::span<const Vec2> a, std::span<const Vec2> b) {
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Vec2 a0 = a[i];
    const Vec2 a1 = a[(i + 1) % a.size()];
    for (std::size_t j = 0; j < b.size(); ++j) {
      const Vec2 b0 = b[j];
      const Vec2 b1 = b[(j + 1) % b.size()];
      const double s0 = cross(a1 - a0, b0 - a0);
      const double s1 = cross(a1 - a0, b1 - a0);
      const double t0 = cross(b1 - b0, a0 - b0);
      const double t1 = cross(b1 - b0, a1 - b0);
      if ((s0 > 0.0) == (s1 > 0.0) || (t0 > 0.0) == (t1 > 0.0)) continue;
      out.push_back(a0 + (t0 / (t0 - t1)) * (a1 - a0));
    }
  }
  return out;
}

// Random convex polygon: n vertices at sorted random angles on an ellipse of semi-axes `size` and
// `size * aspect`, rotated and centred at c. Regenerated until check_convex accepts it (a rare draw has
// all vertices bunched on a tiny arc).
Polygon random_convex(Rng& rng, int n, double size, double aspect, Vec2 c) {
  for (;;) {
    std::vector<double> th(static_cast<std::size_t>(n));
    for (double& t : th) t = rng.uniform(0.0, 2.0 * kPi);
    std::sort(th.begin(), th.end());
    const double phi = rng.uniform(0.0, 2.0 * kPi);
    Polygon p;
    for (double t : th)
      p.push_back(c +
                  rotate({size * std::cos(t), size * aspect * std::sin(t)}, std::cos(phi), std::sin(phi)));
    if (check_convex(p) == PolygonIssue::kNone && is_ccw(p)) return p;
  }
}

// A random polygon of the DEM's kind: mostly irregular, sometimes regular (which makes parallel edges).
Polygon random_particle(Rng& rng, double size, double aspect, Vec2 c) {
  const int n = rng.uniform_int(3, 12);
  if (rng.uniform() < 0.2) {
    Polygon p = regular_polygon(n, size, {}, rng.uniform(0.0, 2.0 * kPi));
    for (Vec2& v : p) v = c + Vec2{v.x, v.y * aspect};
    return p;
  }
  return random_convex(rng, n, size, aspect, c);
}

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
    const double ra = rng.uniform(size_lo, size_hi);
    const double rb = rng.uniform(size_lo, size_hi);
    const double aspect_a = std::exp(rng.uniform(std::log(aspect_lo), 0.0));
    const double aspect_b = std::exp(rng.uniform(std::log(aspect_lo), 0.0));
    const double dist = rng.uniform(0.0, 1.2) * (ra + rb);
    const double dir = rng.uniform(0.0, 2.0 * kPi);
    const Polygon a = random_particle(rng, ra, aspect_a, centre);
    const Polygon b = random_particle(rng, rb, aspect_b, centre + dist * Vec2{std::cos(dir), std::sin(dir)});
    const Overlap ov = check_pair(a, b);
    if (ov.area > 0.0) ++stats.overlapping;
    if (ov.area > 0.0 && vertex_clearance(a, b) > 1e-6 * std::min(ra * aspect_a, rb * aspect_b)) {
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

Polygon rotated(const Polygon& p, double angle) {
  return transformed(p, std::cos(angle), std::sin(angle), {});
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
