#include "geometry/hull.hpp"

#include <algorithm>

namespace talus {

Polygon convex_hull(std::span<const Vec2> points) {
  Polygon pts(points.begin(), points.end());
  std::sort(pts.begin(), pts.end(), [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  pts.erase(std::unique(pts.begin(), pts.end(), [](Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }),
            pts.end());
  if (pts.size() < 3) return pts;
  // Lower chain left to right, then upper chain right to left; a point is dropped while the last two kept
  // points and it do not make a strict left turn (so collinear points are dropped too).
  Polygon hull(2 * pts.size());
  std::size_t k = 0;
  auto turn = [&](Vec2 p) { return cross(hull[k - 1] - hull[k - 2], p - hull[k - 2]); };
  for (const Vec2 p : pts) {
    while (k >= 2 && turn(p) <= 0.0) --k;
    hull[k++] = p;
  }
  const std::size_t lower = k + 1;
  for (std::size_t i = pts.size() - 1; i-- > 0;) {
    while (k >= lower && turn(pts[i]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);  // the last point repeats the first
  return hull;
}

}  // namespace talus
