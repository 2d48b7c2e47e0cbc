// The DEM step on small hand-made systems: energy, kinematics, time step, determinism.
#include <gtest/gtest.h>
#include <omp.h>

#include <bit>
#include <cmath>
#include <vector>

#include "dem/world.hpp"
#include "protocols/box.hpp"
#include "protocols/run.hpp"

using namespace talus;
using namespace talus::dem;

namespace {

Particles two_squares(double gap, double speed) {
  Particles p;
  NewParticle a;
  a.shape_world = rectangle(0.002, 0.002, {-0.001 - 0.5 * gap, 0.0});
  a.id = 0;
  a.velocity = {speed, 0.0};
  NewParticle b;
  b.shape_world = rectangle(0.002, 0.002, {0.001 + 0.5 * gap, 0.0});
  b.id = 1;
  b.velocity = {-speed, 0.0};
  append_particle(p, a, 2500.0, 0.01);
  append_particle(p, b, 2500.0, 0.01);
  return p;
}

DemParams undamped() {
  DemParams d;
  d.local_damping = 0.0;
  d.contact.viscous_damping = 0.0;
  return d;
}

}  // namespace

TEST(World, HeadOnCollisionWithoutDampingConservesEnergy) {
  World w(undamped(), two_squares(1e-5, 0.5));
  const double e0 = w.stats().kinetic_energy;
  bool touched = false;
  for (int s = 0; s < 20000; ++s) {
    w.step();
    touched = touched || !w.contacts().empty();
    if (touched && w.contacts().empty() && w.particles().velocity[0].x < 0.0) break;
  }
  ASSERT_TRUE(touched);
  ASSERT_TRUE(w.contacts().empty());
  EXPECT_LT(w.particles().velocity[0].x, 0.0);  // it bounced
  EXPECT_NEAR(w.stats().kinetic_energy / e0, 1.0, 0.01);
  // Head-on and symmetric: no rotation, momentum stays zero.
  EXPECT_NEAR(w.particles().omega[0], 0.0, 1e-9);
  EXPECT_NEAR(w.particles().velocity[0].x + w.particles().velocity[1].x, 0.0, 1e-12);
}

TEST(World, PeakOverlapOfACollisionMatchesTheSpring) {
  // Linear spring kn on the depth: the largest overlap is v_rel sqrt(m_eff / kn) (energy balance).
  const double v = 0.5;
  World w(undamped(), two_squares(1e-5, v));
  double max_depth = 0.0;
  for (int s = 0; s < 20000; ++s) {
    w.step();
    for (const Contact& c : w.contacts()) max_depth = std::max(max_depth, c.geom.depth);
  }
  const double m = w.particles().mass[0];
  const double expected = 2.0 * v * std::sqrt(0.5 * m / w.params().contact.kn);
  EXPECT_NEAR(max_depth / expected, 1.0, 0.01);
}

TEST(World, TimeStepFromSmallestMassAndMassScaling) {
  World w(undamped(), two_squares(1e-3, 0.0));
  const double m = 2500.0 * 0.01 * 4e-6;
  EXPECT_NEAR(w.dt(), 0.1 * 2.0 * std::sqrt(m / 2e7), 1e-18);
  DemParams scaled = undamped();
  scaled.target_dt = 1e-5;
  World ws(scaled, two_squares(1e-3, 0.0));
  EXPECT_NEAR(ws.dt(), 1e-5, 1e-18);
  // Inertia is scaled with the mass: the radius of gyration is unchanged.
  EXPECT_NEAR(ws.particles().inertia[0] / ws.particles().mass[0],
              w.particles().inertia[0] / w.particles().mass[0], 1e-18);
}

TEST(World, KinematicParticlesFollowTheAffineField) {
  Particles p = two_squares(0.01, 0.0);
  p.motion[0] = p.motion[1] = Motion::kKinematic;
  World w(undamped(), std::move(p));
  w.boundary_field() = {{0.0, 0.0}, -0.5, 0.2};
  const double x0 = w.particles().position[1].x;
  const int n = 100;
  for (int s = 0; s < n; ++s) w.step();
  // dx/dt = exx x integrates (explicitly) to x0 (1 + exx dt)^n.
  EXPECT_NEAR(w.particles().position[1].x, x0 * std::pow(1.0 - 0.5 * w.dt(), n), 1e-15);
  EXPECT_EQ(w.particles().angle[1], 0.0);
}

TEST(World, RemoveParticlesKeepsOrderAndVertexRanges) {
  protocols::Case c;
  c.sample.n_particles = 10;
  World w = protocols::build_world(c);
  Particles p = w.particles();
  const Polygon keep3 = p.world_polygon(3);
  std::vector<std::uint8_t> drop(p.size_n(), 0);
  drop[0] = drop[2] = 1;
  remove_particles(p, drop);
  ASSERT_EQ(p.size_n(), 8U);
  EXPECT_EQ(p.id[1], 3);
  EXPECT_EQ(p.world_polygon(1), keep3);
}

namespace {
std::uint64_t hash_after(int threads, int steps) {
  omp_set_num_threads(threads);
  protocols::Case c;
  c.sample.n_particles = 150;
  c.sample.seed = 9;
  c.test.kind = protocols::TestKind::kCompression;
  c.dem.local_damping = 0.7;
  World w = protocols::build_world(c);
  for (auto& wall : w.walls()) {
    wall.control = WallControl::kServo;
    wall.target_stress = 2e5;
  }
  for (int s = 0; s < steps; ++s) {
    w.step();
    protocols::update_box_lengths(w.walls());
  }
  return w.state_hash();
}
}  // namespace

TEST(World, BitIdenticalAtOneAndTwoThreads) {
  const std::uint64_t one = hash_after(1, 400);
  const std::uint64_t two = hash_after(2, 400);
  const std::uint64_t again = hash_after(1, 400);
  EXPECT_EQ(one, again);
  EXPECT_EQ(one, two);
  omp_set_num_threads(1);
}

namespace {

// A dense assembly: frictionless compaction by servo walls to 1 MPa (mass scaled to a 10 us step, as in the
// dense benchmark), friction restored.
World dense_world(int n) {
  protocols::Case c;
  c.sample.n_particles = n;
  c.sample.seed = 42;
  c.test.kind = protocols::TestKind::kCompression;
  c.dem.local_damping = 0.7;
  c.dem.target_dt = 1e-5;
  World w = protocols::build_world(c);
  protocols::Compaction k;
  k.target_stress = 1e6;
  k.wall_speed = 1.0;
  k.servo_max_speed = 0.5;
  k.tolerance = 0.05;
  k.max_unbalanced = 0.05;
  k.max_steps = 20000;
  w.set_friction(0.0);
  protocols::compact_box(w, k);
  w.set_friction(c.dem.contact.friction);
  return w;
}

// Loads of a step by the plain serial loop over its contacts, particle contacts first, with the positions
// `x` the forces were computed at (those before the step's integration).
struct Loads {
  std::vector<Vec2> force;
  std::vector<double> torque;
  std::vector<Wall> walls;
};

Loads serial_loads(const World& w, const std::vector<Vec2>& x) {
  Loads l;
  l.force.assign(x.size(), Vec2{});
  l.torque.assign(x.size(), 0.0);
  for (const Contact& c : w.contacts()) {
    l.force[c.j] += c.force;
    l.force[c.i] -= c.force;
    l.torque[c.j] += cross(c.geom.point - x[c.j], c.force);
    l.torque[c.i] -= cross(c.geom.point - x[c.i], c.force);
  }
  l.walls = w.walls();
  for (Wall& wall : l.walls) {
    wall.force = {};
    wall.normal_force = 0.0;
    wall.n_contacts = 0;
  }
  for (const WallContact& c : w.wall_contacts()) {
    l.force[c.i] += c.force;
    l.torque[c.i] += cross(c.geom.point - x[c.i], c.force);
    Wall& wall = l.walls[static_cast<std::size_t>(c.wall)];
    wall.force -= c.force;
    wall.normal_force += c.fn;
    ++wall.n_contacts;
  }
  return l;
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
bool same_bits(Vec2 a, Vec2 b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y);
}

// Particles and walls whose loads differ in any bit from the serial sums.
int mismatches(const World& w, const Loads& ref) {
  int bad = 0;
  for (std::size_t i = 0; i < ref.force.size(); ++i) {
    if (!same_bits(w.particles().force[i], ref.force[i]) ||
        !same_bits(w.particles().torque[i], ref.torque[i]))
      ++bad;
  }
  for (std::size_t k = 0; k < ref.walls.size(); ++k) {
    const Wall& a = w.walls()[k];
    const Wall& b = ref.walls[k];
    if (!same_bits(a.force, b.force) || !same_bits(a.normal_force, b.normal_force) ||
        a.n_contacts != b.n_contacts)
      ++bad;
  }
  return bad;
}

}  // namespace

TEST(World, ForceSumsAreBitIdenticalToASerialLoopAtOneAndTwoThreads) {
  omp_set_num_threads(1);
  const World dense = dense_world(200);
  ASSERT_GT(static_cast<double>(dense.contacts().size()) / static_cast<double>(dense.particles().size_n()),
            1.2);
  std::vector<std::uint64_t> hashes;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    World w = dense;
    // The top wall moves in, so that contacts change from step to step.
    w.walls()[protocols::kTop].control = WallControl::kVelocity;
    w.walls()[protocols::kTop].velocity = 0.01;
    for (int s = 0; s < 100; ++s) {
      const std::vector<Vec2> x = w.particles().position;
      w.step();
      protocols::update_box_lengths(w.walls());
      ASSERT_EQ(mismatches(w, serial_loads(w, x)), 0) << threads << " threads, step " << s;
    }
    hashes.push_back(w.state_hash());
  }
  EXPECT_EQ(hashes[0], hashes[1]);
  omp_set_num_threads(1);
}
