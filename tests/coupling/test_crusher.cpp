// Breakage inside the DEM: one particle crushed between two walls, and the bookkeeping of a crushed box.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <numbers>
#include <set>

#include "analysis/measure.hpp"
#include "coupling/crusher.hpp"
#include "protocols/box.hpp"
#include "protocols/run.hpp"

using namespace talus;
using namespace talus::coupling;
using namespace talus::protocols;

namespace {

BreakageConfig reference_breakage() {
  BreakageConfig b;
  b.enabled = true;
  b.model.elastic.thickness = 0.01;
  b.model.mesh.target_elements = 200;
  return b;
}

// Elastic energy in the contact springs: 1/2 Fn^2 / kn + 1/2 Ft^2 / ks (depth law, linear springs).
double contact_energy(const dem::World& w) {
  const auto& cp = w.params().contact;
  double e = 0.0;
  auto add = [&](double fn, Vec2 ft) { e += 0.5 * fn * fn / cp.kn + 0.5 * length_squared(ft) / cp.ks; };
  for (const auto& c : w.contacts()) add(c.fn, c.ft);
  for (const auto& c : w.wall_contacts()) add(c.fn, c.ft);
  return e;
}

}  // namespace

TEST(Crusher, ParticleSqueezedBetweenWallsSplitsAlongTheLoadingAxis) {
  omp_set_num_threads(1);
  // A hexagon standing on a vertex, 3 mm across, between a floor and a descending platen: two point-like
  // loads on the vertical axis, as in a Brazilian test, so it must split in tension near that axis.
  dem::Particles p;
  dem::NewParticle np;
  np.shape_world = regular_polygon(6, 0.0015, {0.0, 0.0}, 0.5 * std::numbers::pi);
  np.id = 0;
  dem::append_particle(p, np, 2500.0, 0.01);
  std::vector<dem::Wall> walls = make_box_walls(-0.01, 0.01, -0.0015, 0.0015);
  walls[kTop].velocity = 0.01;  // m/s down
  dem::DemParams params;
  params.local_damping = 0.7;
  dem::World w(params, std::move(p), std::move(walls));
  Crusher crusher(reference_breakage());
  std::vector<BreakEvent> events;
  double energy_before = 0.0;
  for (int s = 0; s < 400000 && events.empty(); ++s) {
    w.step();
    energy_before = contact_energy(w) + w.stats().kinetic_energy;
    events = crusher.check(w, 0.0);
  }
  ASSERT_EQ(events.size(), 1U) << "the particle never broke";
  const BreakEvent& e = events[0];
  // The line runs close to the loading axis (vertical through the centre).
  const double tilt = std::acos(std::min(1.0, std::abs(e.line_direction.y)));
  EXPECT_LT(tilt, 15.0 * std::numbers::pi / 180.0) << tilt;
  EXPECT_LT(std::abs(e.line_point.x - e.line_direction.x / e.line_direction.y * e.line_point.y), 0.3e-3);
  EXPECT_NEAR(e.area_a + e.area_b, e.area_parent, 1e-12 * e.area_parent);
  ASSERT_EQ(w.particles().size_n(), 2U);
  // The cut itself creates no overlap: the halves share the cut edge exactly.
  Overlap ov;
  EXPECT_FALSE(convex_overlap(w.particles().world(0), w.particles().world(1), ov) &&
               ov.area > 1e-12 * e.area_parent);
  // Stop the platen; from here on only the stored elastic energy can feed the fragments' motion. The
  // halves may then touch like any two particles, with a small overlap.
  w.walls()[kTop].velocity = 0.0;
  double ke_max = 0.0;
  double ratio_max = 0.0;
  for (int s = 0; s < 20000; ++s) {
    w.step();
    ke_max = std::max(ke_max, w.stats().kinetic_energy);
    for (const auto& c : w.contacts()) {
      ratio_max = std::max(ratio_max, c.geom.depth / std::min(w.particles().size[0], w.particles().size[1]));
    }
  }
  EXPECT_LE(ke_max, energy_before);
  EXPECT_LT(ratio_max, 0.01);
}

namespace {

// Three hexagons side by side between a floor and a platen descending at 0.04 m/s (faster than the test
// above, to keep the lockstep tests short).
dem::World three_hexagons() {
  dem::Particles p;
  for (int k = 0; k < 3; ++k) {
    dem::NewParticle np;
    const double r = 0.0015 * (1.0 - 0.04 * k);
    np.shape_world = regular_polygon(6, r, {0.0035 * (k - 1), r - 0.0015}, 0.5 * std::numbers::pi + 0.05 * k);
    np.id = k;
    dem::append_particle(p, np, 2500.0, 0.01);
  }
  std::vector<dem::Wall> walls = make_box_walls(-0.006, 0.006, -0.0015, 0.0015);
  walls[kTop].velocity = 0.04;  // m/s down
  dem::DemParams params;
  params.local_damping = 0.7;
  return dem::World(params, std::move(p), std::move(walls));
}

// Steps two copies of a world in lockstep, each checked by its own crusher, until `done(step, events)`
// or max_steps; every check must give the same events and the worlds the same state. Returns the
// number of events.
template <class Done>
std::size_t run_lockstep(dem::World& a, dem::World& b, Crusher& ca, Crusher& cb, int max_steps, Done done) {
  std::size_t events = 0;
  for (int s = 0; s < max_steps && !done(s, events); ++s) {
    a.step();
    b.step();
    const std::vector<BreakEvent> ea = ca.check(a, 0.0), eb = cb.check(b, 0.0);
    EXPECT_EQ(ea.size(), eb.size()) << "step " << s;
    if (ea.size() != eb.size()) return events;
    for (std::size_t k = 0; k < ea.size(); ++k) {
      EXPECT_EQ(ea[k].parent_id, eb[k].parent_id);
      EXPECT_EQ(ea[k].rat, eb[k].rat);
      EXPECT_EQ(ea[k].line_point.x, eb[k].line_point.x);
      EXPECT_EQ(ea[k].line_direction.y, eb[k].line_direction.y);
    }
    events += ea.size();
    if ((s % 500 == 0 || !ea.empty()) && a.state_hash() != b.state_hash()) {
      ADD_FAILURE() << "the worlds part at step " << s;
      return events;
    }
  }
  return events;
}

}  // namespace

TEST(Crusher, ScreeningChangesNoDecision) {
  // Three hexagons squeezed, run twice in lockstep: with the breakage screen and without it. The worlds
  // must stay bit-identical through every split, while the screen skips most analyses.
  dem::World a = three_hexagons(), b = three_hexagons();
  Crusher screened(reference_breakage()), exact(reference_breakage());
  exact.set_screening(false);
  const std::size_t events =
      run_lockstep(a, b, screened, exact, 100000, [](int, std::size_t n) { return n >= 3; });
  EXPECT_GE(events, 2U) << "too few breaks: the test would prove little";
  EXPECT_EQ(a.state_hash(), b.state_hash());
  EXPECT_EQ(screened.n_analysed(), exact.n_analysed());
  EXPECT_EQ(exact.n_screened(), 0);
  EXPECT_GT(screened.n_screened(), screened.n_analysed() / 2);
}

TEST(Crusher, ScreeningChangesNoDecisionWithThePaperRollerSupport) {
  // The same lockstep with a pin and a roller: the screen settles checks from the solved forces only
  // (levels 4 and 5), and the worlds stay bit-identical.
  dem::World a = three_hexagons(), b = three_hexagons();
  BreakageConfig config = reference_breakage();
  config.params.support = breakage::Support::kPaperRoller;
  Crusher screened(config), exact(config);
  exact.set_screening(false);
  const std::size_t events =
      run_lockstep(a, b, screened, exact, 100000, [](int, std::size_t n) { return n >= 3; });
  EXPECT_GE(events, 2U) << "too few breaks: the test would prove little";
  EXPECT_EQ(a.state_hash(), b.state_hash());
  EXPECT_EQ(screened.n_analysed(), exact.n_analysed());
  EXPECT_GT(screened.n_screened(), 0);
  for (int level = 1; level <= 3; ++level) EXPECT_EQ(screened.n_screened_at_level(level), 0) << level;
}

TEST(Crusher, UnsplittableParticlesAreNotAnalysedAgain) {
  // The same squeeze with a comminution limit so coarse that most splits are vetoed, in lockstep with
  // and without the skip of vetoed particles that no cut can split: the worlds and the events must stay
  // bit-identical while the skipping crusher analyses fewer particles.
  omp_set_num_threads(1);
  dem::World a = three_hexagons(), b = three_hexagons();
  BreakageConfig coarse = reference_breakage();
  coarse.min_fragment_size = 0.0011;  // m: the fragments of a first split are certified unsplittable
  Crusher skipping(coarse), exact(coarse);
  exact.set_unsplittable_skip(false);
  const std::size_t events = run_lockstep(a, b, skipping, exact, 60000, [&](int s, std::size_t) {
    return skipping.n_unsplittable() >= 2 && s >= 30000;
  });
  EXPECT_EQ(a.state_hash(), b.state_hash());
  EXPECT_EQ(skipping.n_vetoed(), exact.n_vetoed());
  EXPECT_GE(events, 2U) << "too few splits: the test would prove little";
  EXPECT_GE(skipping.n_unsplittable(), 1) << "no unsplittable particle: the test would prove little";
  EXPECT_LT(skipping.n_analysed(), exact.n_analysed());
}

namespace {

// Squeezes the three hexagons under `config` until the first split, then follows its two fragments for
// `follow` more steps, checking every step: for each fragment the first step (after its birth) at which
// it was one of the check's candidates, and whether it had enough contacts to be one while it was held
// back (so that the hold, not a lack of contacts, kept it out). `wait`: the steps of the hold the test
// expects, kSettleOneContactPeriod for the fragment's contact period at the current time step (which
// falls when a later split makes a lighter particle).
struct FirstAnalysis {
  std::int64_t birth = -1;
  std::int64_t first[2] = {-1, -1};  // step of the first analysis of each fragment (-1: none)
  bool held_with_contacts[2] = {false, false};
  std::int64_t wait[2] = {0, 0};  // the hold expected at that step
};

FirstAnalysis follow_first_fragments(const BreakageConfig& config, std::int64_t wait, int follow) {
  omp_set_num_threads(1);
  dem::World w = three_hexagons();
  Crusher crusher(config);
  FirstAnalysis out;
  std::int64_t child[2] = {-1, -1};
  for (int s = 0; s < 100000 && out.birth < 0; ++s) {
    w.step();
    const std::vector<BreakEvent> events = crusher.check(w, 0.0);
    if (events.empty()) continue;
    out.birth = w.step_count();
    child[0] = events[0].child_a_id;
    child[1] = events[0].child_b_id;
  }
  if (out.birth < 0) return out;
  auto index_of = [&](std::int64_t id) {
    const auto& ids = w.particles().id;
    return static_cast<std::uint32_t>(std::lower_bound(ids.begin(), ids.end(), id) - ids.begin());
  };
  for (int s = 0; s < follow; ++s) {
    w.step();
    // The fragments' contacts as the check sees them (before it splits anything), and their holds.
    int contacts[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      const auto& ids = w.particles().id;
      if (!std::binary_search(ids.begin(), ids.end(), child[k])) continue;
      const std::uint32_t i = index_of(child[k]);
      const dem::ParticleContacts v = w.contacts_of(i);
      contacts[k] = static_cast<int>(v.contacts.size() + (v.wall_end - v.wall_begin));
      if (out.first[k] < 0)
        out.wait[k] =
            wait >= 0 ? wait : contact_period_steps(w.particles().mass[i], w.params().contact.kn, w.dt());
    }
    crusher.check(w, 0.0);
    const std::vector<std::int64_t> cand = crusher.candidate_ids();
    for (int k = 0; k < 2; ++k) {
      if (out.first[k] >= 0) continue;
      if (std::find(cand.begin(), cand.end(), child[k]) != cand.end()) {
        out.first[k] = w.step_count();
      } else if (contacts[k] >= config.min_contacts && w.step_count() - out.birth < out.wait[k]) {
        out.held_with_contacts[k] = true;
      } else {
        EXPECT_LT(contacts[k], config.min_contacts)
            << "fragment " << k << " left out at step " << w.step_count();
      }
    }
  }
  return out;
}

}  // namespace

TEST(Crusher, FragmentsAreFirstAnalysedAfterTheirSettlingSteps) {
  // An explicit hold of 9 steps: neither fragment is a candidate before the 9th step after its birth
  // although it has contacts enough, and each is one at the first step from then on with contacts enough.
  BreakageConfig b = reference_breakage();
  b.fragment_settle_steps = 9;
  const FirstAnalysis f = follow_first_fragments(b, 9, 40);
  ASSERT_GE(f.birth, 0) << "nothing broke";
  for (int k = 0; k < 2; ++k) {
    EXPECT_TRUE(f.held_with_contacts[k]) << "fragment " << k << ": the test would prove little";
    EXPECT_EQ(f.first[k], f.birth + 9) << "fragment " << k;
  }
}

TEST(Crusher, FragmentsAreAnalysedAtTheNextStepWithNoSettling) {
  BreakageConfig b = reference_breakage();
  b.fragment_settle_steps = 0;
  const FirstAnalysis f = follow_first_fragments(b, 0, 5);
  ASSERT_GE(f.birth, 0) << "nothing broke";
  EXPECT_EQ(f.first[0], f.birth + 1);
  EXPECT_EQ(f.first[1], f.birth + 1);
}

TEST(Crusher, TheDefaultSettlingIsOneContactPeriodOfTheFragment) {
  // pi sqrt(m / kn) in steps, by hand for one mass: with m = kn (dt / (2 c))^2, the lightest mass of a
  // mass-scaled world, it is pi / (2 c) steps whatever kn and dt: 15.7..., so 16 at c = 0.1.
  EXPECT_EQ(contact_period_steps(2e7 * 1e-10, 2e7, 1e-5 * 2.0 * 0.1), 16);
  EXPECT_EQ(contact_period_steps(4.0, 1.0, std::numbers::pi), 2);  // pi sqrt(4) / pi
  // The three hexagons (no mass scaling): each fragment waits its own period at the current time step,
  // pi / (2 c) = 16 steps for the lightest particle, more for a heavier one.
  const BreakageConfig b = reference_breakage();
  ASSERT_EQ(b.fragment_settle_steps, kSettleOneContactPeriod);
  const FirstAnalysis f = follow_first_fragments(b, kSettleOneContactPeriod, 100);
  ASSERT_GE(f.birth, 0) << "nothing broke";
  for (int k = 0; k < 2; ++k) {
    EXPECT_GT(f.wait[k], 1) << "fragment " << k;
    EXPECT_TRUE(f.held_with_contacts[k]) << "fragment " << k;
    EXPECT_EQ(f.first[k], f.birth + f.wait[k]) << "fragment " << k;
  }
}
