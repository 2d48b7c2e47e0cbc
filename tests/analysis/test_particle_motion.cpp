// The particles' motion since the start of the loading stage (analysis/particle_motion.hpp): a moved and
// turned particle's displacement and rotation, and the continuity of both through a split, where each
// fragment must start with its parent's displacement and rotation (checked on a square cut in two halves
// whose centroids are known by hand).
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/particle_motion.hpp"
#include "geometry/polygon.hpp"

using namespace talus;
using namespace talus::analysis;

namespace {

constexpr double kThickness = 0.01;
constexpr double kDensity = 2500.0;

void add(dem::Particles& p, std::int64_t id, const Polygon& shape) {
  dem::NewParticle n;
  n.shape_world = shape;
  n.id = id;
  dem::append_particle(p, n, kDensity, kThickness);
}

// A w x h rectangle centred at c, turned by `angle` (rad).
Polygon box(double w, double h, Vec2 c, double angle) {
  return transformed(rectangle(w, h), std::cos(angle), std::sin(angle), c);
}

Vec2 turn(Vec2 v, double a) {
  return {std::cos(a) * v.x - std::sin(a) * v.y, std::sin(a) * v.x + std::cos(a) * v.y};
}

}  // namespace

TEST(ParticleMotion, DisplacementAndRotationOfAMovedParticle) {
  dem::Particles p;
  add(p, 0, box(2.0, 2.0, {1.0, 1.0}, 0.0));
  add(p, 1, box(1.0, 1.0, {5.0, 1.0}, 0.0));
  const MotionReference ref = motion_reference(p);
  p.position[0] += Vec2{0.3, -0.1};
  p.angle[0] += 0.2;
  const ParticleMotion m = motion_since(ref, p);
  EXPECT_NEAR(m.displacement[0].x, 0.3, 1e-15);
  EXPECT_NEAR(m.displacement[0].y, -0.1, 1e-15);
  EXPECT_NEAR(m.rotation[0], 0.2, 1e-15);
  EXPECT_EQ(m.displacement[1].x, 0.0);
  EXPECT_EQ(m.rotation[1], 0.0);
  // A particle the reference does not know (born before the stage's fragments were tracked) has none.
  add(p, 7, box(1.0, 1.0, {9.0, 1.0}, 0.0));
  EXPECT_EQ(motion_since(ref, p).displacement[2].y, 0.0);
}

TEST(ParticleMotion, FragmentsStartWithTheirParentsDisplacementAndRotation) {
  dem::Particles p;
  add(p, 0, box(2.0, 2.0, {1.0, 1.0}, 0.0));
  add(p, 1, box(1.0, 1.0, {5.0, 1.0}, 0.0));
  MotionReference ref = motion_reference(p);
  // The parent moves by d and turns by a, then splits into its two 1 x 2 halves; the fragments are
  // born at angle 0 with their shapes in world coordinates (as World::apply_splits makes them).
  const Vec2 d{0.3, -0.1};
  const double a = 0.2;
  const Vec2 c = Vec2{1.0, 1.0} + d;
  dem::Particles q;
  add(q, 1, box(1.0, 1.0, {5.0, 1.0}, 0.0));
  add(q, 2, box(1.0, 2.0, c + turn({-0.5, 0.0}, a), a));
  add(q, 3, box(1.0, 2.0, c + turn({0.5, 0.0}, a), a));
  ASSERT_NEAR(q.angle[1], 0.0, 0.0);
  inherit_reference(ref, q, 0, a, 2, 3);
  EXPECT_EQ(ref.id, (std::vector<std::int64_t>{1, 2, 3}));  // the parent's entry is gone
  const ParticleMotion m = motion_since(ref, q);
  for (std::size_t i : {1U, 2U}) {
    EXPECT_NEAR(m.displacement[i].x, d.x, 1e-14) << i;
    EXPECT_NEAR(m.displacement[i].y, d.y, 1e-14) << i;
    EXPECT_NEAR(m.rotation[i], a, 1e-15) << i;
  }
  // Then each fragment moves on its own.
  q.position[1] += Vec2{0.05, 0.0};
  q.angle[1] += 0.1;
  const ParticleMotion later = motion_since(ref, q);
  EXPECT_NEAR(later.displacement[1].x, d.x + 0.05, 1e-14);
  EXPECT_NEAR(later.rotation[1], a + 0.1, 1e-15);
  EXPECT_NEAR(later.displacement[2].x, d.x, 1e-14);
}

TEST(ParticleMotion, FragmentsOfAParentWithoutReferenceGetNone) {
  dem::Particles p;
  add(p, 1, box(1.0, 1.0, {5.0, 1.0}, 0.0));
  MotionReference ref = motion_reference(p);
  add(p, 4, box(1.0, 2.0, {0.5, 1.0}, 0.0));
  add(p, 5, box(1.0, 2.0, {1.5, 1.0}, 0.0));
  inherit_reference(ref, p, 0, 0.0, 4, 5);
  EXPECT_EQ(ref.id, (std::vector<std::int64_t>{1}));
  EXPECT_EQ(motion_since(ref, p).displacement[1].x, 0.0);
}
