// World::apply_splits: fragments replace their parent with mass, momentum and area conserved.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/world.hpp"
#include "geometry/split.hpp"
#include "protocols/run.hpp"

using namespace talus;
using namespace talus::dem;

namespace {

struct Totals {
  double area = 0, mass = 0;
  Vec2 momentum;
  double angular = 0;  // about the origin, kg m^2/s
};

Totals totals(const Particles& p) {
  Totals t;
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    t.area += p.area[i];
    t.mass += p.mass[i];
    t.momentum += p.mass[i] * p.velocity[i];
    t.angular += p.inertia[i] * p.omega[i] + p.mass[i] * cross(p.position[i], p.velocity[i]);
  }
  return t;
}

}  // namespace

TEST(Split, ConservesAreaMassMomentumAndAngularMomentum) {
  protocols::Case c;
  c.sample.n_particles = 30;
  c.dem.local_damping = 0.0;
  World w = protocols::build_world(c);
  Particles& p = w.particles();
  Rng rng(3);
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    p.velocity[i] = {rng.uniform(-1, 1), rng.uniform(-1, 1)};
    p.omega[i] = rng.uniform(-100, 100);
  }
  const Totals before = totals(p);
  std::vector<Split> splits;
  for (std::uint32_t i : {3U, 7U, 20U}) {
    auto cut =
        split_by_line(p.world(i), p.position[i] + Vec2{1e-4, 0.0}, {std::cos(0.3 * i), std::sin(0.3 * i)});
    ASSERT_TRUE(cut);
    splits.push_back({i, cut->left, cut->right});
  }
  const std::int64_t parent3 = p.id[3];
  const auto ids = w.apply_splits(splits);
  const Totals after = totals(w.particles());
  EXPECT_EQ(w.particles().size_n(), 33U);
  EXPECT_NEAR(after.area / before.area, 1.0, 1e-12);
  EXPECT_NEAR(after.mass / before.mass, 1.0, 1e-12);
  EXPECT_NEAR(length(after.momentum - before.momentum), 0.0, 1e-12 * length(before.momentum));
  EXPECT_NEAR(after.angular, before.angular, 1e-12 * std::abs(before.angular) + 1e-18);
  // Genealogy: the parent is gone, its fragments name it and are one generation younger.
  const Particles& q = w.particles();
  for (std::size_t i = 0; i < q.size_n(); ++i) EXPECT_NE(q.id[i], parent3);
  ASSERT_EQ(ids.size(), 3U);
  const std::size_t ia = q.size_n() - 6;  // fragments are appended in split order
  EXPECT_EQ(q.id[ia], ids[0].a);
  EXPECT_EQ(q.parent_id[ia], parent3);
  EXPECT_EQ(q.generation[ia], 1);
  EXPECT_EQ(q.origin_id[ia], parent3);
  for (std::size_t i = 1; i < q.size_n(); ++i) EXPECT_LT(q.id[i - 1], q.id[i]);  // index order = id order
}
