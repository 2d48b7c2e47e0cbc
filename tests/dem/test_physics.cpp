// Assemblies: deposition under gravity, Newton's third law, wall squeeze and servo (docs/method.md).
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>

#include "analysis/measure.hpp"
#include "dem/world.hpp"
#include "protocols/box.hpp"
#include "protocols/run.hpp"

using namespace talus;
using namespace talus::dem;
using protocols::kTop;

namespace {

class NullObserver : public protocols::Observer {
 public:
  void on_step(const World&, const protocols::StepInfo&) override {}
};

protocols::Case compression_case(int n, std::uint64_t seed) {
  protocols::Case c;
  c.sample.n_particles = n;
  c.sample.seed = seed;
  c.test.kind = protocols::TestKind::kCompression;
  c.dem.local_damping = 0.7;
  // Mass scaling to a 2 us step keeps these quasi-static tests short; statics do not depend on mass.
  c.dem.target_dt = 2e-6;
  return c;
}

// Compacts a sample to `target` (Pa) with the box protocol; returns the steps it took. The walls close in
// at 1 m/s until the servo takes over (twice the protocol's default: the same packing criteria, within 1 %
// of the target and in equilibrium, reached in fewer steps).
std::int64_t compact(World& w, double target) {
  protocols::Compaction k;
  k.target_stress = target;
  k.wall_speed = 1.0;
  return protocols::compact_box(w, k);
}

void run_steps(World& w, int n) {
  for (int s = 0; s < n; ++s) {
    w.step();
    protocols::update_box_lengths(w.walls());
  }
}

}  // namespace

TEST(Deposition, SettlesWithSmallOverlapAndPlausibleCoordination) {
  omp_set_num_threads(1);
  protocols::Case c;
  c.sample.n_particles = 250;
  c.sample.seed = 4;
  c.dem.local_damping = 0.3;
  c.dem.target_dt = 1e-5;
  c.dem.gravity = {0.0, -9.81};
  c.test.kind = protocols::TestKind::kDeposition;
  c.test.max_steps = 150000;
  World w = protocols::build_world(c);
  double peak = 0.0;
  NullObserver obs;
  struct Peak : protocols::Observer {
    double* peak;
    void on_step(const World& world, const protocols::StepInfo&) override {
      *peak = std::max(*peak, world.stats().kinetic_energy);
    }
  } track;
  track.peak = &peak;
  const protocols::RunOutcome r = protocols::run_case(c, w, track);
  EXPECT_EQ(r.stop_reason, "settled");
  const StepStats s = w.stats();
  EXPECT_LT(s.kinetic_energy, 1e-6 * peak);
  EXPECT_LT(s.max_overlap_ratio, 0.01);
  EXPECT_GT(s.coordination, 2.0);
  EXPECT_LT(s.coordination, 6.0);
  // Everything is still inside the box.
  for (const Vec2 x : w.particles().position) {
    EXPECT_GT(x.y, 0.0);
    EXPECT_GT(x.x, 0.0);
  }
}

TEST(Assembly, ContactForcesObeyNewtonsThirdLawEveryStep) {
  omp_set_num_threads(1);
  World w = protocols::build_world(compression_case(120, 2));
  compact(w, 1e6);
  for (int s = 0; s < 1500; ++s) {
    w.step();
    protocols::update_box_lengths(w.walls());
    Vec2 sum{};
    double scale = 0.0;
    for (std::size_t i = 0; i < w.particles().size_n(); ++i) {
      sum += w.particles().force[i];
      scale += length(w.particles().force[i]);
    }
    for (const Wall& wall : w.walls()) {
      sum += wall.force;
      scale += length(wall.force);
    }
    ASSERT_LE(length(sum), 1e-12 * std::max(scale, 1e-300)) << "step " << s;
  }
  EXPECT_GT(w.contacts().size(), 100U);  // a dense assembly, not a gas
}

TEST(Assembly, ServoBringsWallStressesToTarget) {
  omp_set_num_threads(1);
  World w = protocols::build_world(compression_case(120, 5));
  const double target = 1e6;
  protocols::Compaction k;
  k.target_stress = target;
  k.tolerance = 0.01;
  EXPECT_LT(protocols::compact_box(w, k), k.max_steps);
  const double t = w.params().thickness;
  for (const Wall& wall : w.walls()) EXPECT_NEAR(wall_stress(wall, t) / target, 1.0, 0.01);
  // ... and holds the isotropic stress: the mean of the four wall stresses, averaged over the next
  // 2000 steps, stays within 1 %. (A single wall can sit a few % off while the packing creeps: the servo
  // is proportional, so a wall that has to keep moving needs a stress gap to move.)
  double mean = 0.0;
  for (int s = 0; s < 2000; ++s) {
    run_steps(w, 1);
    for (const Wall& wall : w.walls()) mean += wall_stress(wall, t) / 8000.0;
  }
  EXPECT_NEAR(mean / target, 1.0, 0.01);
}

TEST(Assembly, SqueezedBoxGivesMonotoneReproducibleWallForce) {
  // One-dimensional compression of a dense sample: compacted to 1 MPa without friction (a dense,
  // stable packing), friction restored, then the side and bottom walls are locked and the top wall moves
  // in at a constant strain rate of 0.5 /s (1e-6 strain per step). After 1 % of strain (the packing
  // adapts from the isotropic to the one-dimensional stress state) the force must rise at every sample
  // (each 0.2 % of strain, over 2 %). The squeeze runs twice from the one compacted state, and the two
  // force histories must be the same bits.
  omp_set_num_threads(1);
  World compacted = protocols::build_world(compression_case(120, 8));
  compacted.set_friction(0.0);
  compact(compacted, 1e6);
  compacted.set_friction(0.5);
  auto squeeze = [&compacted](std::vector<double>& forces) {
    World w = compacted;
    for (auto& wall : w.walls()) {
      wall.control = WallControl::kVelocity;
      wall.velocity = 0.0;
    }
    w.walls()[kTop].velocity = 0.5 * protocols::box_height(w.walls());  // m/s
    run_steps(w, 10000);
    for (int k = 0; k < 10; ++k) {
      run_steps(w, 2000);
      forces.push_back(w.walls()[kTop].normal_force);
    }
  };
  std::vector<double> a;
  std::vector<double> b;
  squeeze(a);
  squeeze(b);
  EXPECT_EQ(a, b);  // bit-identical repeat
  for (std::size_t k = 1; k < a.size(); ++k) EXPECT_GT(a[k], a[k - 1]) << k;
  EXPECT_GT(a.back(), 1.5 * a.front());
}
