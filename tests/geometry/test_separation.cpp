// Separating edges (geometry/separation.hpp): a reported edge must mean "no overlap" for convex_overlap
// and for the independent reference (Boost.Geometry), and every pair that is clearly apart must have one
// (two disjoint convex polygons are always separated by an edge of one of them).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/rng.hpp"
#include "geometry/intersection.hpp"
#include "geometry/polygon.hpp"
#include "geometry/separation.hpp"
#include "reference_support.hpp"

using namespace talus;
using namespace talus_test::geometry_reference;

namespace {

Polygon square(Vec2 lower_left, double side) {
  const Vec2 o = lower_left;
  return {o, o + Vec2{side, 0.0}, o + Vec2{side, side}, o + Vec2{0.0, side}};
}

}  // namespace

TEST(Separation, SideBySideSquaresAreSeparatedByTheFacingEdges) {
  const Polygon a = square({0.0, 0.0}, 1.0);
  const Polygon b = square({1.1, 0.0}, 1.0);
  // b's first edge with a outside it is its left edge (from (1.1, 1) to (1.1, 0), edge 3); a's right
  // edge (edge 1) separates too, and is named |b| + 1.
  EXPECT_EQ(find_separating_edge(a, b), 3);
  EXPECT_TRUE(separated_by(a, b, 3));
  EXPECT_TRUE(separated_by(a, b, 4 + 1));
  // Edges that do not separate, and codes that name no edge.
  EXPECT_FALSE(separated_by(a, b, 0));
  EXPECT_FALSE(separated_by(a, b, 4 + 3));
  EXPECT_FALSE(separated_by(a, b, kNoSeparation));
  EXPECT_FALSE(separated_by(a, b, 8));
}

TEST(Separation, TouchingOverlappingAndBarelyApartHaveNone) {
  const Polygon a = square({0.0, 0.0}, 1.0);
  EXPECT_EQ(find_separating_edge(a, square({1.0, 0.0}, 1.0)), kNoSeparation);  // sharing an edge
  EXPECT_EQ(find_separating_edge(a, square({0.5, 0.5}, 1.0)), kNoSeparation);  // overlapping
  EXPECT_EQ(find_separating_edge(a, square({0.2, 0.2}, 0.5)), kNoSeparation);  // inside
  // Apart by less than the margin (1e-12 of the coordinates): not reported, so the clip decides.
  EXPECT_EQ(find_separating_edge(a, square({1.0 + 1e-14, 0.0}, 1.0)), kNoSeparation);
  EXPECT_EQ(find_separating_edge(a, square({1.0 + 1e-9, 0.0}, 1.0)), 3);
}

namespace {

struct SeparationStats {
  int apart = 0;     // pairs the reference finds disjoint, with a clearance well above the margin
  int found = 0;     // ... of which a separating edge was found
  int reported = 0;  // pairs with a separating edge
  int wide = 0;      // ... whose edge still separates with a 1000 times larger coordinate bound
};

// Random pairs (random_pair): sizes in [lo, hi], aspect ratios in [0.1, 1].
SeparationStats run_pairs(std::uint64_t seed, int count, Vec2 centre, double lo, double hi) {
  Rng rng(seed);
  SeparationStats s;
  for (int k = 0; k < count; ++k) {
    SCOPED_TRACE(testing::Message() << "seed " << seed << " pair " << k);
    const RandomPair pair = random_pair(rng, centre, lo, hi, 0.1);
    const Polygon& a = pair.a;
    const Polygon& b = pair.b;
    const double ref_area = boost_overlap(a, b).area;
    const int code = find_separating_edge(a, b);
    if (code != kNoSeparation) {
      ++s.reported;
      Overlap ov;
      EXPECT_FALSE(convex_overlap(a, b, ov));
      EXPECT_FALSE(convex_overlap(b, a, ov));
      EXPECT_EQ(ref_area, 0.0);
      EXPECT_TRUE(separated_by(a, b, code));
      // The DEM's overload with a caller's bound on the coordinates, formed as the step forms it
      // (centroid plus bounding radius of each polygon): the same answer as the exact scale; a larger
      // bound only widens the margin.
      auto reach = [](const Polygon& p) {
        const Vec2 c = centroid(p);
        return std::max(std::abs(c.x), std::abs(c.y)) + bounding_radius(p, c) * (1.0 + 1e-9);
      };
      const double scale = std::max(coordinate_scale(a), coordinate_scale(b));
      EXPECT_TRUE(separated_by(a, b, code, std::max(reach(a), reach(b))));
      if (separated_by(a, b, code, 1e3 * scale)) ++s.wide;
    }
    if (ref_area == 0.0 && vertex_clearance(a, b) > 1e-6 * pair.min_width) {
      ++s.apart;
      if (code != kNoSeparation) ++s.found;
    }
    if (testing::Test::HasFailure()) break;
  }
  return s;
}

}  // namespace

TEST(Separation, RandomPairsAgreeWithTheOverlapKernelAndTheReference) {
  const SeparationStats s = run_pairs(20261222, 6000, {0.0, 0.0}, 0.2, 2.0);
  EXPECT_GT(s.apart, 1500);
  EXPECT_EQ(s.found, s.apart);
  EXPECT_GT(s.wide, 0.9 * s.reported);  // gaps are usually far wider than 1e-9 of the coordinates
}

TEST(Separation, HugeAndTinyCoordinates) {
  // Millimetre particles a thousand kilometres from the origin: the margin (1e-12 of the coordinates,
  // ~2 um here) is above some gaps, which are then left to the clip; none may be reported wrongly.
  const SeparationStats huge = run_pairs(31, 1500, {1e6, -1e6}, 1e-3, 5e-3);
  EXPECT_GT(huge.found, 0.95 * huge.apart);
  EXPECT_GT(huge.apart, 300);
  const SeparationStats tiny = run_pairs(37, 1500, {0.0, 0.0}, 1e-6, 3e-6);
  EXPECT_GT(tiny.apart, 300);
  EXPECT_EQ(tiny.found, tiny.apart);
}
