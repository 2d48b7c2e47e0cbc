// The Rothenburg stress tensor (sign on hand-made pairs, boundary stress in a compacted box) and the
// assembly scalars.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <cstdio>

#include "analysis/rothenburg.hpp"
#include "dem/world.hpp"
#include "geometry/polygon.hpp"
#include "protocols/box.hpp"
#include "protocols/run.hpp"

using namespace talus;
using namespace talus::analysis;

namespace {

dem::DemParams quiet() {
  dem::DemParams d;
  d.local_damping = 0.0;
  d.contact.viscous_damping = 0.0;
  return d;
}

dem::NewParticle square(double side, Vec2 centre, std::int64_t id) {
  dem::NewParticle n;
  n.shape_world = rectangle(side, side, centre);
  n.id = id;
  return n;
}

}  // namespace

TEST(Rothenburg, PairPressedAlongXIsCompressionPositive) {
  // Particle i at the origin, j at (d, 0); the contact pushes j away from i: f on j = (F, 0), l = (d, 0).
  // sigma_xx = F d / (A t) > 0, the rest 0. F = 100 N, d = 2 mm, A = 4e-6 m^2, t = 0.01 m: 5 MPa.
  const BranchForce pair{{2e-3, 0.0}, {100.0, 0.0}};
  const Stress2 s = rothenburg_stress(std::span(&pair, 1), 4e-6, 0.01);
  EXPECT_NEAR(s.xx, 5e6, 1e-6);
  EXPECT_GT(s.xx, 0.0);
  EXPECT_EQ(s.yy, 0.0);
  EXPECT_EQ(s.xy, 0.0);
  // Pulled together (an adhesive force on j towards i): tension, negative.
  const BranchForce pull{{2e-3, 0.0}, {-100.0, 0.0}};
  EXPECT_LT(rothenburg_stress(std::span(&pull, 1), 4e-6, 0.01).xx, 0.0);
}

TEST(Rothenburg, ObliquePairIsSymmetrised) {
  // l = (3, 4) mm, f = (30, 40) N along l plus a tangential (-8, 6) N: f = (22, 46).
  // sxx = 22 * 3e-3 / V, syy = 46 * 4e-3 / V, sxy = (22 * 4e-3 + 46 * 3e-3) / 2 / V, V = 1e-5 * 0.01.
  const BranchForce c{{3e-3, 4e-3}, {22.0, 46.0}};
  const double v = 1e-5 * 0.01;
  const Stress2 s = rothenburg_stress(std::span(&c, 1), 1e-5, 0.01);
  EXPECT_NEAR(s.xx, 0.066 / v, 1e-6);
  EXPECT_NEAR(s.yy, 0.184 / v, 1e-6);
  EXPECT_NEAR(s.xy, 0.113 / v, 1e-6);
}

TEST(Rothenburg, TwoOverlappingSquaresInAWorld) {
  // Two 2 mm squares side by side along x, overlapping by 10 um, at rest: one step computes the contact.
  // The force on j points along +x (from i to j), the branch vector too: sxx = F_x (x_j - x_i) / (A t).
  dem::Particles p;
  dem::append_particle(p, square(2e-3, {-1e-3 + 5e-6, 0.0}, 0), 2500.0, 0.01);
  dem::append_particle(p, square(2e-3, {1e-3 - 5e-6, 0.0}, 1), 2500.0, 0.01);
  dem::World w(quiet(), std::move(p));
  w.step();
  ASSERT_EQ(w.contacts().size(), 1U);
  const dem::Contact& c = w.contacts()[0];
  EXPECT_GT(c.force.x, 0.0);
  // Depth law: F = kn * depth = 2e7 * 1e-5 = 200 N.
  EXPECT_NEAR(c.force.x, 200.0, 1.0);
  const double area = 4e-3 * 2e-3;
  const Stress2 s = rothenburg_stress(w, area);
  // The branch vector is read after the step, which moved each particle by about (F / m) dt^2 = 0.4 um
  // away from the other: exact against the current positions, within 1e-3 of the initial 2 mm - 10 um.
  const Vec2 l = w.particles().position[c.j] - w.particles().position[c.i];
  EXPECT_GT(s.xx, 0.0);
  EXPECT_NEAR(s.xx, c.force.x * l.x / (area * 0.01), 1e-9 * s.xx);
  EXPECT_NEAR(s.xx, c.force.x * (2e-3 - 1e-5) / (area * 0.01), 1e-3 * s.xx);
  EXPECT_NEAR(s.yy, 0.0, 1e-9 * s.xx);
  EXPECT_NEAR(s.xy, 0.0, 1e-9 * s.xx);
  EXPECT_EQ(branch_forces(w, RothenburgTerms::kParticles).size(), 1U);
}

TEST(Rothenburg, SquareSqueezedBetweenTwoWallsGivesTheWallStress) {
  // A 2 mm square between walls at x = -/+ (1 mm - 10 um). Each wall pushes with F inwards; the wall
  // terms are f_on_wall (x) (c - x_p): left (-F)(-a) and right (F)(a), a = |c - x_p| (the contact point is
  // the overlap centroid, 5 um inside the square's face). sxx = F (c_right - c_left) / (A t); with the box
  // A = W H the wall stress F / (H t) differs by (W - (c_r - c_l)) / W = 5e-3 here.
  dem::Particles p;
  dem::append_particle(p, square(2e-3, {0.0, 0.0}, 0), 2500.0, 0.01);
  const double half = 1e-3 - 1e-5;
  std::vector<dem::Wall> walls = protocols::make_box_walls(-half, half, -5e-3, 5e-3);
  dem::World w(quiet(), std::move(p), walls);
  w.step();
  ASSERT_EQ(w.wall_contacts().size(), 2U);
  double f = 0.0;
  double span = 0.0;
  for (const dem::WallContact& c : w.wall_contacts()) {
    f += 0.5 * std::abs(c.force.x);
    span += std::abs(c.geom.point.x);
  }
  EXPECT_NEAR(f, 200.0, 1.0);
  const double height = 2e-3;  // the loaded height (the square's side)
  const double area = 2.0 * half * height;
  const Stress2 s = rothenburg_stress(w, area);
  EXPECT_NEAR(s.xx, f * span / (area * 0.01), 1e-9 * s.xx);
  EXPECT_NEAR(s.xx / (f / (height * 0.01)), 1.0, 0.006);
  EXPECT_NEAR(s.yy, 0.0, 1e-9 * s.xx);
  // Without the wall terms there is nothing.
  EXPECT_EQ(rothenburg_stress(w, area, RothenburgTerms::kParticles).xx, 0.0);
}

namespace {

// A 60-particle sample compacted to 1 MPa by four servo walls until every wall stress is within 1 % and
// the assembly is in equilibrium (unbalanced force ratio below 1 %). Contact friction mu (walls too).
dem::World compacted_box(double mu) {
  omp_set_num_threads(1);
  protocols::Case c;
  c.sample.n_particles = 60;
  c.sample.seed = 5;
  c.test.kind = protocols::TestKind::kCompression;
  c.dem.local_damping = 0.7;
  c.dem.target_dt = 2e-6;  // mass scaling: statics do not depend on mass
  c.dem.contact.friction = mu;
  dem::World w = protocols::build_world(c);
  protocols::Compaction k;
  k.target_stress = 1e6;
  EXPECT_LT(protocols::compact_box(w, k), k.max_steps);
  return w;
}

struct BoxState {
  double area = 0;
  Vec2 centre;
  double wall_xx = 0;  // mean of the left and right wall stresses F_n / (L t), Pa
  double wall_yy = 0;  // bottom and top
};

BoxState box_state(const dem::World& w) {
  const auto& walls = w.walls();
  const double t = w.params().thickness;
  BoxState b;
  b.area = protocols::box_width(walls) * protocols::box_height(walls);
  b.centre = {0.5 * (walls[protocols::kLeft].point.x + walls[protocols::kRight].point.x),
              0.5 * (walls[protocols::kBottom].point.y + walls[protocols::kTop].point.y)};
  b.wall_xx =
      0.5 * (dem::wall_stress(walls[protocols::kLeft], t) + dem::wall_stress(walls[protocols::kRight], t));
  b.wall_yy =
      0.5 * (dem::wall_stress(walls[protocols::kBottom], t) + dem::wall_stress(walls[protocols::kTop], t));
  return b;
}

}  // namespace

TEST(Rothenburg, FrictionlessCompactedBoxEqualsTheWallStresses) {
  // Without friction the walls carry normal forces only, so the boundary stress is the pair of wall
  // stresses F_n / (L t); in equilibrium the Rothenburg tensor (walls included) must equal them.
  const dem::World w = compacted_box(0.0);
  const BoxState b = box_state(w);
  const Stress2 s = rothenburg_stress(w, b.area);
  EXPECT_NEAR(s.xx / b.wall_xx, 1.0, 0.02);
  EXPECT_NEAR(s.yy / b.wall_yy, 1.0, 0.02);
  EXPECT_LT(std::abs(s.xy), 0.02 * 0.5 * (b.wall_xx + b.wall_yy));
  const Stress2 bs = wall_boundary_stress(w, b.area, b.centre);
  EXPECT_NEAR(bs.xx / b.wall_xx, 1.0, 0.01);
  EXPECT_NEAR(bs.yy / b.wall_yy, 1.0, 0.01);
  std::printf("mu 0: boundary (%.4g, %.4g, %.4g) Pa\n", bs.xx, bs.yy, bs.xy);
  const Stress2 inner = rothenburg_stress(w, b.area, RothenburgTerms::kParticles);
  std::printf(
      "mu 0: walls (%.4g, %.4g) Pa, Rothenburg (%.4g, %.4g, %.4g) Pa, particle contacts only "
      "(%.4g, %.4g) Pa\n",
      b.wall_xx, b.wall_yy, s.xx, s.yy, s.xy, inner.xx, inner.yy);
  // The scalars from it: p2d is the 1 MPa target, and the void ratio is that of a dense packing.
  EXPECT_NEAR(stress_scalars(s).p2d / 1e6, 1.0, 0.02);
  const double e = void_ratio(b.area, w.particles().area);
  EXPECT_GT(e, 0.05);
  EXPECT_LT(e, 0.5);
}

TEST(Rothenburg, FrictionalCompactedBoxEqualsTheBoundaryStress) {
  // With friction (mu = 0.5, walls too) the tensor equals the full boundary stress of the wall contact
  // forces (normal and tangential, about the box centre) within 2 % of the mean stress; the wall
  // stresses F_n / (L t) alone are not the mean stress then (the side walls' friction carries part of
  // the vertical load), so they are only compared loosely.
  const dem::World w = compacted_box(0.5);
  const BoxState b = box_state(w);
  const Stress2 s = rothenburg_stress(w, b.area);
  const Stress2 bs = wall_boundary_stress(w, b.area, b.centre);
  const double scale = 0.5 * (bs.xx + bs.yy);
  EXPECT_NEAR(s.xx, bs.xx, 0.02 * scale);
  EXPECT_NEAR(s.yy, bs.yy, 0.02 * scale);
  EXPECT_NEAR(s.xy, bs.xy, 0.02 * scale);
  std::printf(
      "mu 0.5: walls (%.4g, %.4g) Pa, boundary (%.4g, %.4g, %.4g) Pa, Rothenburg (%.4g, %.4g, %.4g) Pa\n",
      b.wall_xx, b.wall_yy, bs.xx, bs.yy, bs.xy, s.xx, s.yy, s.xy);
}

TEST(AssemblyScalars, VoidRatioAndSpecificVolumeByHand) {
  // A 10 x 10 mm box holding particles of 30, 20 and 30 mm^2: solids 80, voids 20, e = 0.25, v = 1.25.
  const std::vector<double> areas{30e-6, 20e-6, 30e-6};
  EXPECT_NEAR(void_ratio(100e-6, areas), 0.25, 1e-12);
  EXPECT_NEAR(specific_volume(void_ratio(100e-6, 80e-6)), 1.25, 1e-12);
  EXPECT_EQ(void_ratio(100e-6, 0.0), 0.0);
}

TEST(AssemblyScalars, StressScalarsByHand) {
  // s1 = 3, s3 = 1 MPa: p = (3 + 2)/3 = 5/3, q = 2, p2d = 2, sin phi = 2/4 = 0.5 (phi = 30 deg).
  const StressScalars a = stress_scalars(3e6, 1e6);
  EXPECT_NEAR(a.p, 5e6 / 3.0, 1e-6);
  EXPECT_DOUBLE_EQ(a.q, 2e6);
  EXPECT_DOUBLE_EQ(a.p2d, 2e6);
  EXPECT_DOUBLE_EQ(a.sin_phi, 0.5);
  // From a tensor: sxx = 2, syy = 2, sxy = 1 MPa has principal values 3 and 1 MPa.
  const StressScalars b = stress_scalars(Stress2{2e6, 2e6, 1e6});
  EXPECT_NEAR(b.sigma1, 3e6, 1e-6);
  EXPECT_NEAR(b.sigma3, 1e6, 1e-6);
  EXPECT_NEAR(b.sin_phi, 0.5, 1e-12);
  EXPECT_EQ(stress_scalars(0.0, 0.0).sin_phi, 0.0);
}

TEST(AssemblyScalars, InertialNumberByHand) {
  // rate 0.01 /s, d = 3 mm, density 2500, p = 1e6 Pa: I = 0.01 * 3e-3 * sqrt(2.5e-3) = 1.5e-6.
  const auto i = inertial_number(-0.01, 3e-3, 2500.0, 1e6);
  ASSERT_TRUE(i.has_value());
  EXPECT_NEAR(*i, 1.5e-6, 1e-18);
  EXPECT_FALSE(inertial_number(0.01, 3e-3, 2500.0, 0.0).has_value());
}
