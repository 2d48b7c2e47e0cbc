#pragma once
// The part of a convex polygon behind one segment of a polyline: the overlap of a particle with one segment
// of a flexible membrane (dem/membrane_contact). Pure kernel on value types.
#include <span>

#include "core/vec2.hpp"

namespace talus {

// The region behind segment [a, b]:
//   behind the line:  dot(normal, x - a) <= 0   (normal: unit, towards the side the polygon belongs on),
//   after a's end:    dot(end_a, x - a) >= 0,
//   before b's end:   dot(end_b, x - b) <= 0,
// end_a and end_b unit vectors along the segment (b - a for a square end). At a node shared with the next
// segment of a chain both take the mean of the two segments' directions there, so the end line is the
// bisector of the angle between them: the regions of consecutive segments then meet along it and tile the
// outside of the chain without a gap (where the chain turns away from the polygon) or an overlap (where it
// turns towards it). Both end lines pass through the segment's end points.
struct SegmentRegion {
  Vec2 a;
  Vec2 b;
  Vec2 normal;
  Vec2 end_a;
  Vec2 end_b;
};

struct SegmentOverlap {
  double area = 0;  // m^2, > 0 when the result is valid
  Vec2 centroid;    // m
  // The overlap's trace on the segment: the part of [a, b] inside the polygon, from chord_a to chord_b
  // (in the direction a -> b), of length `chord`. Zero length (both at the centroid) when the polygon does
  // not reach the segment itself (it lies wholly behind the line, or crosses it beyond a or b).
  Vec2 chord_a;
  Vec2 chord_b;
  double chord = 0;  // m
};

// Clips the counter-clockwise convex polygon to the region. Returns false when the overlap has no positive
// area.
bool segment_overlap(std::span<const Vec2> polygon, const SegmentRegion& r, SegmentOverlap& out);

}  // namespace talus
