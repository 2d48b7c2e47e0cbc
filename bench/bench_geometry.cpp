// Narrow-phase cost: convex_overlap on the vertex counts of DEM particles, both when the polygons do
// overlap and when only their bounding boxes do (the broad phase hands over such pairs too), and the
// breakage cut. Inputs are fixed rotations of irregular polygons so every iteration does the same work.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "geometry/intersection.hpp"
#include "geometry/polygon.hpp"
#include "geometry/split.hpp"

namespace {

using namespace talus;

// An irregular convex n-gon: a regular one with its vertex angles jittered deterministically.
Polygon particle(int n, double r, Vec2 c, double phase) {
  Polygon p;
  for (int i = 0; i < n; ++i) {
    const double th = phase + 2.0 * std::numbers::pi * (i + 0.3 * std::sin(1.7 * i)) / n;
    p.push_back(c + Vec2{r * std::cos(th), 0.8 * r * std::sin(th)});
  }
  return p;
}

double overlap_area(const Polygon& a, const Polygon& b) {
  Overlap ov;
  return convex_overlap(a, b, ov) ? ov.area : 0.0;
}

// Distance along `dir` at which b (placed at a's centre plus distance * dir) just stops touching a,
// by bisection: overlap area is monotone in the distance for convex shapes moving apart.
double touching_distance(const Polygon& a, const Polygon& b0, Vec2 dir, double target_area) {
  double lo = 0.0;
  double hi = 1.0;  // 1 m: far beyond millimetre particles
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    Polygon b = b0;
    for (Vec2& v : b) v += mid * dir;
    (overlap_area(a, b) > target_area ? lo : hi) = mid;
  }
  return hi;
}

// A DEM-like pair: overlapping by ~1 % of the particle area, or disjoint by 2 % of the size along the
// diagonal while their bounding boxes still overlap (such pairs reach the narrow phase too).
std::pair<Polygon, Polygon> dem_pair(int n, bool overlapping) {
  const Polygon a = particle(n, 1e-3, {0.0, 0.0}, 0.1);
  const Polygon b0 = particle(n, 1e-3, {0.0, 0.0}, 0.7);
  const Vec2 dir = overlapping ? normalized(Vec2{1.0, 0.1}) : normalized(Vec2{1.0, 0.8});
  const double d =
      overlapping ? touching_distance(a, b0, dir, 0.01 * area(a)) : touching_distance(a, b0, dir, 0.0) + 2e-5;
  Polygon b = b0;
  for (Vec2& v : b) v += d * dir;
  return {a, b};
}

void BM_ConvexOverlap(benchmark::State& state) {
  const auto [a, b] = dem_pair(static_cast<int>(state.range(0)), state.range(1) != 0);
  const Aabb ba = bounding_box(a);
  const Aabb bb = bounding_box(b);
  const bool boxes = ba.lo.x <= bb.hi.x && bb.lo.x <= ba.hi.x && ba.lo.y <= bb.hi.y && bb.lo.y <= ba.hi.y;
  Overlap ov;
  for (auto _ : state) {
    benchmark::DoNotOptimize(convex_overlap(a, b, ov));
    benchmark::DoNotOptimize(ov);
  }
  const bool hit = convex_overlap(a, b, ov);
  state.SetLabel(hit ? "overlap" : (boxes ? "disjoint, boxes overlap" : "disjoint boxes (setup error)"));
  state.counters["overlap_rel"] = ov.area / area(a);
}
BENCHMARK(BM_ConvexOverlap)->ArgsProduct({{6, 8}, {1, 0}})->ArgNames({"n", "overlapping"});

void BM_HalfplaneOverlap(benchmark::State& state) {
  const Polygon a = particle(static_cast<int>(state.range(0)), 1e-3, {0.0, 0.9e-3}, 0.1);
  Overlap ov;
  for (auto _ : state) {
    benchmark::DoNotOptimize(halfplane_overlap(a, {0.0, 0.0}, {0.0, 1.0}, ov));
    benchmark::DoNotOptimize(ov);
  }
}
BENCHMARK(BM_HalfplaneOverlap)->Arg(6)->Arg(8);

void BM_SplitByLine(benchmark::State& state) {
  const Polygon a = particle(static_cast<int>(state.range(0)), 1e-3, {0.0, 0.0}, 0.1);
  for (auto _ : state) {
    auto s = split_by_line(a, {1e-4, 0.0}, {0.3, 1.0});
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_SplitByLine)->Arg(6)->Arg(8);

}  // namespace

BENCHMARK_MAIN();
