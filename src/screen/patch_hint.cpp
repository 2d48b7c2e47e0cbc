#include "screen/patch_hint.hpp"

#include <cmath>
#include <limits>

namespace talus::screen {

// Every run measured, as boundary.arc_position(p) does (the first of equal distances; NaN never
// nearest), keeping the second smallest distance of the other runs for the hint.
double arc_position_search(const fem::Boundary& boundary, Vec2 p, ArcHint& hint) {
  const auto corners = boundary.corners();
  const int nc = static_cast<int>(corners.size());
  const double allowance = 1e-12 * (boundary.coordinate_scale() + std::abs(p.x) + std::abs(p.y));
  double s;
  constexpr double kNone = std::numeric_limits<double>::infinity();
  double best = kNone, second = kNone, best_s = 0.0;
  int run = -1;
  for (int k = 0; k < nc; ++k) {
    const double d2 = fem::Boundary::run_distance2(corners[k], p, s);
    if (d2 < best) {
      second = best;
      best = d2, best_s = s, run = k;
    } else if (d2 < second) {
      second = d2;
    }
  }
  hint.at = p;
  hint.run = run;
  hint.clearance = std::sqrt(second) - allowance;
  if (!(best < kNone)) {
    hint.run = -1;
    return 0.0;
  }
  return fem::fmod_positive(best_s, boundary.perimeter());
}

namespace {

// Whether the hint proves the choice for middles at arc positions m_ab, m_ba and centroid c. A boundary
// point at arc position s moves by at most |ds| (arc length is the boundary's length), so each middle's
// distance from c moves by at most |dm| + |dc|. Allowance: 1e-12 of the coordinate scale per rounded
// distance or boundary point, each some hundred times its rounding; the moves' sums get 1e-12 relative
// for theirs.
bool choice_holds(const fem::BodyModel& model, const PatchHint& h, double m_ab, double m_ba, Vec2 c) {
  const double e = 1e-12 * (model.boundary().coordinate_scale() + std::abs(c.x) + std::abs(c.y) +
                            std::abs(h.point.x) + std::abs(h.point.y));
  const double moved_c = std::abs(c.x - h.point.x) + std::abs(c.y - h.point.y);
  const double moves =
      (std::abs(m_ab - h.mid_ab) + std::abs(m_ba - h.mid_ba) + 2.0 * moved_c) * (1.0 + 1e-12);
  return std::abs(h.gap) > moves + 16.0 * e;
}

}  // namespace

breakage::PatchArc patch_arc(const fem::BodyModel& model, const breakage::ContactLoad& c, PatchHint& h) {
  if (breakage::is_point_contact(model, c)) {
    const double s = arc_position(model.boundary(), c.point, h.a);
    return {s, s};
  }
  const breakage::PatchCandidates k = breakage::patch_candidates(
      model, arc_position(model.boundary(), c.zone_a, h.a), arc_position(model.boundary(), c.zone_b, h.b));
  bool ab;
  if (choice_holds(model, h, k.m_ab, k.m_ba, c.point)) {
    ab = h.gap > 0.0;
  } else {
    const double d_ab = length_squared(model.boundary().point(k.m_ab) - c.point);
    const double d_ba = length_squared(model.boundary().point(k.m_ba) - c.point);
    ab = d_ab <= d_ba;
    h = {h.a, h.b, c.point, k.m_ab, k.m_ba, std::sqrt(d_ba) - std::sqrt(d_ab)};
  }
  return breakage::chosen_arc(model, k, ab);
}

void patch_arcs(const fem::BodyModel& model, std::span<const breakage::ContactLoad> contacts,
                std::vector<PatchHint>& hints, std::vector<breakage::PatchArc>& arcs) {
  hints.resize(contacts.size());
  arcs.resize(contacts.size());
  for (std::size_t i = 0; i < contacts.size(); ++i) arcs[i] = patch_arc(model, contacts[i], hints[i]);
}

}  // namespace talus::screen
