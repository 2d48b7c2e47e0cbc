#include "dem/membrane_contact.hpp"

#include <algorithm>
#include <cmath>

namespace talus::dem {
namespace {

bool circle_meets_box(Vec2 c, double r, const Aabb& b) {
  return c.x > b.lo.x - r && c.x < b.hi.x + r && c.y > b.lo.y - r && c.y < b.hi.y + r;
}

double mean_face_length(std::span<const Vec2> poly) {
  double perimeter = 0.0;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    perimeter += std::sqrt(length_squared(poly[k + 1 == poly.size() ? 0 : k + 1] - poly[k]));
  }
  return perimeter / static_cast<double>(poly.size());
}

// Squared distance from x to the segment [a, b].
double distance2_to_segment(Vec2 x, Vec2 a, Vec2 b) {
  const Vec2 e = b - a;
  const double ee = dot(e, e);
  const double s = ee > 0.0 ? std::clamp(dot(x - a, e) / ee, 0.0, 1.0) : 0.0;
  return length_squared(x - (a + s * e));
}

// The overlap pieces of particle i with the segments [k0, k1) of one chain, appended to out with their
// own geometry (point, normal, area, chord ends; length = the piece's chord for now).
void find_pieces(const Particles& p, std::uint32_t i, const MembraneFrame& f, std::size_t k0, std::size_t k1,
                 std::vector<WallContact>& out) {
  const Vec2 c = p.position[i];
  const double r = p.radius[i];
  SegmentOverlap ov;
  for (std::size_t k = k0; k < k1; ++k) {
    const SegmentRegion& s = f.region[k];
    if (length_squared(s.normal) == 0.0) continue;
    // The particle's centroid must be in front of the line: the region behind a segment reaches across a
    // fold of the membrane (where it is pressed into a void between particles) to the particles on the
    // fold's far side, which touch the fold's other wall instead. (A particle pressed halfway through a
    // segment would carry k_n times half its size, some thousand times the contact forces of a sample.)
    // Quick rejects: the bounding circle wholly in front of the line, or far from the segment. A particle
    // across the segment has its centroid within r of it; 2 r leaves room for the pieces that lie in the
    // wedges behind the nodes, between the perpendicular and the bisector.
    const double ahead = dot(s.normal, c - s.a);
    if (ahead <= 0.0 || ahead >= r) continue;
    if (distance2_to_segment(c, s.a, s.b) > 4.0 * r * r) continue;
    if (!segment_overlap(p.world(i), s, ov)) continue;
    WallContact w;
    w.i = i;
    w.id = p.id[i];
    w.wall = kMembraneWall + static_cast<int>(k);
    w.geom.point = ov.centroid;
    w.geom.normal = s.normal;
    w.geom.zone_a = ov.chord_a;
    w.geom.zone_b = ov.chord_b;
    w.geom.area = ov.area;
    w.geom.length = ov.chord;
    out.push_back(w);
  }
}

Vec2 history_of(const WallContact& c, std::span<const WallContact> previous) {
  auto it =
      std::lower_bound(previous.begin(), previous.end(), c, [](const WallContact& a, const WallContact& b) {
        return a.id < b.id || (a.id == b.id && a.wall < b.wall);
      });
  return it != previous.end() && it->id == c.id && it->wall == c.wall ? it->ft : Vec2{};
}

// The contact line of the pieces [begin, end) of out: the sum of their chords, or sqrt of the overlap area
// when none reaches its segment (as for a particle-particle overlap without crossings).
ContactGeometry whole_of(const std::vector<WallContact>& out, std::size_t begin) {
  double chords = 0.0;
  double area = 0.0;
  for (std::size_t q = begin; q < out.size(); ++q) {
    chords += out[q].geom.length;
    area += out[q].geom.area;
  }
  ContactGeometry whole;
  whole.area = area;
  whole.length = chords > 0.0 ? chords : std::sqrt(area);
  whole.depth = area / whole.length;
  return whole;
}

}  // namespace

void membrane_contacts_of(const Particles& p, std::uint32_t i, const Membrane& m, const MembraneFrame& frame,
                          const ContactParams& cp, double dt, std::span<const WallContact> previous,
                          std::vector<WallContact>& out) {
  const std::size_t begin = out.size();
  const std::size_t n = node_count(m);
  const std::size_t chains[2][2] = {{0, m.n_right - 1}, {m.n_right, n - 1}};
  const Vec2 x = p.position[i];
  const double reach = 2.0 * p.radius[i];  // find_pieces's distance limit
  for (int ch = 0; ch < 2; ++ch) {
    if (!circle_meets_box(x, p.radius[i], frame.box[ch])) continue;
    // The segments whose height range meets [y - reach, y + reach], in s = +-y (MembraneFrame).
    const double s = ch == 0 ? x.y : -x.y;
    const auto up = frame.reach_up.begin(), down = frame.reach_down.begin();
    const auto k0 = std::lower_bound(up + chains[ch][0], up + chains[ch][1], s - reach) - up;
    const auto k1 = std::upper_bound(down + k0, down + chains[ch][1], s + reach) - down;
    find_pieces(p, i, frame, static_cast<std::size_t>(k0), static_cast<std::size_t>(k1), out);
  }
  if (out.size() == begin) return;
  const ContactGeometry whole = whole_of(out, begin);
  // The foundation's stiffness per unit length, kn / l (l the mean face length).
  const double k_line = cp.kn / mean_face_length(p.world(i));
  const double m_eff = p.mass[i] * m.node_mass / (p.mass[i] + m.node_mass);
  for (std::size_t q = begin; q < out.size(); ++q) {
    WallContact& c = out[q];
    const std::size_t k = segment_of(c.wall);
    const double share = c.geom.area / whole.area;
    c.geom.length = whole.length;
    c.geom.depth = whole.depth;
    const Vec2 v_rel = p.velocity[i] + cross(p.omega[i], c.geom.point - p.position[i]) -
                       segment_velocity(m, k, c.geom.point);
    const double fn_spring = k_line * c.geom.area;
    c.fn = std::max(fn_spring + share * normal_damping(c.geom.normal, v_rel, m_eff, cp), 0.0);
    ContactParams piece = cp;
    piece.ks = share * cp.ks;
    // Without friction (the default) the history cannot matter: the cap is zero.
    const Vec2 ft_old = cp.friction > 0.0 ? history_of(c, previous) : Vec2{};
    c.ft = tangential_force(ft_old, c.geom.normal, v_rel, dt, fn_spring, piece, &c.slipped);
    c.force = c.fn * c.geom.normal + c.ft;
  }
}

}  // namespace talus::dem
