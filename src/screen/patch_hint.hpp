#pragma once
// Patch placement from hints: breakage::patch_arc()'s arcs, bit for bit, from less work for a contact
// that moved little since the body's last check (docs/screen.md, "Hints").
#include <cmath>
#include <span>
#include <vector>

#include "breakage/analyse.hpp"
#include "fem/body_model.hpp"

namespace talus::screen {

// What an arc search (fem::Boundary::arc_position) last found for a point p_h: the corner run holding
// the nearest boundary point, and a lower bound on the distance from p_h to every other run, less a
// rounding allowance (clearance, m). The distance to a set is 1-Lipschitz, so for a point p every other
// run is at least clearance - |p - p_h| - allowance away; when p's distance to the hint's run is below
// that, the run is the strict nearest and the full search would pick it, with the same arithmetic. A
// speed hint only: any hint of the same boundary (its run and clearance refer to its corners) gives the
// same result, stale, from another point or default. Allowance: 1e-12 (coordinate_scale() + |p|_1) per
// distance, some hundred times the rounding of a run's computed distance (~12 ulp of that scale: the
// projection parameter, the projected point, the difference and the square root).
struct ArcHint {
  Vec2 at{};
  double clearance = -1.0;  // m; <= 0: no hint
  int run = -1;
};

// boundary.arc_position(p), bit for bit, found faster for a point near the one the hint was last
// refreshed with: when the hint proves that its run is still the strictly nearest, only that run is
// measured; otherwise every run is (arc_position_search), and the hint is refreshed. Inline: most calls
// take the hinted path.
double arc_position_search(const fem::Boundary& boundary, Vec2 p, ArcHint& hint);
inline double arc_position(const fem::Boundary& boundary, Vec2 p, ArcHint& hint) {
  const auto corners = boundary.corners();
  const int nc = static_cast<int>(corners.size());
  if (hint.run >= 0 && hint.run < nc) {
    // Every other run is at least `room` from p (|p - p_h| <= its 1-norm; 1e-12: that sum's rounding),
    // and the hint's run nearer than that (the square's rounding inside the factor): strictly nearest.
    const double allowance = 1e-12 * (boundary.coordinate_scale() + std::abs(p.x) + std::abs(p.y));
    const double moved = (std::abs(p.x - hint.at.x) + std::abs(p.y - hint.at.y)) * (1.0 + 1e-12);
    const double room = hint.clearance - allowance - moved;
    double s;
    const double d2 = fem::Boundary::run_distance2(corners[hint.run], p, s);
    if (room > 0.0 && d2 < room * room * (1.0 - 1e-12)) return fem::fmod_positive(s, boundary.perimeter());
  }
  return arc_position_search(boundary, p, hint);
}

// What placing a contact's patch last found: the crossing points' arc searches (ArcHint) and the
// choice between the two candidate arcs (breakage::PatchCandidates) for the overlap centroid c. With
// gap = |middle of b->a - c| - |middle of a->b - c| and the middles' arc positions m_ab, m_ba, the choice
// holds for a new contact while |gap| exceeds the moves of the middles and of c, plus rounding
// allowances. A speed hint only: any hint of the same model gives the same arc.
struct PatchHint {
  ArcHint a, b;                       // zone_a's (or a point contact's) and zone_b's arc searches
  Vec2 point{};                       // c, m
  double mid_ab = 0.0, mid_ba = 0.0;  // m_ab, m_ba, m
  double gap = 0.0;                   // m (0: no hint)
};

// breakage::patch_arc(model, c), found with the hint, which is refreshed.
breakage::PatchArc patch_arc(const fem::BodyModel& model, const breakage::ContactLoad& c, PatchHint& hint);
// The same for every contact, with hint i for contact i (`hints` is resized to the contacts).
void patch_arcs(const fem::BodyModel& model, std::span<const breakage::ContactLoad> contacts,
                std::vector<PatchHint>& hints, std::vector<breakage::PatchArc>& arcs);

}  // namespace talus::screen
