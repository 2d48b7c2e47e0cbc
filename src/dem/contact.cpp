#include "dem/contact.hpp"

#include <cmath>

namespace talus::dem {

ContactGeometry make_contact_geometry(const Overlap& ov, Vec2 from_i_to_j) {
  ContactGeometry g;
  g.point = ov.centroid;
  g.area = ov.area;
  if (ov.n_crossings >= 2 && length_squared(ov.p2 - ov.p1) > 0.0) {
    const Vec2 d = ov.p2 - ov.p1;
    g.length = length(d);
    g.normal = perp(d) / g.length;
    if (dot(g.normal, from_i_to_j) < 0.0) g.normal = -g.normal;
    g.zone_a = ov.p1;
    g.zone_b = ov.p2;
  } else {
    // Degenerate: one body inside the other. Push along the branch vector.
    g.normal = normalized(from_i_to_j);
    if (length_squared(g.normal) == 0.0) g.normal = {1.0, 0.0};
    g.length = std::sqrt(ov.area);
    const Vec2 t = perp(g.normal);
    g.zone_a = ov.centroid - 0.5 * g.length * t;
    g.zone_b = ov.centroid + 0.5 * g.length * t;
  }
  g.depth = g.area / g.length;
  return g;
}

double normal_force_depth(const ContactGeometry& g, const ContactParams& p) {
  return p.kn * g.depth;
}

double normal_force_area(const ContactGeometry& g, const ContactParams& p) {
  return p.kn * g.area / p.area_ref_length;
}

Vec2 tangential_force(Vec2 ft_old, Vec2 normal, Vec2 v_rel, double dt, double fn, const ContactParams& p,
                      bool* slipped) {
  const Vec2 t = perp(normal);
  // Rotate the stored force into the current tangent, keeping its magnitude (the contact plane turned).
  const double mag_old = length(ft_old);
  const double along = dot(ft_old, t);
  Vec2 ft = along == 0.0 ? Vec2{} : (along > 0.0 ? mag_old : -mag_old) * t;
  // Relative tangential displacement of the contact point during this step, du_t = (v_rel . t) dt.
  ft -= (p.ks * dot(v_rel, t) * dt) * t;
  const double cap = p.friction * std::max(fn, 0.0);
  const double mag = std::abs(dot(ft, t));
  *slipped = mag > cap;
  if (*slipped) ft = (mag > 0.0 ? cap / mag : 0.0) * ft;
  return ft;
}

}  // namespace talus::dem
