// The likely cause of a failed run from its recent breakage events (protocols/failure_cause.hpp): a
// sharp rise names a breakage avalanche, a steady rate or a few events do not; the window the events are
// kept over, and the message's knobs; and the Stepper's failure with and without such a history.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "protocols/failure_cause.hpp"
#include "protocols/stepper.hpp"

using namespace talus;
using namespace talus::protocols;

namespace {

// One event every `every` steps over (from, to], as the Stepper records them.
void steady(std::vector<std::int64_t>& recent, std::int64_t from, std::int64_t to, std::int64_t every) {
  for (std::int64_t s = from + every; s <= to; s += every) note_breaks(recent, s, 1);
}

}  // namespace

TEST(FailureCause, ASharpRiseOfBreakageEventsIsAnAvalanche) {
  // A run breaking once every 100 steps for 60,000 steps, then 811 events within 900 steps (the seed
  // that failed at 14 MPa went from 806 to 1617 events in 900 steps): an avalanche, counted by hand.
  std::vector<std::int64_t> recent;
  steady(recent, 0, 60000, 100);
  for (std::int64_t s = 60001; s <= 60900; ++s) note_breaks(recent, s, s % 10 == 0 ? 1 : 0);
  note_breaks(recent, 60900, 721);  // the avalanche: 90 events at the tens and 721 at its last step
  const auto a = detect_avalanche(recent, 60900);
  ASSERT_TRUE(a.has_value());
  // (59900, 60900]: the steady event at 60000, 90 at the tens, 721 at 60900; (58900, 59900]: 10 steady.
  EXPECT_EQ(a->recent, 1 + 90 + 721);
  EXPECT_EQ(a->before, 10);
  const std::string why = avalanche_cause(*a);
  EXPECT_NE(why.find("breakage avalanche (812 breakage events in the last 1000 steps against 10"),
            std::string::npos)
      << why;
  for (const char* knob :
       {"breakage.fragment_settle_steps", "breakage.min_fragment_size", "test.inertial_number"})
    EXPECT_NE(why.find(knob), std::string::npos) << knob;
}

TEST(FailureCause, ASteadyRateOrAFewEventsAreNot) {
  // Fifty events per window, every window: many, but no rise.
  std::vector<std::int64_t> recent;
  steady(recent, 0, 50000, 20);
  EXPECT_FALSE(detect_avalanche(recent, 50000).has_value());
  // A rise from none to kAvalancheMinEvents - 1: too few to blame.
  std::vector<std::int64_t> few;
  note_breaks(few, 9990, kAvalancheMinEvents - 1);
  EXPECT_FALSE(detect_avalanche(few, 10000).has_value());
  note_breaks(few, 9995, 1);  // one more: kAvalancheMinEvents against none before
  EXPECT_TRUE(detect_avalanche(few, 10000).has_value());
  // Triple the window before is an avalanche, less is not: 60 against 20, then 59 against 20.
  std::vector<std::int64_t> rise;
  note_breaks(rise, 1500, 20);
  note_breaks(rise, 2500, 59);
  EXPECT_FALSE(detect_avalanche(rise, 2600).has_value());
  note_breaks(rise, 2600, 1);
  const auto a = detect_avalanche(rise, 2600);
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->recent, 60);
  EXPECT_EQ(a->before, 20);
  // Events older than the two windows no longer count: at step 5000 the rise is history.
  EXPECT_FALSE(detect_avalanche(rise, 5000).has_value());
}

TEST(FailureCause, TheHistoryKeepsOnlyTheTwoWindows) {
  std::vector<std::int64_t> recent;
  steady(recent, 0, 100000, 10);
  // Entries at steps in (100000 - 2 W, 100000]: one per 10 steps.
  EXPECT_EQ(static_cast<std::int64_t>(recent.size()), 2 * kAvalancheWindow / 10);
  EXPECT_GT(recent.front(), 100000 - 2 * kAvalancheWindow);
  EXPECT_EQ(std::string(to_string(FailureCause::kBreakageAvalanche)), "breakage_avalanche");
  EXPECT_EQ(std::string(to_string(FailureCause::kTimeStep)), "time_step");
}

namespace {

struct Quiet : Observer {
  void on_step(const dem::World&, const StepInfo&) override {}
};

// A world whose health check fails at step 50 (a particle at a non-finite position), reported to a
// Stepper whose state holds `recent` as its recent break steps.
RunOutcome fail_at_step_50(std::vector<std::int64_t> recent) {
  dem::Particles p;
  dem::NewParticle np;
  np.shape_world = rectangle(0.003, 0.001, {0.0, 0.0});
  np.id = 0;
  dem::append_particle(p, np, 2500.0, 0.01);
  dem::World w(dem::DemParams{}, std::move(p), {});
  dem::WorldRestart r = w.restart_data();
  r.step = 50;  // a step of the health check
  w.restore(std::move(r));
  w.particles().position[0].x = std::numeric_limits<double>::quiet_NaN();
  Case c;
  ProtocolState st;
  st.recent_break_steps = std::move(recent);
  Stepper stepper(c, st);
  Quiet obs;
  EXPECT_FALSE(stepper.report(w, obs, {"shear"}));
  return stepper.finish(w, "strain reached");
}

}  // namespace

TEST(FailureCause, TheStepperNamesTheAvalancheOrTheTimeStep) {
  std::vector<std::int64_t> avalanche;
  note_breaks(avalanche, 40, 30);  // 30 events at step 40, none before
  const RunOutcome a = fail_at_step_50(avalanche);
  EXPECT_TRUE(a.failed);
  EXPECT_EQ(a.failure_cause, FailureCause::kBreakageAvalanche);
  EXPECT_NE(a.stop_reason.find("step 50: particle 0 has a non-finite position"), std::string::npos)
      << a.stop_reason;
  EXPECT_NE(a.stop_reason.find("likely cause: a breakage avalanche (30 breakage events"), std::string::npos)
      << a.stop_reason;
  const RunOutcome t = fail_at_step_50({});
  EXPECT_TRUE(t.failed);
  EXPECT_EQ(t.failure_cause, FailureCause::kTimeStep);
  EXPECT_NE(t.stop_reason.find("likely cause: time step"), std::string::npos) << t.stop_reason;
  EXPECT_EQ(t.stop_reason.find("avalanche"), std::string::npos) << t.stop_reason;
}
