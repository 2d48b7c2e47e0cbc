#pragma once
// Test support for the geometry kernel's reference checks: Boost.Geometry in an exact local frame, and
// random convex polygons of the DEM's kind (shared by test_reference.cpp and test_reference_split.cpp).
#include <algorithm>
#include <boost/geometry.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <vector>

#include "core/rng.hpp"
#include "geometry/polygon.hpp"

namespace talus_test::geometry_reference {

using namespace talus;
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

inline Frame frame_for(std::span<const Vec2> a, std::span<const Vec2> b) {
  const Aabb ba = bounding_box(a);
  const Aabb bb = bounding_box(b);
  const double extent =
      std::max({ba.hi.x - ba.lo.x, ba.hi.y - ba.lo.y, bb.hi.x - bb.lo.x, bb.hi.y - bb.lo.y});
  int e = 0;
  std::frexp(extent, &e);
  return {a[0], e};
}

inline BPoly to_boost(std::span<const Vec2> p, const Frame& f) {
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

inline Reference reference_area(const BMulti& result, const Frame& f) {
  Reference ref;
  ref.area = std::ldexp(bg::area(result), 2 * f.exponent);
  if (ref.area > 0.0) {
    BPoint c{0.0, 0.0};
    bg::centroid(result, c);
    ref.centroid = Vec2{std::ldexp(c.x(), f.exponent), std::ldexp(c.y(), f.exponent)} + f.origin;
  }
  return ref;
}

inline Reference boost_overlap(std::span<const Vec2> a, std::span<const Vec2> b) {
  const Frame f = frame_for(a, b);
  BMulti result;
  bg::intersection(to_boost(a, f), to_boost(b, f), result);
  return reference_area(result, f);
}

inline double max_coordinate(std::span<const Vec2> p) {
  double s = 0.0;
  for (Vec2 v : p) s = std::max({s, std::abs(v.x), std::abs(v.y)});
  return s;
}

inline double perimeter(std::span<const Vec2> p) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) s += length(p[(i + 1) % p.size()] - p[i]);
  return s;
}

inline double distance_to_segment(Vec2 x, Vec2 s0, Vec2 s1) {
  const Vec2 e = s1 - s0;
  const double l2 = length_squared(e);
  const double t = l2 > 0.0 ? std::clamp(dot(x - s0, e) / l2, 0.0, 1.0) : 0.0;
  return length(x - (s0 + t * e));
}

inline double distance_to_boundary(Vec2 x, std::span<const Vec2> p) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i)
    d = std::min(d, distance_to_segment(x, p[i], p[(i + 1) % p.size()]));
  return d;
}

// Smallest distance from a vertex of either polygon to the other's boundary: when it is well above
// round-off, the boundaries cross transversally and the crossing count is unambiguous.
inline double vertex_clearance(std::span<const Vec2> a, std::span<const Vec2> b) {
  double d = std::numeric_limits<double>::infinity();
  for (Vec2 v : a) d = std::min(d, distance_to_boundary(v, b));
  for (Vec2 v : b) d = std::min(d, distance_to_boundary(v, a));
  return d;
}

// Brute-force boundary crossings: every pair of edges that properly intersect (generic inputs only).
inline std::vector<Vec2> brute_force_crossings(std::span<const Vec2> a, std::span<const Vec2> b) {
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
inline Polygon random_convex(Rng& rng, int n, double size, double aspect, Vec2 c) {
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
inline Polygon random_particle(Rng& rng, double size, double aspect, Vec2 c) {
  const int n = rng.uniform_int(3, 12);
  if (rng.uniform() < 0.2) {
    Polygon p = regular_polygon(n, size, {}, rng.uniform(0.0, 2.0 * kPi));
    for (Vec2& v : p) v = c + Vec2{v.x, v.y * aspect};
    return p;
  }
  return random_convex(rng, n, size, aspect, c);
}

// A random pair of DEM-like polygons around `centre`: sizes in [size_lo, size_hi], aspect ratios in
// [aspect_lo, 1] (log-uniform), centres up to 1.2 times the sum of the sizes apart.
struct RandomPair {
  Polygon a;
  Polygon b;
  double min_width;  // the smaller of size * aspect of the two: a length scale for clearances
};

inline RandomPair random_pair(Rng& rng, Vec2 centre, double size_lo, double size_hi, double aspect_lo) {
  const double ra = rng.uniform(size_lo, size_hi);
  const double rb = rng.uniform(size_lo, size_hi);
  const double aspect_a = std::exp(rng.uniform(std::log(aspect_lo), 0.0));
  const double aspect_b = std::exp(rng.uniform(std::log(aspect_lo), 0.0));
  const double dist = rng.uniform(0.0, 1.2) * (ra + rb);
  const double dir = rng.uniform(0.0, 2.0 * kPi);
  Polygon a = random_particle(rng, ra, aspect_a, centre);
  Polygon b = random_particle(rng, rb, aspect_b, centre + dist * Vec2{std::cos(dir), std::sin(dir)});
  return {std::move(a), std::move(b), std::min(ra * aspect_a, rb * aspect_b)};
}

inline Polygon rotated(const Polygon& p, double angle) {
  return transformed(p, std::cos(angle), std::sin(angle), {});
}

}  // namespace talus_test::geometry_reference
