#pragma once
// Overlap of two convex polygons, and of a convex polygon with a half-plane (a rigid wall).
// This is the narrow phase of the DEM: its result is everything the contact law of docs/method.md
// needs (overlap area and centroid, and the two points where the boundaries cross).
#include <span>

#include "core/vec2.hpp"
#include "geometry/polygon.hpp"

namespace talus {

struct Overlap {
  double area = 0.0;    // m^2, > 0 when the result is valid
  Vec2 centroid;        // centroid of the overlap polygon (m)
  int n_crossings = 0;  // points where the two boundaries cross (see below)
  Vec2 p1;              // the two crossing points farthest apart; valid when n_crossings >= 2.
  Vec2 p2;              // (fewer than 2 means one polygon lies inside the other)
};
// A crossing is where the overlap's boundary switches between a's boundary and b's. Generically that
// is a vertex of the overlap polygon lying on both boundaries. Where the boundaries share a stretch
// (collinear edges, e.g. aligned faces in contact), the stretch between an a-part and a b-part counts
// as one crossing at its middle, so that the chord p1-p2 of aligned faces is perpendicular to them
// instead of a diagonal picked by round-off; a shared stretch with the same polygon's boundary on both
// sides is a tangency and no crossing.

// Intersection of two counter-clockwise convex polygons by Sutherland-Hodgman clipping of `a` against
// the edges of `b`, tracking which output vertices lie on which boundary. Returns false when the
// overlap has no positive area (disjoint or merely touching). If `polygon` is given it receives the
// overlap polygon (counter-clockwise).
bool convex_overlap(std::span<const Vec2> a, std::span<const Vec2> b, Overlap& out,
                    Polygon* polygon = nullptr);

// Intersection of a convex polygon with the closed half-plane {x : dot(normal, x - point) <= 0}.
// A wall with unit normal `normal` pointing into the sample occupies that half-plane behind its line.
bool halfplane_overlap(std::span<const Vec2> a, Vec2 point, Vec2 normal, Overlap& out,
                       Polygon* polygon = nullptr);

}  // namespace talus
