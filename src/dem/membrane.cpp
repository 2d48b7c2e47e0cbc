#include "dem/membrane.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace talus::dem {

Membrane make_membrane(const MembraneLayout& l) {
  Membrane m;
  const double h = l.y_top - l.y_bottom;
  const auto n_seg = static_cast<std::uint32_t>(std::max(1.0, std::ceil(h / l.segment_length)));
  // Right chain bottom to top, then left chain top to bottom: the counter-clockwise loop.
  for (std::uint32_t j = 0; j <= n_seg; ++j)
    m.position.push_back({l.x_right, l.y_bottom + h * static_cast<double>(j) / n_seg});
  for (std::uint32_t j = 0; j <= n_seg; ++j)
    m.position.push_back({l.x_left, l.y_top - h * static_cast<double>(j) / n_seg});
  m.n_right = n_seg + 1;
  const std::size_t n = m.position.size();
  m.velocity.assign(n, Vec2{});
  m.force.assign(n, Vec2{});
  m.rest_length.assign(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    if (is_segment(m, k)) m.rest_length[k] = length(m.position[k + 1] - m.position[k]);
  }
  m.pressure = l.pressure;
  m.modulus = l.modulus;
  m.damping = l.damping;
  m.node_mass = l.node_mass;
  m.bottom_wall = l.bottom_wall;
  m.top_wall = l.top_wall;
  return m;
}

int platen_of(const Membrane& m, std::size_t node) {
  const std::size_t n = m.position.size();
  if (node == 0 || node + 1 == n) return m.bottom_wall;
  if (node + 1 == m.n_right || node == m.n_right) return m.top_wall;
  return -1;
}

void frame_membrane(const Membrane& m, MembraneFrame& f) {
  const std::size_t n = m.position.size();
  f.region.assign(n, SegmentRegion{});
  // Unit directions of the segments (zero at the gaps and for a segment of zero length).
  auto unit = [](Vec2 v) {
    const double l = std::sqrt(length_squared(v));
    return l > 0.0 ? v / l : Vec2{};
  };
  std::vector<Vec2> dir(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (is_segment(m, k)) dir[k] = unit(m.position[k + 1] - m.position[k]);
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!is_segment(m, k) || length_squared(dir[k]) == 0.0) continue;
    SegmentRegion& r = f.region[k];
    r.a = m.position[k];
    r.b = m.position[k + 1];
    r.normal = perp(dir[k]);
    // End lines: the bisector with the neighbouring segment, or square at a platen (or where the two
    // segments fold back onto each other and have no bisector).
    const bool first = platen_of(m, k) >= 0;
    const bool last = platen_of(m, k + 1) >= 0;
    const Vec2 mean_a = first ? Vec2{} : unit(dir[k - 1] + dir[k]);
    const Vec2 mean_b = last ? Vec2{} : unit(dir[k] + dir[k + 1]);
    r.end_a = length_squared(mean_a) > 0.0 ? mean_a : dir[k];
    r.end_b = length_squared(mean_b) > 0.0 ? mean_b : dir[k];
  }
  const std::size_t range[2][2] = {{0, m.n_right}, {m.n_right, n}};
  f.reach_up.assign(n, 0.0);
  f.reach_down.assign(n, 0.0);
  for (int c = 0; c < 2; ++c) {
    const std::span<const Vec2> nodes(m.position.data() + range[c][0], range[c][1] - range[c][0]);
    f.box[c] = nodes.empty() ? Aabb{} : bounding_box(nodes);
    // The chain's segments are [range[c][0], range[c][1] - 1).
    const double sign = c == 0 ? 1.0 : -1.0;
    double up = -std::numeric_limits<double>::infinity();
    for (std::size_t k = range[c][0]; k + 1 < range[c][1]; ++k) {
      up = std::max({up, sign * m.position[k].y, sign * m.position[k + 1].y});
      f.reach_up[k] = up;
    }
    double down = std::numeric_limits<double>::infinity();
    for (std::size_t k = range[c][1] - 1; k-- > range[c][0];) {
      down = std::min({down, sign * m.position[k].y, sign * m.position[k + 1].y});
      f.reach_down[k] = down;
    }
  }
}

double axial_force(const Membrane& m, std::size_t k, double thickness) {
  const double l = std::sqrt(length_squared(m.position[k + 1] - m.position[k]));
  // Tension only: a membrane wrinkles rather than carry compression. (A chain of pin-jointed segments in
  // compression buckles into a zigzag: the pressure on a node depends on its neighbours only, so nothing
  // holds a node pushed outwards by the compression of its segments.)
  return m.modulus * thickness * std::max(l / m.rest_length[k] - 1.0, 0.0);
}

void own_loads(Membrane& m, double thickness) {
  std::fill(m.force.begin(), m.force.end(), Vec2{});
  const double half_pt = 0.5 * m.pressure * thickness;
  for (std::size_t k = 0; k < m.position.size(); ++k) {
    if (!is_segment(m, k)) continue;
    const Vec2 e = m.position[k + 1] - m.position[k];
    // perp(e) = L n with n the inward normal: the pressure's resultant p L t, half on each node.
    const Vec2 fp = half_pt * perp(e);
    const double l = std::sqrt(length_squared(e));
    // The spring along the segment, and the dashpot on the nodes' relative velocity, which damps the
    // segment's stretching and turning but not the membrane's motion with the sample.
    const Vec2 fs = (l > 0.0 ? axial_force(m, k, thickness) / l : 0.0) * e +
                    m.damping * (m.velocity[k + 1] - m.velocity[k]);
    m.force[k] += fp + fs;
    m.force[k + 1] += fp - fs;
  }
}

double lever(const Membrane& m, std::size_t k, Vec2 at) {
  const Vec2 e = m.position[k + 1] - m.position[k];
  const double ee = dot(e, e);
  return ee > 0.0 ? std::clamp(dot(at - m.position[k], e) / ee, 0.0, 1.0) : 0.5;
}

Vec2 segment_velocity(const Membrane& m, std::size_t k, Vec2 at) {
  const double w = lever(m, k, at);
  return (1.0 - w) * m.velocity[k] + w * m.velocity[k + 1];
}

void add_reaction(Membrane& m, std::size_t k, Vec2 at, Vec2 force_on_particle) {
  const double w = lever(m, k, at);
  m.force[k] -= (1.0 - w) * force_on_particle;
  m.force[k + 1] -= w * force_on_particle;
}

namespace {

// The free node next to end node j along its chain.
std::size_t inner_neighbour(const Membrane& m, std::size_t j) {
  return j == 0 || j == m.n_right ? j + 1 : j - 1;
}

// Puts a point behind a platen's line back onto it, with the platen's normal velocity.
void onto_platen(const Wall& w, Vec2& x, Vec2& v) {
  x -= dot(w.normal, x - w.point) * w.normal;
  v += (w.velocity - dot(w.normal, v)) * w.normal;
}

}  // namespace

void integrate_membrane(Membrane& m, double dt, const std::vector<Wall>& walls) {
  const std::size_t n = m.position.size();
  // An end node moves across its platen with its inner neighbour (the pair has both their loads across
  // and twice the mass), so the membrane leaves the platen at a right angle: the end of a membrane
  // sliding on a frictionless platen, and one that cannot slip under a particle resting on the platen.
  const std::size_t ends[4] = {0, m.n_right - 1, m.n_right, n - 1};
  std::vector<double> mass_x(n, m.node_mass);
  for (const std::size_t e : ends) {
    const std::size_t q = inner_neighbour(m, e);
    m.force[q].x += m.force[e].x;
    mass_x[q] = 2.0 * m.node_mass;
  }
  for (std::size_t j = 0; j < n; ++j) {
    m.velocity[j].x += (dt / mass_x[j]) * m.force[j].x;
    m.velocity[j].y += (dt / m.node_mass) * m.force[j].y;
    m.position[j] += dt * m.velocity[j];
  }
  for (const std::size_t e : ends) {
    const std::size_t q = inner_neighbour(m, e);
    m.position[e].x = m.position[q].x;
    m.velocity[e].x = m.velocity[q].x;
    onto_platen(walls[static_cast<std::size_t>(platen_of(m, e))], m.position[e], m.velocity[e]);
  }
  // No node passes a platen (nodes do not touch particles; the segments do).
  for (std::size_t j = 0; j < n; ++j) {
    for (const int k : {m.bottom_wall, m.top_wall}) {
      const Wall& w = walls[static_cast<std::size_t>(k)];
      if (dot(w.normal, m.position[j] - w.point) < 0.0) onto_platen(w, m.position[j], m.velocity[j]);
    }
  }
}

void hash_membrane(const Membrane& m, StateHash& h) {
  for (std::size_t j = 0; j < m.position.size(); ++j) {
    h.add(m.position[j].x);
    h.add(m.position[j].y);
    h.add(m.velocity[j].x);
    h.add(m.velocity[j].y);
    h.add(m.force[j].x);
    h.add(m.force[j].y);
  }
  h.add(m.pressure);
}

}  // namespace talus::dem
