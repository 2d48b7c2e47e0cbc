#include "geometry/splittable.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "geometry/polygon.hpp"

namespace talus {
namespace {

// The polygon, its reference point and the clip scratch of one proof.
struct Shape {
  std::span<const Vec2> poly;
  Vec2 o;                    // vertex mean, m
  double radius = 0.0;       // largest |x - o| (widened by 1e-12 of itself), m
  std::vector<Vec2> clip;    // scratch
  std::vector<double> side;  // scratch
  int evaluations = 0;
};

// Min Feret width of the part of the polygon with sign (n . (x - o) - c) <= 0 (sign +1: below the line,
// -1: above), by one Sutherland-Hodgman pass. An empty or degenerate part has width 0.
double part_width(Shape& s, Vec2 n, double c, double sign) {
  ++s.evaluations;
  const std::size_t m = s.poly.size();
  s.side.resize(m);
  for (std::size_t i = 0; i < m; ++i) s.side[i] = sign * (dot(n, s.poly[i] - s.o) - c);
  s.clip.clear();
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t j = i + 1 == m ? 0 : i + 1;
    const double di = s.side[i], dj = s.side[j];
    if (di <= 0.0) s.clip.push_back(s.poly[i]);
    if ((di < 0.0 && dj > 0.0) || (di > 0.0 && dj < 0.0)) {
      const double t = di / (di - dj);
      s.clip.push_back(s.poly[i] + t * (s.poly[j] - s.poly[i]));
    }
  }
  return s.clip.size() < 3 ? 0.0 : min_feret_width(s.clip);
}

struct Box {
  double theta0, theta1;  // rad
  double c0, c1;          // m
};

}  // namespace

Splittable splittable(std::span<const Vec2> poly, double min_width, int max_evaluations) {
  if (poly.size() < 3 || !(min_width > 0.0)) return Splittable::kUnknown;
  Shape s;
  s.poly = poly;
  for (Vec2 v : poly) s.o += v;
  s.o = s.o / static_cast<double>(poly.size());
  for (Vec2 v : poly) s.radius = std::max(s.radius, length(v - s.o));
  s.radius *= 1.0 + 1e-12;
  const double no_cut = min_width * (1.0 - 1e-9);  // proven boxes: every cut leaves a part below this
  const double cut_ok = min_width * (1.0 + 1e-9);  // a splitting cut: both parts at least this
  // A cut needs both parts at least min_width wide along its normal, so the polygon's extent along it at
  // least 2 min_width; the diameter bounds every extent.
  double diameter2 = 0.0;
  for (Vec2 u : poly)
    for (Vec2 v : poly) diameter2 = std::max(diameter2, length_squared(u - v));
  if (!(std::sqrt(diameter2) * (1.0 + 1e-12) >= 2.0 * no_cut)) return Splittable::kNo;
  // The initial boxes: 16 angle intervals, each with every offset at which its lines meet the polygon.
  std::vector<Box> stack;
  constexpr int kAngles = 16;
  for (int k = kAngles - 1; k >= 0; --k) {
    const double t0 = std::numbers::pi * k / kAngles, t1 = std::numbers::pi * (k + 1) / kAngles;
    const double tm = 0.5 * (t0 + t1);
    const Vec2 n{std::cos(tm), std::sin(tm)};
    double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
    for (Vec2 v : poly) {
      lo = std::min(lo, dot(n, v - s.o));
      hi = std::max(hi, dot(n, v - s.o));
    }
    const double eps = s.radius * 0.5 * (t1 - t0);
    stack.push_back({t0, t1, lo - eps, hi + eps});
  }
  while (!stack.empty()) {
    if (s.evaluations >= max_evaluations) return Splittable::kUnknown;
    const Box b = stack.back();
    stack.pop_back();
    const double tm = 0.5 * (b.theta0 + b.theta1);
    const Vec2 n{std::cos(tm), std::sin(tm)};
    const double eps = s.radius * 0.5 * (b.theta1 - b.theta0);
    const double below = part_width(s, n, b.c1 + eps, 1.0);
    if (below < no_cut) continue;
    const double above = part_width(s, n, b.c0 - eps, -1.0);
    if (above < no_cut) continue;
    // Not proven: try the box's central cut, then halve the box.
    const double cm = 0.5 * (b.c0 + b.c1);
    if (std::min(part_width(s, n, cm, 1.0), part_width(s, n, cm, -1.0)) >= cut_ok) return Splittable::kYes;
    if (s.radius * (b.theta1 - b.theta0) > b.c1 - b.c0) {
      stack.push_back({b.theta0, tm, b.c0, b.c1});
      stack.push_back({tm, b.theta1, b.c0, b.c1});
    } else {
      stack.push_back({b.theta0, b.theta1, b.c0, cm});
      stack.push_back({b.theta0, b.theta1, cm, b.c1});
    }
  }
  return Splittable::kNo;
}

}  // namespace talus
