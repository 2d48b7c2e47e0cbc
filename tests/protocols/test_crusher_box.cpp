// Breakage inside the DEM on a small crushed box: bookkeeping and determinism with breakage on.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include "analysis/measure.hpp"
#include "coupling/crusher.hpp"
#include "io/case_config.hpp"
#include "protocols/box.hpp"
#include "protocols/run.hpp"

using namespace talus;
using namespace talus::coupling;
using namespace talus::protocols;

namespace {

// examples/crush_box.toml in small: 60 particles compacted without friction to 1 MPa, then squeezed
// one-dimensionally to 6 % strain at twice the example's rate (4 /s: 16 breaks, in half the steps).
Case crush_case() {
  return io::load_case(TALUS_EXAMPLES "/crush_box.toml",
                       {"sample.n_particles=60", "test.axial_strain_max=0.06", "test.strain_rate=4"})
      .value;
}

// One crushed box, run at 1 and at 2 threads.
struct CrushRun {
  std::vector<BreakEvent> events;
  std::vector<std::int64_t> gone;
  double min_size = std::numeric_limits<double>::infinity();
  double area0 = 0.0;
  RunOutcome outcome;
  std::uint64_t hash = 0;
  dem::Particles final_state;
};

CrushRun crush(int threads) {
  omp_set_num_threads(threads);
  const Case c = crush_case();
  dem::World w = build_world(c);
  CrushRun out;
  for (double a : w.particles().area) out.area0 += a;
  struct Log : Observer {
    CrushRun* run;
    void on_step(const dem::World&, const StepInfo&) override {}
    void on_breaks(const dem::World& world, const std::vector<BreakEvent>& ev) override {
      run->events.insert(run->events.end(), ev.begin(), ev.end());
      for (const auto& e : ev) run->gone.push_back(e.parent_id);
      for (double s : world.particles().size) run->min_size = std::min(run->min_size, s);
    }
  } log;
  log.run = &out;
  out.outcome = run_case(c, w, log);
  out.hash = w.state_hash();
  out.final_state = w.particles();
  omp_set_num_threads(1);
  return out;
}

const CrushRun& run_once(int threads) {
  static const CrushRun one = crush(1);
  static const CrushRun two = crush(2);
  return threads == 1 ? one : two;
}

}  // namespace

TEST(Crusher, CrushedBoxKeepsItsBookkeeping) {
  const CrushRun& r = run_once(1);
  const Case c = crush_case();
  ASSERT_TRUE(r.outcome.completed);
  ASSERT_GT(r.events.size(), 10U) << "too few breaks: the test would prove little";
  EXPECT_EQ(r.outcome.n_break_events, static_cast<std::int64_t>(r.events.size()));
  const dem::Particles& p = r.final_state;
  double area = 0.0;
  for (double a : p.area) area += a;
  EXPECT_NEAR(area / r.area0, 1.0, 1e-12);
  EXPECT_GE(r.min_size, c.breakage.min_fragment_size);
  // Every broken parent is gone; every fragment comes from a logged event; counts add up.
  for (std::int64_t id : r.gone) EXPECT_FALSE(std::binary_search(p.id.begin(), p.id.end(), id)) << id;
  std::set<std::int64_t> children;
  for (const auto& e : r.events) {
    children.insert(e.child_a_id);
    children.insert(e.child_b_id);
    EXPECT_NEAR(e.area_a + e.area_b, e.area_parent, 1e-12 * e.area_parent);
  }
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    if (p.generation[i] > 0) {
      EXPECT_TRUE(children.count(p.id[i])) << p.id[i];
    }
  }
  EXPECT_EQ(p.size_n(), static_cast<std::size_t>(c.sample.n_particles) + r.events.size());
}

TEST(Crusher, BitIdenticalAtOneAndTwoThreadsWithBreakage) {
  const CrushRun& one = run_once(1);
  const CrushRun& two = run_once(2);
  EXPECT_GT(one.events.size(), 0U) << "nothing broke: the test would prove nothing";
  EXPECT_EQ(one.hash, two.hash);
  EXPECT_EQ(one.events.size(), two.events.size());
}
