// The unsplittability certificate: closed forms (thin strips, discs that are too small, the square's
// diagonal cut), and random convex polygons near the threshold against an independent dense search over
// cut lines. A "no" must never meet a cut the search finds with both parts wide enough; a "yes" must be
// confirmed by the search.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "core/rng.hpp"
#include "geometry/polygon.hpp"
#include "geometry/split.hpp"
#include "geometry/splittable.hpp"

using namespace talus;

namespace {

constexpr double kPi = std::numbers::pi;

// The best cut a dense search finds: the largest min(width left, width right) over `angles` directions
// and `offsets` positions of the line across the polygon, through split_by_line (the crusher's own cut).
double best_cut(const Polygon& p, int angles, int offsets) {
  double best = 0.0;
  Vec2 o{};
  for (Vec2 v : p) o += v;
  o = o / static_cast<double>(p.size());
  for (int a = 0; a < angles; ++a) {
    const double th = kPi * (a + 0.5) / angles;
    const Vec2 n{std::cos(th), std::sin(th)};
    double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
    for (Vec2 v : p) {
      lo = std::min(lo, dot(n, v - o));
      hi = std::max(hi, dot(n, v - o));
    }
    for (int k = 1; k < offsets; ++k) {
      const double c = lo + (hi - lo) * k / offsets;
      const auto cut = split_by_line(p, o + c * n, {-n.y, n.x});
      if (cut) best = std::max(best, std::min(min_feret_width(cut->left), min_feret_width(cut->right)));
    }
  }
  return best;
}

Polygon random_convex(Rng& rng, int n, double r, double aspect) {
  for (;;) {
    std::vector<double> th(static_cast<std::size_t>(n));
    for (double& t : th) t = rng.uniform(0.0, 2.0 * kPi);
    std::sort(th.begin(), th.end());
    Polygon p;
    for (double t : th) p.push_back({r * std::cos(t), r * aspect * std::sin(t)});
    if (check_convex(p) == PolygonIssue::kNone && is_ccw(p)) return p;
  }
}

}  // namespace

TEST(Splittable, ThinStripsAndSmallBodiesCannotSplit) {
  // Every part of a strip is at most as wide as the strip.
  EXPECT_EQ(splittable(rectangle(0.9, 10.0), 1.0), Splittable::kNo);
  EXPECT_EQ(splittable(rectangle(10.0, 0.99), 1.0), Splittable::kNo);
  // Diameter below twice the limit: no direction leaves room for two parts.
  EXPECT_EQ(splittable(regular_polygon(7, 0.99, {3.0, -2.0}), 1.0), Splittable::kNo);
}

TEST(Splittable, CrosswiseAndDiagonalCuts) {
  // A 1.2 x 2.1 strip cut across its middle: two 1.2 x 1.05 halves, both wider than 1.
  EXPECT_EQ(splittable(rectangle(1.2, 2.1), 1.0), Splittable::kYes);
  // A square of side a cut along its diagonal: two right triangles of width a / sqrt(2); a = 1.5 gives
  // 1.06 > 1 (while any cut parallel to a side leaves a part at most 0.75 wide).
  EXPECT_EQ(splittable(rectangle(1.5, 1.5), 1.0), Splittable::kYes);
  // Side 1.42: only cuts within a small angle of a diagonal reach 1.004, and the diagonals lie on the
  // proof's box edges (45 and 135 degrees), where each box's bound must cover angles off its centre.
  EXPECT_EQ(splittable(rectangle(1.42, 1.42), 1.0), Splittable::kYes);
  // A square of side 1.3: the diagonal gives 0.92, and the dense search finds nothing at 1.
  const Polygon sq = rectangle(1.3, 1.3);
  EXPECT_LT(best_cut(sq, 360, 200), 1.0);
  EXPECT_EQ(splittable(sq, 1.0), Splittable::kNo);
}

TEST(Splittable, AgreesWithADenseSearchNearTheThreshold) {
  Rng rng(20261213);
  int no = 0, yes = 0, unknown = 0;
  for (int k = 0; k < 300; ++k) {
    SCOPED_TRACE(testing::Message() << "polygon " << k);
    const Polygon p = random_convex(rng, rng.uniform_int(3, 10), 1.0, rng.uniform(0.3, 1.0));
    // Limits around the body's own scale: from clearly splittable to clearly not.
    const double w = min_feret_width(p) * rng.uniform(0.55, 1.0);
    const Splittable v = splittable(p, w);
    const double found = best_cut(p, 120, 80);
    if (v == Splittable::kNo) {
      ++no;
      EXPECT_LT(found, w) << "a cut splits what was proven unsplittable";
    } else if (v == Splittable::kYes) {
      ++yes;
      // The search is coarser than the kernel's own central cuts, so it may fall a little short.
      EXPECT_GE(found, 0.97 * w);
    } else {
      ++unknown;
    }
  }
  // The sample exercises both verdicts, and the proof rarely runs out of budget.
  EXPECT_GT(no, 70);
  EXPECT_GT(yes, 120);
  EXPECT_LT(unknown, 15);
}

TEST(Splittable, MovedPolygonGetsNoContradictingVerdict) {
  Rng rng(5);
  for (int k = 0; k < 100; ++k) {
    const Polygon p = random_convex(rng, 6, 1e-3, 0.7);
    const double w = min_feret_width(p) * rng.uniform(0.5, 0.9);
    const Splittable v = splittable(p, w);
    if (v == Splittable::kUnknown) continue;
    const double phi = rng.uniform(0.0, 2.0 * kPi);
    const Polygon q = transformed(p, std::cos(phi), std::sin(phi), {0.05, -0.03});
    // The proof's boxes fall differently in the moved frame, so a verdict near the threshold may become
    // unknown; a contradiction is a bug.
    const Splittable u = splittable(q, w);
    if (u != Splittable::kUnknown) {
      EXPECT_EQ(u, v) << "polygon " << k;
    }
  }
}

TEST(Splittable, DegenerateInputIsUnknown) {
  EXPECT_EQ(splittable(Polygon{{0.0, 0.0}, {1.0, 0.0}}, 1.0), Splittable::kUnknown);
  EXPECT_EQ(splittable(rectangle(1.0, 1.0), 0.0), Splittable::kUnknown);
  EXPECT_EQ(splittable(rectangle(1.0, 1.0), std::nan("")), Splittable::kUnknown);
}
