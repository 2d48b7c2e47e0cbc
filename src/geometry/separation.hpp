#pragma once
// Separating edges of two convex polygons: an edge of one whose line has the whole other polygon
// strictly on its outer side. Two neighbouring DEM particles that are apart usually stay apart for many
// steps, and the edge that separated them last step usually still does; checking it costs one cross
// product per vertex of the other polygon, against a clip of the whole pair for convex_overlap to find
// that there is no overlap.
#include <span>

#include "core/vec2.hpp"

namespace talus {

// Edge k of p runs from p[k] to p[k + 1] (cyclically). An edge is named by one code for the pair (a, b):
// 0 .. |b| - 1 for b's edges, |b| .. |b| + |a| - 1 for a's; kNoSeparation for none.
inline constexpr int kNoSeparation = -1;

// Whether the edge `code` of the pair separates it with room to spare: every vertex of the other polygon
// lies outside the edge's line by more than 1e-12 of the largest coordinate of the two polygons, a
// thousand times the rounding of any point the clip computes. Then convex_overlap(a, b) is certainly
// false (its clipped polygon stays within rounding of both a and b, which are farther apart than that).
// False for an invalid code.
bool separated_by(std::span<const Vec2> a, std::span<const Vec2> b, int code);
// The same, given `scale` >= the largest |coordinate| of a and b (a DEM caller bounds it by the centroids
// and bounding radii, without a pass over the vertices). A larger scale only widens the margin.
bool separated_by(std::span<const Vec2> a, std::span<const Vec2> b, int code, double scale);

// The first edge of b, then of a, that separates the pair (separated_by), or kNoSeparation: for
// overlapping or touching polygons, and for disjoint ones closer than the margin.
int find_separating_edge(std::span<const Vec2> a, std::span<const Vec2> b);

}  // namespace talus
