#pragma once
// Pure kernels on convex polygons given as counter-clockwise vertex lists (value types, no state).
// Lengths in m, areas in m^2, second moments in m^4 (per unit out-of-plane thickness).
#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "core/vec2.hpp"

namespace talus {

using Polygon = std::vector<Vec2>;

// Largest |coordinate| of the vertices, m: the scale of the rounding of anything computed from them.
// (A NaN coordinate is passed over: std::max keeps its first argument then.)
inline double coordinate_scale(std::span<const Vec2> p) {
  double s = 0.0;
  for (Vec2 v : p) {
    s = std::max(s, std::abs(v.x));
    s = std::max(s, std::abs(v.y));
  }
  return s;
}

struct Aabb {
  Vec2 lo;
  Vec2 hi;
};

// Shoelace area, positive for counter-clockwise order. Evaluated relative to the first vertex so that
// polygons far from the origin keep their relative precision.
double signed_area(std::span<const Vec2> p);
inline double area(std::span<const Vec2> p) {
  const double a = signed_area(p);
  return a < 0.0 ? -a : a;
}
Vec2 centroid(std::span<const Vec2> p);
// Polar second moment of area about the centroid, J = integral of |r - c|^2 dA (m^4).
// Mass moment of inertia of a plate of density rho and thickness t is rho * t * J.
double polar_moment(std::span<const Vec2> p);
Aabb bounding_box(std::span<const Vec2> p);
// Smallest caliper width (the sieve size of a particle). For a convex polygon the minimum is attained
// with one caliper flush to an edge, so it is min over edges of the farthest vertex from that edge's line.
double min_feret_width(std::span<const Vec2> p);
// Largest distance from the centroid to a vertex (radius of the centroid-centred bounding circle).
double bounding_radius(std::span<const Vec2> p, Vec2 about);
// Whether point q lies inside the simple polygon p (either orientation, convex or not), by the parity of
// the crossings of a ray from q towards +x; a point on the boundary may count either way.
bool contains(std::span<const Vec2> p, Vec2 q);

// Problems that make a vertex list unusable as a particle or FE body.
enum class PolygonIssue { kNone, kTooFewVertices, kNonFinite, kRepeatedVertex, kZeroArea, kNonConvex };
const char* describe(PolygonIssue issue);
// Checks a vertex list in either orientation: at least 3 finite, distinct vertices, non-zero area, and
// convex (all turns the same way and winding once, which also rejects self-intersecting lists).
// Collinear vertices are accepted.
PolygonIssue check_convex(std::span<const Vec2> p);
bool is_ccw(std::span<const Vec2> p);
// Returns p in counter-clockwise order (reversed if it was clockwise).
Polygon make_ccw(Polygon p);

// Rigid motion: rotate by (c, s) = (cos, sin) about the origin, then translate by t.
Polygon transformed(std::span<const Vec2> p, double c, double s, Vec2 t);

// Regular n-gon of circumradius r centred at c, first vertex at angle phase.
Polygon regular_polygon(int n, double r, Vec2 c = {}, double phase = 0.0);
Polygon rectangle(double width, double height, Vec2 c = {});

}  // namespace talus
