#pragma once
// Patch placement from hints: breakage::patch_arc()'s arcs, bit for bit, from less work for a contact
// that moved little since the body's last check (docs/screen.md, "Hints").
#include <span>
#include <vector>

#include "breakage/analyse.hpp"
#include "fem/body_model.hpp"

namespace talus::screen {

// What placing a contact's patch last found: the crossing points' arc searches (fem::ArcHint) and the
// choice between the two candidate arcs (breakage::PatchCandidates) for the overlap centroid c. With
// gap = |middle of b->a - c| - |middle of a->b - c| and the middles' arc positions m_ab, m_ba, the choice
// holds for a new contact while |gap| exceeds the moves of the middles and of c, plus rounding
// allowances. A speed hint only: any hint of the same model gives the same arc.
struct PatchHint {
  fem::ArcHint a, b;                  // zone_a's (or a point contact's) and zone_b's arc searches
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
