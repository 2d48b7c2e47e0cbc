#pragma once
// Split of a convex polygon by a straight line into two convex polygons (the breakage cut).
#include <optional>
#include <span>
#include <utility>

#include "core/vec2.hpp"
#include "geometry/polygon.hpp"

namespace talus {

struct SplitResult {
  Polygon left;   // part on the left of the directed line (cross(direction, x - point) > 0)
  Polygon right;  // part on the right
  Vec2 cut_a;     // the two points where the line crosses the boundary (shared by both parts)
  Vec2 cut_b;
};

// Cuts a counter-clockwise convex polygon along the line through `point` with direction `direction`.
// The two cut points are computed once and used by both parts, so the parts share their cut edge
// exactly and their areas add up to the parent's to round-off. Returns nullopt when the line misses
// the polygon's interior (one part would be empty or of zero area).
std::optional<SplitResult> split_by_line(std::span<const Vec2> poly, Vec2 point, Vec2 direction);

}  // namespace talus
