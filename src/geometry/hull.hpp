#pragma once
// Convex hull of a point set (the outline of the boundary-particle ring of a biaxial sample).
#include <span>

#include "geometry/polygon.hpp"

namespace talus {

// The convex hull of `points`, counter-clockwise, starting at the lowest-x (then lowest-y) point, without
// collinear points on its edges. Fewer than three distinct non-collinear points give the distinct extreme
// points (0, 1 or 2 of them). Andrew's monotone chain, O(n log n).
Polygon convex_hull(std::span<const Vec2> points);

}  // namespace talus
