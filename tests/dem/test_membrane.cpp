// The membrane boundary (dem/membrane, dem/membrane_contact) on hand-made systems: its layout, its own loads
// against closed forms, the contact of a particle pressed on it against that on a wall of the same line,
// and a particle driven against it, aimed at a node and between two nodes, which must not pass.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dem/membrane.hpp"
#include "dem/world.hpp"
#include "geometry/polygon.hpp"

using namespace talus;
using namespace talus::dem;

namespace {

constexpr double kT = 0.01;  // out-of-plane thickness, m

// Bottom (y = 0) and top (y = h) platens.
std::vector<Wall> platens(double w, double h) {
  std::vector<Wall> p(2);
  p[0].point = {0.0, 0.0};
  p[0].normal = {0.0, 1.0};
  p[1].point = {0.0, h};
  p[1].normal = {0.0, -1.0};
  p[0].length = p[1].length = w;
  return p;
}

MembraneLayout layout(double w, double h, double seg, double pressure, double modulus, double node_mass) {
  MembraneLayout l;
  l.x_right = w;
  l.y_top = h;
  l.segment_length = seg;
  l.pressure = pressure;
  l.modulus = modulus;
  l.node_mass = node_mass;
  return l;
}

// Whether x lies inside the simple polygon (crossing number).
bool inside(std::span<const Vec2> poly, Vec2 x) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2 a = poly[i], b = poly[j];
    if ((a.y > x.y) != (b.y > x.y) && x.x < a.x + (x.y - a.y) * (b.x - a.x) / (b.y - a.y)) in = !in;
  }
  return in;
}

}  // namespace

TEST(Membrane, LaysTwoChainsInACounterClockwiseLoop) {
  const Membrane m = make_membrane(layout(0.03, 0.02, 0.0009, 1e6, 100.0, 1e-3));
  // 0.02 / 0.0009 = 22.2: 23 segments of 0.02 / 23 per chain, 24 nodes.
  ASSERT_EQ(node_count(m), 48U);
  EXPECT_EQ(m.n_right, 24U);
  EXPECT_NEAR(signed_area(m.position), 0.03 * 0.02, 1e-15);  // counter-clockwise, closed by the platens
  EXPECT_EQ(m.position[0].x, 0.03);
  EXPECT_EQ(m.position[0].y, 0.0);
  EXPECT_EQ(m.position[23].y, 0.02);
  EXPECT_EQ(m.position[24].x, 0.0);
  EXPECT_EQ(m.position[24].y, 0.02);
  EXPECT_EQ(m.position[47].y, 0.0);
  int segments = 0;
  for (std::size_t k = 0; k < node_count(m); ++k) {
    if (!is_segment(m, k)) {
      EXPECT_EQ(m.rest_length[k], 0.0);
      continue;
    }
    ++segments;
    EXPECT_NEAR(m.rest_length[k], 0.02 / 23.0, 1e-17);
  }
  EXPECT_EQ(segments, 46);
  EXPECT_FALSE(is_segment(m, 23));  // across the top platen
  EXPECT_FALSE(is_segment(m, 47));  // across the bottom one
  for (const std::size_t j : {0UL, 47UL}) EXPECT_EQ(platen_of(m, j), 0);
  for (const std::size_t j : {23UL, 24UL}) EXPECT_EQ(platen_of(m, j), 1);
  EXPECT_EQ(platen_of(m, 10), -1);
}

TEST(Membrane, PressureLoadsAreThePressureOnTheCurrentLength) {
  const double p = 2e6;
  Membrane m = make_membrane(layout(0.03, 0.02, 0.001, p, 0.0, 1e-3));
  // Bulge the right chain into an arc (nodes moved out by up to 4 mm) and tilt the left one: the pressure
  // on a chain then sums to p t times its end-to-end vector turned inwards, whatever its shape (the
  // pressure on a closed outline has no resultant), and each node carries half of each neighbouring
  // segment's p L t.
  for (std::size_t j = 1; j + 1 < m.n_right; ++j) {
    const double s = m.position[j].y / 0.02;
    m.position[j].x += 0.004 * 4.0 * s * (1.0 - s);
  }
  for (std::size_t j = m.n_right; j < node_count(m); ++j) m.position[j].x += 0.002 * m.position[j].y / 0.02;
  own_loads(m, kT);
  const std::size_t chains[2][2] = {{0, m.n_right}, {m.n_right, node_count(m)}};
  for (const auto& c : chains) {
    Vec2 sum{};
    for (std::size_t j = c[0]; j < c[1]; ++j) sum += m.force[j];
    const Vec2 expect = p * kT * perp(m.position[c[1] - 1] - m.position[c[0]]);
    EXPECT_NEAR(sum.x, expect.x, 1e-9 * length(expect));
    EXPECT_NEAR(sum.y, expect.y, 1e-9 * length(expect));
  }
  const std::size_t j = 7;
  const Vec2 expect =
      0.5 * p * kT * (perp(m.position[j] - m.position[j - 1]) + perp(m.position[j + 1] - m.position[j]));
  EXPECT_NEAR(m.force[j].x, expect.x, 1e-12);
  EXPECT_NEAR(m.force[j].y, expect.y, 1e-12);
}

TEST(Membrane, AxialSpringPullsInTensionOnly) {
  const double modulus = 500.0;  // N/m
  Membrane m = make_membrane(layout(0.03, 0.02, 0.001, 0.0, modulus, 1e-3));
  const double l0 = m.rest_length[5];
  // Node 6 (right chain, going up) and node 30 (left chain, going down) moved by 10 % of a segment along
  // their chains: each stretches one of its segments by 10 % and compresses the other, which goes slack.
  m.position[6].y += 0.1 * l0;
  m.position[30].y -= 0.1 * l0;
  EXPECT_NEAR(axial_force(m, 5, kT), modulus * kT * 0.1, 1e-12);
  EXPECT_NEAR(axial_force(m, 6, kT), 0.0, 1e-15);
  EXPECT_NEAR(axial_force(m, 29, kT), modulus * kT * 0.1, 1e-12);
  EXPECT_NEAR(axial_force(m, 30, kT), 0.0, 1e-15);
  own_loads(m, kT);
  // Node 5 is pulled up by segment 5 (tension), node 6 down; segment 6 is slack.
  EXPECT_NEAR(m.force[5].y, modulus * kT * 0.1, 1e-12);
  EXPECT_NEAR(m.force[6].y, -modulus * kT * 0.1, 1e-12);
}

TEST(Membrane, ContactReactionsFollowTheLeverRule) {
  Membrane m = make_membrane(layout(0.03, 0.02, 0.001, 0.0, 0.0, 1e-3));
  std::fill(m.force.begin(), m.force.end(), Vec2{});
  const std::size_t k = 4;
  const Vec2 a = m.position[k], b = m.position[k + 1];
  const Vec2 at = a + 0.3 * (b - a) + Vec2{-2e-5, 0.0};  // a contact point just inside the segment
  const Vec2 f{-3.0, 0.5};                               // force of the membrane on the particle
  EXPECT_NEAR(lever(m, k, at), 0.3, 1e-12);
  add_reaction(m, k, at, f);
  EXPECT_NEAR(m.force[k].x + m.force[k + 1].x, -f.x, 1e-15);
  EXPECT_NEAR(m.force[k].y + m.force[k + 1].y, -f.y, 1e-15);
  EXPECT_NEAR(m.force[k + 1].x / (m.force[k].x + m.force[k + 1].x), 0.3, 1e-12);
  m.velocity[k] = {1.0, 0.0};
  m.velocity[k + 1] = {0.0, 2.0};
  const Vec2 v = segment_velocity(m, k, at);
  EXPECT_NEAR(v.x, 0.7, 1e-12);
  EXPECT_NEAR(v.y, 0.6, 1e-12);
}

TEST(Membrane, EndNodesSlideOnThePlatensAndNoNodePassesThem) {
  Membrane m = make_membrane(layout(0.03, 0.02, 0.001, 0.0, 0.0, 1e-3));
  std::vector<Wall> walls = platens(0.03, 0.02);
  walls[1].velocity = 0.5;  // the top platen moving down at 0.5 m/s
  walls[1].point.y -= 1e-6;
  std::fill(m.force.begin(), m.force.end(), Vec2{});
  m.force[0] = {2.0, -5.0};  // pushing the bottom right end node outwards and into its platen
  m.force[1] = {1.0, 0.0};
  m.force[10] = {0.0, 0.0};
  m.position[10].y = -1e-6;  // a free node a little behind the bottom platen
  integrate_membrane(m, 1e-5, walls);
  // The end node stays on its platen and moves across it with its neighbour (both loads, twice the mass).
  EXPECT_EQ(m.position[0].y, 0.0);
  EXPECT_EQ(m.velocity[0].y, 0.0);
  EXPECT_DOUBLE_EQ(m.velocity[1].x, 1e-5 * 3.0 / 2e-3);
  EXPECT_EQ(m.position[0].x, m.position[1].x);
  EXPECT_EQ(m.velocity[0].x, m.velocity[1].x);
  // Top end nodes on the moved platen, with its velocity.
  EXPECT_EQ(m.position[m.n_right - 1].y, walls[1].point.y);
  EXPECT_EQ(m.velocity[m.n_right].y, -0.5);
  EXPECT_EQ(m.position[10].y, 0.0);
}

namespace {

// A plank of 1 x 4 mm whose long side, turned by 1 degree, crosses the line x = w at y - 1.1 mm and is
// 55 um beyond it at its top end: the overlap spans several 0.5 mm segments of a membrane on that line.
Particles pressed_plank(double w, double y) {
  Polygon r = rectangle(0.001, 0.004, {0.0, 0.0});
  const double a = std::acos(-1.0) / 180.0;
  Polygon shape;
  for (Vec2 v : r) shape.push_back(rotate(v, std::cos(a), std::sin(a)) + Vec2{w - 0.0005 + 2e-5, y});
  Particles p;
  NewParticle np;
  np.shape_world = shape;
  np.id = 0;
  append_particle(p, np, 2500.0, kT);
  return p;
}

DemParams frictionless() {
  DemParams d;
  d.thickness = kT;
  d.contact.wall_friction = 0.0;
  return d;
}

// Two columns of fixed 2 mm squares holding the two sides of a 12 x 20 mm membrane, the right one with a
// gap of one square (y from 8 to 10 mm) unless `closed`.
void add_supports(Particles& parts, bool closed) {
  const double w = 0.012, s = 0.002;
  for (int k = 0; k < 10; ++k) {
    const double yc = s * (k + 0.5);
    for (const double xc : {0.5 * s, w - 0.5 * s}) {
      if (xc > w / 2 && k == 4 && !closed) continue;
      NewParticle np;
      np.shape_world = rectangle(s, s, {xc, yc});
      np.id = static_cast<std::int64_t>(parts.size_n());
      np.motion = Motion::kKinematic;
      append_particle(parts, np, 2500.0, kT);
    }
  }
}

// The energy of a World with a membrane and fixed supports: kinetic (free particles and nodes), the
// springs' (tension only), the membrane contacts' and the pressure's (p t times the area the membrane
// encloses with the platens). A contact piece of area A_k whose centroid lies h_k behind its segment's
// line stores (k_n / 2 l) of the integral of depth^2 along the line, k_n A_k h_k / l (l the particle's
// mean face length).
double energy(const World& w) {
  const Membrane& m = *w.membrane();
  const Particles& p = w.particles();
  const double t = w.params().thickness;
  double e = w.stats().kinetic_energy;
  for (const Vec2 v : m.velocity) e += 0.5 * m.node_mass * length_squared(v);
  for (std::size_t k = 0; k < node_count(m); ++k) {
    if (!is_segment(m, k)) continue;
    const double stretch = std::max(length(m.position[k + 1] - m.position[k]) - m.rest_length[k], 0.0);
    e += 0.5 * (m.modulus * t / m.rest_length[k]) * stretch * stretch;
  }
  for (const WallContact& c : w.wall_contacts()) {
    const auto v = p.world(c.i);
    double perimeter = 0.0;
    for (std::size_t k = 0; k < v.size(); ++k) perimeter += length(v[(k + 1) % v.size()] - v[k]);
    const double l = perimeter / static_cast<double>(v.size());
    const double h = -dot(c.geom.normal, c.geom.point - m.position[segment_of(c.wall)]);
    e += w.params().contact.kn / l * c.geom.area * h;
  }
  return e + m.pressure * t * signed_area(m.position);
}

}  // namespace

TEST(MembraneContact, APlankPressedOnItFeelsAnElasticFoundation) {
  // The pieces of a plank across several segments of a straight membrane add up to its overlap with the
  // half-plane behind the line (a wall there measures it), and push with k_n A / l (A the wall's overlap
  // area, l the plank's mean face length, 2.5 mm) through the overlap's centroid, whether the plank is
  // centred on a node or on a segment's middle.
  const double w = 0.02, h = 0.02;
  for (const double y : {0.01, 0.01025}) {
    World on_membrane(frictionless(), pressed_plank(w, y), platens(w, h));
    const int keep[] = {0, 1};
    on_membrane.set_boundary(keep, make_membrane(layout(w, h, 0.0005, 0.0, 0.0, 1e-3)));
    std::vector<Wall> walls = platens(w, h);
    Wall right;
    right.point = {w, 0.0};
    right.normal = {-1.0, 0.0};
    walls.push_back(right);
    World on_wall(frictionless(), pressed_plank(w, y), walls);
    on_membrane.step();
    on_wall.step();
    ASSERT_EQ(on_wall.wall_contacts().size(), 1U);
    const WallContact& ref = on_wall.wall_contacts()[0];
    double fn = 0.0, area = 0.0;
    int pieces = 0;
    for (const WallContact& c : on_membrane.wall_contacts()) {
      ASSERT_TRUE(is_membrane_code(c.wall));
      fn += c.fn;
      area += c.geom.area;
      ++pieces;
    }
    EXPECT_GE(pieces, 6);  // 3.1 mm of chord on 0.5 mm segments
    EXPECT_NEAR(area, ref.geom.area, 1e-9 * ref.geom.area);
    const double l = 0.0025;
    const double expect = 2e7 * ref.geom.area / l;
    EXPECT_NEAR(fn, expect, 1e-9 * expect);
    const Particles& p = on_membrane.particles();
    EXPECT_NEAR(p.force[0].x, -expect, 1e-9 * expect);
    EXPECT_NEAR(p.torque[0], on_wall.particles().torque[0] * expect / ref.fn, 1e-9 * expect * l);
  }
}

TEST(MembraneContact, AnUndampedMembraneOnFixedBlocksConservesEnergy) {
  // The pressure presses the membrane on the two closed columns of blocks; without damping it keeps
  // ringing, and its energy (kinetic, springs, contacts, pressure) must stay what it was: the contact
  // forces derive from an energy. (Spreading the walls' depth law over the pieces instead gains twice
  // the ringing's largest kinetic energy in these 8000 steps.)
  Particles parts;
  NewParticle loose;  // a free particle well inside, touching nothing: it sets the time step
  loose.shape_world = rectangle(0.001, 0.001, {0.006, 0.01});
  loose.id = 0;
  append_particle(parts, loose, 2500.0, kT);
  add_supports(parts, true);
  DemParams d = frictionless();
  d.target_dt = 2e-6;
  World world(d, std::move(parts), platens(0.012, 0.02));
  const double m = world.particles().mass[0];
  const int keep[] = {0, 1};
  world.set_boundary(keep, make_membrane(layout(0.012, 0.02, 0.0005, 1e6, 1e6 * 0.02, m)));
  // The energy at a step mixes the positions with the velocities of half a step before (leapfrog), so it
  // wobbles by a part of the ringing's energy from step to step; means over 1000 steps show the drift.
  const int steps = 8000, window = 1000;
  double first = 0.0, last = 0.0, ringing = 0.0;
  for (int step = 0; step < steps; ++step) {
    world.step();
    const double e = energy(world);
    if (step < window) first += e / window;
    if (step >= steps - window) last += e / window;
    double ke = 0.0;
    for (const Vec2 v : world.membrane()->velocity) ke += 0.5 * m * length_squared(v);
    ringing = std::max(ringing, ke);
  }
  std::printf("energy drift %.3g J over %d steps, largest kinetic energy of the nodes %.3g J\n", last - first,
              steps, ringing);
  EXPECT_GT(ringing, 1e-5);  // it does ring
  EXPECT_LT(std::abs(last - first), 0.05 * ringing);
}

namespace {

// A particle pushed with a constant force against the right side of a membrane held by the supports,
// through their gap, which it fills like a piston (10 um clearance; the supports' faces guide it without
// friction), its pointed head's vertex at y_tip.
struct Probe {
  bool stayed_inside = true;  // the piston's centroid inside the membrane's outline at every step
  double deepest = 0;         // largest membrane contact depth over the piston's size
  double longest = 0;         // longest segment over its rest length
  double travel = 0;          // how far the vertex went beyond the membrane's initial line, m
  double held = 0;            // the membrane's x force on it over the last 5000 steps, N
};

Probe push(double y_tip, double force) {
  const double w = 0.012, h = 0.02, p = 1e6;
  Particles parts;
  NewParticle piston;
  const double lo = 0.008 + 1e-5, hi = 0.010 - 1e-5;
  // 7 mm long, so that it stays in the gap however far it pushes the membrane out (some 4 mm).
  piston.shape_world = {
      {w - 0.007, lo}, {w - 0.0006, lo}, {w - 1e-5, y_tip}, {w - 0.0006, hi}, {w - 0.007, hi}};
  piston.id = 0;
  append_particle(parts, piston, 2500.0, kT);
  add_supports(parts, false);
  DemParams d = frictionless();
  d.local_damping = 0.7;
  d.target_dt = 2e-6;
  // The piston's mass as integrated (mass scaling: at least kn (target_dt / 2c)^2), for the pushing body
  // force (gravity acts on free particles only) and the nodes' mass.
  const double m = std::max(parts.mass[0], d.contact.kn * std::pow(d.target_dt / (2.0 * d.dt_safety), 2));
  d.gravity = {force / m, 0.0};
  World world(d, std::move(parts), platens(w, h));
  EXPECT_DOUBLE_EQ(world.particles().mass[0], m);
  // It must not turn: a turned piston wedges between the supports, which then take part of the push.
  world.particles().inertia[0] *= 1e6;
  // A stiff sleeve (E_m t_m = p h): the push is held by its tension once the pressure on the gap is
  // exceeded. The nodes weigh what the piston does, as in a biaxial test.
  Membrane mem = make_membrane(layout(w, h, 0.0005, p, p * h, m));
  mem.damping = 0.2 * std::sqrt(d.contact.kn * m);  // as protocols/membrane_boundary.cpp lays it
  const int keep[] = {0, 1};
  world.set_boundary(keep, mem);
  Probe r;
  const int steps = 15000, window = 5000;
  for (int step = 0; step < steps; ++step) {
    world.step();
    const Membrane& now = *world.membrane();
    r.stayed_inside = r.stayed_inside && inside(now.position, world.particles().position[0]);
    for (const WallContact& c : world.wall_contacts()) {
      if (c.i != 0) continue;
      r.deepest = std::max(r.deepest, c.geom.depth / world.particles().size[0]);
      if (step >= steps - window) r.held += c.force.x / window;
    }
    for (std::size_t k = 0; k < node_count(now); ++k) {
      if (is_segment(now, k))
        r.longest = std::max(r.longest, length(now.position[k + 1] - now.position[k]) / now.rest_length[k]);
    }
  }
  double tip = 0.0;
  for (const Vec2 v : world.particles().world(0)) tip = std::max(tip, v.x);
  r.travel = tip - w;
  return r;
}

}  // namespace

TEST(MembraneContact, AParticleDrivenAgainstItDoesNotPass) {
  // Five times the force the pressure holds on the gap (p 2 mm t = 20 N): the membrane must give way
  // and wrap the piston's head in a finger held by its tension, its vertex at a node (y = 9 mm is node
  // 18 of 0.5 mm segments) or between two nodes, with the piston inside the membrane all the time.
  const double force = 5.0 * 1e6 * 0.002 * kT;
  for (const double y : {0.009, 0.00925}) {
    const Probe r = push(y, force);
    std::printf(
        "vertex at y = %.2f mm: deepest contact %.3f sizes, longest segment %.2f L0, travel %.3f mm, "
        "membrane force %.2f N against %.1f N\n",
        1e3 * y, r.deepest, r.longest, 1e3 * r.travel, r.held, force);
    EXPECT_TRUE(r.stayed_inside);
    EXPECT_LT(r.deepest, 0.25);   // mean depth A / L; the health check stops a run at 0.5
    EXPECT_LT(r.longest, 2.0);    // no gap between two nodes half the piston's width
    EXPECT_GT(r.travel, 0.5e-3);  // the membrane did give way,
    // and holds it: the supports push across (their faces are horizontal), so over a long window the
    // membrane's force balances the push, up to the mean of the local damping on the piston, which keeps
    // ringing at its contacts (the damping force alternates with the velocity but not exactly: about 2 %
    // here; the piston's own momentum changes the mean by some 0.02 N).
    EXPECT_NEAR(r.held, -force, 0.03 * force);
  }
}
