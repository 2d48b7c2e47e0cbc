#include "breakage/patch_arc.hpp"

namespace talus::breakage {

PatchArc patch_arc(const fem::BodyModel& model, const ContactLoad& c) {
  if (is_point_contact(model, c)) {
    const double s = model.boundary().arc_position(c.point);
    return {s, s};
  }
  const PatchCandidates k = patch_candidates(model, model.boundary().arc_position(c.zone_a),
                                             model.boundary().arc_position(c.zone_b));
  const double d_ab = length_squared(model.boundary().point(k.m_ab) - c.point);
  const double d_ba = length_squared(model.boundary().point(k.m_ba) - c.point);
  return chosen_arc(model, k, d_ab <= d_ba);
}

void patch_arcs(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                std::vector<PatchArc>& arcs) {
  arcs.resize(contacts.size());
  for (std::size_t i = 0; i < contacts.size(); ++i) arcs[i] = patch_arc(model, contacts[i]);
}

}  // namespace talus::breakage
