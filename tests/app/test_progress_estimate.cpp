// The estimate behind the progress line (apps/talus/progress_estimate.hpp): each stage's steps left from
// its measure and pace or its prior, the overall percentage of steps, the ETA at the current rate, the
// rate itself from the samples (after a resume too) and the durations as printed.
#include "progress_estimate.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace {

using talus::app::current_rate;
using talus::app::estimate_progress;
using talus::app::format_duration;
using talus::app::ProgressSample;
using talus::app::RunMeasurements;
using talus::app::stage_outlook;
using talus::app::StageMeasure;
using talus::app::StageOutlook;
using talus::app::steps_to_target;
namespace protocols = talus::protocols;

protocols::Case biaxial_case() {
  protocols::Case c;
  c.test.kind = protocols::TestKind::kBiaxial;
  c.test.axial_strain_max = 0.2;
  c.test.hold_steps = 500;
  c.test.max_steps = 1000000;
  c.breakage.enabled = true;
  return c;
}

TEST(StepsToTarget, LinearExtrapolationOfTheRecentPace) {
  EXPECT_DOUBLE_EQ(steps_to_target({0.05, 0.2, 1e-5}), 15000.0);
  EXPECT_DOUBLE_EQ(steps_to_target({3.0, 1.2, -1e-4}), 18000.0);  // a falling specific volume
  EXPECT_EQ(steps_to_target({0.2, 0.2, 1e-5}), 0.0);
  EXPECT_LT(steps_to_target({0.05, 0.2, 0.0}), 0.0);    // no pace yet
  EXPECT_LT(steps_to_target({0.05, 0.2, -1e-5}), 0.0);  // moving away
}

// In the compaction every later stage has its prior: relaxation its minimum, confining reach + hold, the
// shear the strain over rate x dt.
TEST(StageOutlook, BiaxialCompactionCountsEveryStage) {
  const protocols::Case c = biaxial_case();
  RunMeasurements m;
  m.stage = "compaction";
  m.step = 20000;
  m.stage_steps = 20000;
  m.dt = 2e-6;
  m.shear_rate = 2.5;
  m.measure = {2.2, talus::app::kDenseSpecificVolume, -1e-4};
  const std::vector<StageOutlook> s = stage_outlook(c, m);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0].name, "compaction");
  EXPECT_NEAR(s[0].steps_left, 10000.0, 1e-6);
  EXPECT_FALSE(s[0].checks_breakage);
  EXPECT_DOUBLE_EQ(s[1].steps_left, 100.0);
  EXPECT_DOUBLE_EQ(s[2].steps_left, 1000.0);
  EXPECT_TRUE(s[2].checks_breakage);
  EXPECT_NEAR(s[3].steps_left, 0.2 / (2.5 * 2e-6), 1e-6);
  EXPECT_TRUE(s[3].checks_breakage);
  // Without a pace the compaction cannot be told: no estimate at all.
  m.measure.per_step = 0.0;
  EXPECT_FALSE(stage_outlook(c, m)[0].known);
  EXPECT_FALSE(estimate_progress(m.step, stage_outlook(c, m), 5000.0, c.test.max_steps).known);
  // At the dense state only the servo's settling is left, which is not predicted.
  m.measure.value = 1.19;
  EXPECT_TRUE(stage_outlook(c, m)[0].known);
  EXPECT_EQ(stage_outlook(c, m)[0].steps_left, 0.0);
}

TEST(StageOutlook, BiaxialConfiningAndShear) {
  const protocols::Case c = biaxial_case();
  RunMeasurements m;
  m.stage = "confining";
  m.stage_steps = 300;
  m.dt = 2e-6;
  m.shear_rate = 2.5;
  std::vector<StageOutlook> s = stage_outlook(c, m);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s[0].steps_left, 700.0);
  EXPECT_NEAR(s[1].steps_left, 40000.0, 1e-6);
  // A confining stage past its prior has nothing left that can be told.
  m.stage_steps = 5000;
  EXPECT_EQ(stage_outlook(c, m)[0].steps_left, 0.0);
  // In shear the measured pace wins over the prior (the time step may have changed with breakage).
  m.stage = "shear";
  m.axial_strain = 0.1;
  m.measure = {0.1, 0.2, 4e-6};
  s = stage_outlook(c, m);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s[0].steps_left, 25000.0, 1e-6);
  m.measure.per_step = 0.0;
  EXPECT_NEAR(stage_outlook(c, m)[0].steps_left, 20000.0, 1e-6);  // 0.1 / (2.5 x 2e-6)
}

TEST(StageOutlook, CompressionAndDeposition) {
  protocols::Case c;
  c.test.kind = protocols::TestKind::kCompression;
  c.test.axial_strain_max = 0.05;
  RunMeasurements m;
  m.stage = "compaction";
  m.dt = 1e-6;
  m.shear_rate = 0.05;
  m.measure = {1.5, 1.2, -1e-5};
  std::vector<StageOutlook> s = stage_outlook(c, m);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[0].steps_left, 30000.0, 1e-6);
  EXPECT_NEAR(s[1].steps_left, 1e6, 1e-3);  // 0.05 / (0.05 x 1e-6)
  c.test.kind = protocols::TestKind::kDeposition;
  c.test.min_steps = 1000;
  m.stage = "deposition";
  m.step = 200;
  m.measure = {-5.0, -20.0, -0.01};  // log kinetic energy falling toward settle_ratio x its peak
  s = stage_outlook(c, m);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s[0].steps_left, 1500.0, 1e-9);
  m.measure = {-5.0, -20.0, -0.1};  // 150 steps at this pace, but at least min_steps in all
  EXPECT_NEAR(stage_outlook(c, m)[0].steps_left, 800.0, 1e-9);
  m.measure.per_step = 0.01;  // still rising: cannot be told
  EXPECT_FALSE(stage_outlook(c, m)[0].known);
}

TEST(EstimateProgress, PercentOfStepsAndEtaAtTheCurrentRate) {
  std::vector<StageOutlook> s = {{"shear", 30000.0, true, true}};
  auto e = estimate_progress(70000, s, 1500.0, 1000000);
  ASSERT_TRUE(e.known);
  ASSERT_TRUE(e.eta_known);
  EXPECT_DOUBLE_EQ(e.percent, 70.0);
  EXPECT_DOUBLE_EQ(e.eta_s, 20.0);
  EXPECT_FALSE(e.eta_lower_bound);
  // Capped at test.max_steps: the run stops there whatever the strain.
  e = estimate_progress(70000, s, 1500.0, 85000);
  EXPECT_NEAR(e.percent, 100.0 * 70000 / 85000, 1e-9);
  EXPECT_DOUBLE_EQ(e.eta_s, 10.0);
  // Stages with breakage checks still to come while the current one has none: a lower bound.
  s = {{"compaction", 20000.0, true, false}, {"relaxation", 100.0}, {"confining", 1000.0, true, true}};
  e = estimate_progress(10000, s, 10000.0, 0);
  EXPECT_TRUE(e.eta_lower_bound);
  EXPECT_DOUBLE_EQ(e.eta_s, 2.11);
  EXPECT_NEAR(e.percent, 100.0 * 10000 / 31100, 1e-9);
  // No rate yet: the percentage, no ETA; an unknown stage: neither.
  e = estimate_progress(10000, s, 0.0, 0);
  EXPECT_TRUE(e.known);
  EXPECT_FALSE(e.eta_known);
  s[0].known = false;
  EXPECT_FALSE(estimate_progress(10000, s, 10000.0, 0).known);
  // Done: 100 %, nothing left.
  e = estimate_progress(5000, std::vector<StageOutlook>{{"shear", 0.0}}, 0.0, 0);
  EXPECT_DOUBLE_EQ(e.percent, 100.0);
  EXPECT_TRUE(e.eta_known);
  EXPECT_EQ(e.eta_s, 0.0);
}

// The rate is the steps over the seconds between samples: right after a resume from step 73932 it is the
// resumed run's rate, not the absolute step over the process's time (about 20 times too high here).
TEST(CurrentRate, StepsOverSecondsOfTheCurrentStage) {
  std::vector<ProgressSample> w = {{0.25, 73932 + 400, 0, 0.0}, {2.25, 73932 + 3600, 0, 0.0}};
  EXPECT_DOUBLE_EQ(current_rate(w, 0), 1600.0);
  // A new stage with one sample only: the whole window; with two, its own.
  w.push_back({2.5, 73932 + 3700, 1, 0.0});
  EXPECT_DOUBLE_EQ(current_rate(w, 1), 3300.0 / 2.25);
  w.push_back({3.0, 73932 + 3800, 1, 0.0});
  EXPECT_DOUBLE_EQ(current_rate(w, 1), 200.0);
  EXPECT_EQ(current_rate(std::vector<ProgressSample>{{1.0, 10, 0, 0.0}}, 0), 0.0);
}

TEST(FormatDuration, AsAPersonReadsIt) {
  EXPECT_EQ(format_duration(0.4), "0 s");
  EXPECT_EQ(format_duration(42.0), "42 s");
  EXPECT_EQ(format_duration(185.0), "3 min 05 s");
  EXPECT_EQ(format_duration(7620.0), "2 h 07 min");
  EXPECT_EQ(format_duration(-3.0), "0 s");
}

}  // namespace
