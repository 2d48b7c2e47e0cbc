#include "geometry/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace talus {

double signed_area(std::span<const Vec2> p) {
  if (p.size() < 3) return 0.0;
  const Vec2 o = p[0];
  double twice = 0.0;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) twice += cross(p[i] - o, p[i + 1] - o);
  return 0.5 * twice;
}

Vec2 centroid(std::span<const Vec2> p) {
  if (p.empty()) return {};
  const Vec2 o = p[0];
  double twice_area = 0.0;
  Vec2 acc{};
  // Fan of triangles (o, p[i], p[i+1]); each contributes its area times its centroid.
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const Vec2 a = p[i] - o;
    const Vec2 b = p[i + 1] - o;
    const double w = cross(a, b);
    twice_area += w;
    acc += w * (a + b);
  }
  if (twice_area == 0.0) {
    Vec2 mean{};
    for (Vec2 v : p) mean += v - o;
    return o + mean / static_cast<double>(p.size());
  }
  return o + acc / (3.0 * twice_area);
}

double polar_moment(std::span<const Vec2> p) {
  if (p.size() < 3) return 0.0;
  const Vec2 c = centroid(p);
  // About the centroid directly: each fan triangle (c, a, b) contributes
  // cross(a, b) / 12 * (|a|^2 + a.b + |b|^2).
  double j = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 a = p[i] - c;
    const Vec2 b = p[(i + 1) % p.size()] - c;
    j += cross(a, b) * (dot(a, a) + dot(a, b) + dot(b, b));
  }
  return std::abs(j) / 12.0;
}

Aabb bounding_box(std::span<const Vec2> p) {
  Aabb box{p[0], p[0]};
  for (Vec2 v : p) {
    box.lo.x = std::min(box.lo.x, v.x);
    box.lo.y = std::min(box.lo.y, v.y);
    box.hi.x = std::max(box.hi.x, v.x);
    box.hi.y = std::max(box.hi.y, v.y);
  }
  return box;
}

double min_feret_width(std::span<const Vec2> p) {
  const std::size_t n = p.size();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = p[i];
    const Vec2 e = p[(i + 1) % n] - a;
    const double len = length(e);
    if (len == 0.0) continue;
    double far = 0.0;
    for (Vec2 v : p) far = std::max(far, std::abs(cross(e, v - a)) / len);
    best = std::min(best, far);
  }
  return std::isfinite(best) ? best : 0.0;
}

double bounding_radius(std::span<const Vec2> p, Vec2 about) {
  double r2 = 0.0;
  for (Vec2 v : p) r2 = std::max(r2, length_squared(v - about));
  return std::sqrt(r2);
}

const char* describe(PolygonIssue issue) {
  switch (issue) {
    case PolygonIssue::kNone:
      return "valid convex polygon";
    case PolygonIssue::kTooFewVertices:
      return "fewer than 3 vertices";
    case PolygonIssue::kNonFinite:
      return "a vertex coordinate is NaN or infinite";
    case PolygonIssue::kRepeatedVertex:
      return "repeated vertex";
    case PolygonIssue::kZeroArea:
      return "zero area (degenerate polygon)";
    case PolygonIssue::kNonConvex:
      return "not convex or self-intersecting";
  }
  return "unknown";
}

PolygonIssue check_convex(std::span<const Vec2> p) {
  const std::size_t n = p.size();
  if (n < 3) return PolygonIssue::kTooFewVertices;
  double scale = 0.0;
  for (Vec2 v : p) {
    if (!std::isfinite(v.x) || !std::isfinite(v.y)) return PolygonIssue::kNonFinite;
  }
  const Aabb box = bounding_box(p);
  scale = std::max(box.hi.x - box.lo.x, box.hi.y - box.lo.y);
  for (std::size_t i = 0; i < n; ++i) {
    if (length(p[(i + 1) % n] - p[i]) <= 1e-12 * scale) return PolygonIssue::kRepeatedVertex;
  }
  const double a = signed_area(p);
  if (std::abs(a) <= 1e-12 * scale * scale) return PolygonIssue::kZeroArea;
  const double sign = a > 0.0 ? 1.0 : -1.0;
  // Every turn must go the polygon's way (collinear allowed), and the edge directions must wind
  // exactly once: the sum of the turning angles is 2 pi for a simple convex polygon.
  double turning = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 e0 = p[(i + 1) % n] - p[i];
    const Vec2 e1 = p[(i + 2) % n] - p[(i + 1) % n];
    const double c = cross(e0, e1);
    if (sign * c < -1e-12 * length(e0) * length(e1)) return PolygonIssue::kNonConvex;
    turning += std::atan2(sign * c, dot(e0, e1));
  }
  if (std::abs(turning - 2.0 * std::numbers::pi) > 1e-6) return PolygonIssue::kNonConvex;
  return PolygonIssue::kNone;
}

bool is_ccw(std::span<const Vec2> p) {
  return signed_area(p) > 0.0;
}

Polygon make_ccw(Polygon p) {
  if (!is_ccw(p)) std::reverse(p.begin(), p.end());
  return p;
}

Polygon transformed(std::span<const Vec2> p, double c, double s, Vec2 t) {
  Polygon out;
  out.reserve(p.size());
  for (Vec2 v : p) out.push_back(rotate(v, c, s) + t);
  return out;
}

bool contains(std::span<const Vec2> p, Vec2 q) {
  bool inside = false;
  const std::size_t n = p.size();
  for (std::size_t k = 0, prev = n - 1; k < n; prev = k++) {
    const Vec2 a = p[prev];
    const Vec2 b = p[k];
    // The edge straddles the ray's line (half-open in y, so a vertex on the line counts once) and crosses
    // it to the right of q.
    if ((a.y > q.y) != (b.y > q.y) && q.x < a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y)) inside = !inside;
  }
  return inside;
}

Polygon regular_polygon(int n, double r, Vec2 c, double phase) {
  Polygon out;
  out.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double th = phase + 2.0 * std::numbers::pi * i / n;
    out.push_back(c + Vec2{r * std::cos(th), r * std::sin(th)});
  }
  return out;
}

Polygon rectangle(double width, double height, Vec2 c) {
  const double hw = 0.5 * width;
  const double hh = 0.5 * height;
  return {c + Vec2{-hw, -hh}, c + Vec2{hw, -hh}, c + Vec2{hw, hh}, c + Vec2{-hw, hh}};
}

}  // namespace talus
