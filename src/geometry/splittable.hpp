#pragma once
// Whether a convex polygon can be cut by a straight line into two parts that both reach a minimum
// width (the breakage veto's comminution limit, docs/fem.md): a certificate, decided once per
// shape, that lets the DEM stop analysing a particle no cut could ever split.
#include <span>

#include "core/vec2.hpp"

namespace talus {

enum class Splittable {
  kNo,       // proven: every straight cut leaves a part of min Feret width below min_width (1 - 1e-9)
  kYes,      // a cut was found whose two parts both have min Feret width >= min_width (1 + 1e-9)
  kUnknown,  // neither within the evaluation budget (the supremum lies within the margins of min_width)
};

// The proof is a branch and bound over the cut lines n(theta) . (x - o) = c, theta in [0, pi), o the
// vertex mean. Width is monotone under inclusion, and for theta within d/2 of theta_m every point x of
// the polygon has |(n(theta) - n(theta_m)) . (x - o)| <= R d/2 (R the largest |x - o|), so over a box
// [theta_m - d/2, theta_m + d/2] x [c0, c1] the part below the cut lies inside the polygon clipped to
// n(theta_m) . (x - o) <= c1 + R d/2, and the part above inside the clip to >= c0 - R d/2: the smaller of
// those two clips' widths bounds min(width below, width above) over the whole box. A box whose bound is
// below the threshold holds no splitting cut; the others are halved (in theta or in c, whichever spans
// more) until the budget of clip evaluations is spent. `poly` counter-clockwise convex, min_width > 0.
Splittable splittable(std::span<const Vec2> poly, double min_width, int max_evaluations = 4000);

}  // namespace talus
