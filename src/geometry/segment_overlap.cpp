#include "geometry/segment_overlap.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace talus {
namespace {

// Keeps the part of in[0, n) where side(x) = dot(dir, x - o) * sign >= 0 (Sutherland-Hodgman against one
// line); out must hold n + 1 vertices (a convex polygon gains at most one). Returns the output size.
std::size_t clip(const Vec2* in, std::size_t n, Vec2 o, Vec2 dir, double sign, Vec2* out) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p = in[i];
    const Vec2 q = in[i + 1 == n ? 0 : i + 1];
    const double dp = sign * dot(dir, p - o);
    const double dq = sign * dot(dir, q - o);
    if (dp >= 0.0) out[k++] = p;
    if ((dp >= 0.0) != (dq >= 0.0)) out[k++] = p + (dp / (dp - dq)) * (q - p);
  }
  return k;
}

// Where the boundary of the convex polygon crosses the segment line, as parameters s along a -> b
// (s = 0 at a, 1 at b): the interval [lo, hi] of the line inside the polygon. False if the polygon does
// not cross the line.
bool line_interval(std::span<const Vec2> poly, const SegmentRegion& r, double& lo, double& hi) {
  const Vec2 e = r.b - r.a;
  const double ee = dot(e, e);
  lo = 1.0;
  hi = 0.0;
  bool any = false;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p = poly[i];
    const Vec2 q = poly[i + 1 == n ? 0 : i + 1];
    const double dp = dot(r.normal, p - r.a);
    const double dq = dot(r.normal, q - r.a);
    // A vertex on the line counts once (as the start of its edge); an edge counts where it changes side.
    const bool crosses = dp != 0.0 && dq != 0.0 && (dp > 0.0) != (dq > 0.0);
    if (dp != 0.0 && !crosses) continue;
    const Vec2 x = dp == 0.0 ? p : p + (dp / (dp - dq)) * (q - p);
    const double s = dot(x - r.a, e) / ee;
    if (!any || s < lo) lo = s;
    if (!any || s > hi) hi = s;
    any = true;
  }
  return any;
}

bool finish(const Vec2* poly, std::size_t n, std::span<const Vec2> polygon, const SegmentRegion& r,
            SegmentOverlap& out) {
  out = SegmentOverlap{};
  if (n < 3) return false;
  const Vec2 o = poly[0];
  double twice = 0.0;
  Vec2 acc{};
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Vec2 a = poly[i] - o;
    const Vec2 b = poly[i + 1] - o;
    const double w = cross(a, b);
    twice += w;
    acc += w * (a + b);
  }
  if (!(twice > 0.0)) return false;
  out.area = 0.5 * twice;
  out.centroid = o + acc / (3.0 * twice);
  out.chord_a = out.chord_b = out.centroid;
  double lo = 0.0, hi = 0.0;
  if (line_interval(polygon, r, lo, hi)) {
    lo = std::max(lo, 0.0);
    hi = std::min(hi, 1.0);
    if (hi > lo) {
      const Vec2 e = r.b - r.a;
      out.chord_a = r.a + lo * e;
      out.chord_b = r.a + hi * e;
      out.chord = (hi - lo) * std::sqrt(length_squared(e));
    }
  }
  return true;
}

}  // namespace

bool segment_overlap(std::span<const Vec2> polygon, const SegmentRegion& r, SegmentOverlap& out) {
  const std::size_t n = polygon.size();
  out = SegmentOverlap{};
  if (n < 3) return false;
  // Most polygons a caller tries lie wholly in front of the line, or beyond an end: one pass over the
  // vertices settles that without a clip.
  bool in_front = true, before_a = true, after_b = true;
  for (const Vec2 v : polygon) {
    in_front = in_front && dot(r.normal, v - r.a) >= 0.0;
    before_a = before_a && dot(r.end_a, v - r.a) <= 0.0;
    after_b = after_b && dot(r.end_b, v - r.b) >= 0.0;
  }
  if (in_front || before_a || after_b) return false;
  // Three clips add at most three vertices. Particles have at most 64 (breakage.max_vertices): the stack
  // holds those, larger polygons go to the heap.
  constexpr std::size_t kStack = 72;
  Vec2 s0[kStack];
  Vec2 s1[kStack];
  std::vector<Vec2> h0, h1;
  Vec2* b0 = s0;
  Vec2* b1 = s1;
  if (n + 3 > kStack) {
    h0.resize(n + 3);
    h1.resize(n + 3);
    b0 = h0.data();
    b1 = h1.data();
  }
  std::size_t m = clip(polygon.data(), n, r.a, r.normal, -1.0, b0);
  m = clip(b0, m, r.a, r.end_a, 1.0, b1);
  m = clip(b1, m, r.b, r.end_b, -1.0, b0);
  return finish(b0, m, polygon, r, out);
}

}  // namespace talus
