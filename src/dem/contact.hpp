#pragma once
// Contact geometry and contact laws (docs/method.md). The normal laws are small functions picked
// from one table by name; the tangential spring and the damping are separate units.
#include <cstdint>
#include <string_view>

#include "core/vec2.hpp"
#include "dem/params.hpp"
#include "geometry/intersection.hpp"

namespace talus::dem {

// What the contact law needs of an overlap, in world coordinates.
struct ContactGeometry {
  Vec2 point;   // overlap centroid: where the force acts, m
  Vec2 normal;  // unit, from body i to body j (for a wall: from the wall into the particle)
  Vec2 zone_a;  // the two boundary crossing points P1, P2 (contact zone ends), m
  Vec2 zone_b;
  double area = 0;    // overlap area A_ov, m^2
  double length = 0;  // contact line length L_c = |P1 P2|, m
  double depth = 0;   // equivalent penetration A_ov / L_c, m
};

// Builds the contact geometry of an overlap. `from_i_to_j` orients the normal (the branch vector for
// two particles). When the boundaries do not cross twice (one body inside the other), the normal falls
// back to the branch direction and L_c to sqrt(A_ov).
ContactGeometry make_contact_geometry(const Overlap& ov, Vec2 from_i_to_j);

// ---- normal laws: F_n from the geometry (N)
using NormalLawFn = double (*)(const ContactGeometry&, const ContactParams&);
double normal_force_depth(const ContactGeometry& g, const ContactParams& p);  // kn * A / L_c
double normal_force_area(const ContactGeometry& g, const ContactParams& p);   // kn * A / l_ref

struct NormalLawEntry {
  NormalLaw law;
  std::string_view name;
  NormalLawFn force;
};
inline constexpr NormalLawEntry kNormalLaws[] = {
    {NormalLaw::kDepth, "depth", &normal_force_depth},
    {NormalLaw::kArea, "area", &normal_force_area},
};
inline NormalLawFn normal_law_fn(NormalLaw law) {
  for (const auto& e : kNormalLaws) {
    if (e.law == law) return e.force;
  }
  return &normal_force_depth;
}

// ---- tangential spring: the stored force is rotated into the current tangent plane (keeping its
// magnitude), incremented by -ks du_t and capped at mu F_n. Returns the new tangential force (on j).
// `slipped` is set when the Coulomb cap was active.
Vec2 tangential_force(Vec2 ft_old, Vec2 normal, Vec2 v_rel, double dt, double fn, const ContactParams& p,
                      bool* slipped);

// ---- viscous normal damping force magnitude (N, along +normal on j): -c_n (v_rel . n)
inline double normal_damping(Vec2 normal, Vec2 v_rel, double m_eff, const ContactParams& p) {
  if (p.viscous_damping <= 0.0) return 0.0;
  const double cn = 2.0 * p.viscous_damping * std::sqrt(m_eff * p.kn);
  return -cn * dot(v_rel, normal);
}

}  // namespace talus::dem
