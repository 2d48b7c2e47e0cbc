#pragma once
// The arc of the boundary a contact's load is spread over (docs/fem.md: a uniform traction over
// the contact zone). Between the contact's two crossing points there are two arcs; the patch is the one
// whose middle is nearer the overlap centroid (the first when both are as near), and a point contact's is
// the boundary point nearest its force's point. Lengths are arc positions, m.
#include <span>
#include <vector>

#include "core/vec2.hpp"
#include "fem/body_model.hpp"
#include "fem/branchless.hpp"

namespace talus::breakage {

// One contact on the body, in the body's own frame (the frame its polygon was given in).
struct ContactLoad {
  Vec2 point;   // where the force acts (the overlap centroid), m
  Vec2 force;   // force on this body, N
  Vec2 zone_a;  // the two points where the boundaries cross, bounding the contact zone, m
  Vec2 zone_b;  //   (equal for a point contact: the force is then applied at the boundary point nearest
                //   `point`)
};

struct PatchArc {
  double s0 = 0.0, s1 = 0.0;  // arc positions, m: s0 in [0, perimeter), s0 <= s1 <= s0 + perimeter
};

// The patch of a contact, for fem::Boundary::add_arc_patch(lc, s0, s1).
PatchArc patch_arc(const fem::BodyModel& model, const ContactLoad& c);
// patch_arc() of every contact, in contact order.
void patch_arcs(const fem::BodyModel& model, std::span<const ContactLoad> contacts,
                std::vector<PatchArc>& arcs);

// patch_arc()'s pieces, for a faster placement that must give the same arcs bit for bit (screen/
// patch_hint.hpp); inline, as every contact of every check goes through them.
//
// A point contact: its crossing points closer than 1e-12 of the perimeter.
inline bool is_point_contact(const fem::BodyModel& model, const ContactLoad& c) {
  const double p = model.boundary().perimeter();
  return length_squared(c.zone_b - c.zone_a) <= 1e-24 * p * p;
}
// The two arcs between crossing points at arc positions sa and sb: counter-clockwise from a to b (length
// `forward`) and from b to a, with their middles at m_ab and m_ba.
struct PatchCandidates {
  double sa = 0.0, sb = 0.0, forward = 0.0;  // m
  double m_ab = 0.0, m_ba = 0.0;             // m
};
inline PatchCandidates patch_candidates(const fem::BodyModel& model, double sa, double sb) {
  const double p = model.boundary().perimeter();
  const double forward = fem::fmod_positive(sb - sa + p, p);
  return {sa, sb, forward, sa + 0.5 * forward, sb + 0.5 * (p - forward)};
}
// The arc from a to b (ab) or the one from b to a, picked without a branch (either is as likely).
inline PatchArc chosen_arc(const fem::BodyModel& model, const PatchCandidates& k, bool ab) {
  const double p = model.boundary().perimeter();
  return {fem::pick(ab, k.sa, k.sb), fem::pick(ab, k.sa + k.forward, k.sb + (p - k.forward))};
}

}  // namespace talus::breakage
