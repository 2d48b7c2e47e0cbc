// The numerical health check on hand-made overlaps: a contact deeper than half the smaller particle's
// size stops a run, except against a kinematic boundary particle, whose imposed motion may squeeze a
// caught fragment that deep without any instability (the limit there is a whole size).
#include <gtest/gtest.h>

#include "dem/health.hpp"
#include "dem/world.hpp"

using namespace talus;
using namespace talus::dem;

namespace {

// A 3 mm x 1 mm bar (min Feret width 1 mm) and a 3 mm square to its right overlapping it by `depth` m
// along x: the overlap is depth x 1 mm with its crossing points 1 mm apart, so A_ov / L_c = depth.
World bar_and_block(double depth, Motion block_motion) {
  Particles p;
  NewParticle bar;
  bar.shape_world = rectangle(0.003, 0.001, {0.0, 0.0});
  bar.id = 0;
  NewParticle block;
  block.shape_world = rectangle(0.003, 0.003, {0.0015 + 0.0015 - depth, 0.0});
  block.id = 1;
  block.motion = block_motion;
  append_particle(p, bar, 2500.0, 0.01);
  append_particle(p, block, 2500.0, 0.01);
  World w(DemParams{}, std::move(p), {});
  w.step();
  return w;
}

}  // namespace

TEST(Health, ContactDeeperThanHalfTheSmallerParticleStopsTheRun) {
  const World w = bar_and_block(0.6e-3, Motion::kFree);
  ASSERT_EQ(w.contacts().size(), 1U);
  EXPECT_NEAR(w.contacts()[0].geom.depth, 0.6e-3, 1e-6);
  const auto issue = check_health(w);
  ASSERT_TRUE(issue.has_value());
  EXPECT_NE(issue->what.find("particles 0 and 1 overlap by 60 %"), std::string::npos) << issue->what;
  EXPECT_FALSE(check_health(bar_and_block(0.4e-3, Motion::kFree)).has_value());
}

TEST(Health, AFragmentSqueezedByABoundaryParticleFailsOnlyBeyondAWholeSize) {
  EXPECT_FALSE(check_health(bar_and_block(0.6e-3, Motion::kKinematic)).has_value());
  const World deep = bar_and_block(1.2e-3, Motion::kKinematic);
  ASSERT_EQ(deep.contacts().size(), 1U);
  const auto issue = check_health(deep);
  ASSERT_TRUE(issue.has_value());
  EXPECT_NE(issue->what.find("overlap by 120 %"), std::string::npos) << issue->what;
  EXPECT_NE(issue->message().find("caught between boundary particles"), std::string::npos)
      << issue->message();
}
