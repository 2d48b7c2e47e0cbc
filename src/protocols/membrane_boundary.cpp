#include "protocols/membrane_boundary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "protocols/box.hpp"

namespace talus::protocols {

void switch_to_membrane(dem::World& w, const TestParams& t) {
  const dem::Particles& p = w.particles();
  double m_min = std::numeric_limits<double>::infinity();
  double d_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    if (p.motion[i] != dem::Motion::kFree) continue;
    m_min = std::min(m_min, p.mass[i]);
    d_min = std::min(d_min, p.size[i]);
  }
  const auto& walls = w.walls();
  dem::MembraneLayout l;
  l.x_left = walls[kLeft].point.x;
  l.x_right = walls[kRight].point.x;
  l.y_bottom = walls[kBottom].point.y;
  l.y_top = walls[kTop].point.y;
  l.segment_length = kMembraneSegmentRatio * d_min;
  l.pressure = t.confining_pressure;
  l.modulus = t.membrane_stiffness * t.confining_pressure * (l.y_top - l.y_bottom);
  l.node_mass = m_min;
  // The dashpot between each segment's nodes: a tenth of the critical damping of a node on a contact
  // spring, c = 0.1 x 2 sqrt(kn m), so a node ringing against a particle calms within a few periods, and
  // so do its soft modes (a node sliding along a frictionless face or swaying into
  // a void, where pressure and contact forces nearly balance and Cundall's damping, proportional to the
  // net force, would do nothing). Its forces are internal to the membrane: they smooth its motion but add
  // nothing to its load on the sample.
  l.damping = 0.2 * std::sqrt(w.params().contact.kn * m_min);
  l.bottom_wall = 0;
  l.top_wall = 1;
  const int keep[] = {kBottom, kTop};
  w.set_boundary(keep, dem::make_membrane(l));
  for (dem::Wall& wall : w.walls()) {
    wall.control = dem::WallControl::kVelocity;
    wall.velocity = 0.0;
  }
}

BoundaryLoad membrane_boundary_load(const dem::World& w, const analysis::SampleOutline& o) {
  BoundaryLoad r;
  if (!(o.area > 0.0) || !(o.width > 0.0)) return r;
  r.sxx = analysis::sample_stress(w, o).stress.xx;
  r.syy = analysis::boundary_stress(w, o).yy;
  const dem::Membrane& m = *w.membrane();
  const auto& walls = w.walls();
  const int n = walls[static_cast<std::size_t>(m.bottom_wall)].n_contacts +
                walls[static_cast<std::size_t>(m.top_wall)].n_contacts;
  r.kyy = w.params().contact.kn * n * 0.25 * o.height / (o.width * w.params().thickness);
  return r;
}

void drive_platens(dem::World& w, double eyy, double height) {
  const dem::Membrane& m = *w.membrane();
  auto& walls = w.walls();
  const std::size_t n = dem::node_count(m);
  // Bottom: the chains' first and last nodes; top: the two nodes either side of the gap.
  const double width[2] = {m.position[0].x - m.position[n - 1].x,
                           m.position[m.n_right - 1].x - m.position[m.n_right].x};
  const int platen[2] = {m.bottom_wall, m.top_wall};
  for (int k = 0; k < 2; ++k) {
    dem::Wall& wall = walls[static_cast<std::size_t>(platen[k])];
    wall.control = dem::WallControl::kVelocity;
    wall.velocity = -0.5 * eyy * height;
    wall.length = width[k];
  }
}

}  // namespace talus::protocols
