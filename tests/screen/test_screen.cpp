// The breakage screen: the slack of an element is the largest safe stress change, and a screened body
// never breaks under the full analysis, over many random bodies, load histories and criteria.
#include <gtest/gtest.h>

#include "contact_loads.hpp"
#include "random_body.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>

#include "core/rng.hpp"
#include "fem/stress.hpp"
#include "geometry/polygon.hpp"
#include "screen/screen.hpp"

using namespace talus;
using namespace talus::breakage;
using talus::screen::Outcome;

namespace {

using talus_test::random_body;

// The element criterion of the rock at strength factor fac, as the analysis forms it.
ElementStrength strength(const HoekBrown& rock, double fac) {
  return element_strength(rock, fac, 1.0 / fac);
}

bool plastic(const HoekBrown& rock, double fac, double sigma1, double sigma3) {
  return safety(strength(rock, fac), sigma1, sigma3, SquareRoot{}).sf < 1.0;
}

// Principal stresses (compression positive) of a tensor given by them and its direction, plus a change.
fem::Principal perturbed(double s1, double s3, double theta, double dxx, double dyy, double dxy) {
  const double c = std::cos(theta), s = std::sin(theta);
  // Tension-positive components of the compression-positive principal state, then the change.
  const double sxx = -(s1 * c * c + s3 * s * s), syy = -(s1 * s * s + s3 * c * c), sxy = -(s1 - s3) * c * s;
  return fem::principal_compression_positive(sxx + dxx, syy + dyy, sxy + dxy);
}

using Contact = talus_test::BoundaryContact;
using talus_test::loads_of;

std::vector<Contact> random_contacts(const fem::BodyModel& m, Rng& rng, double force) {
  const int n = rng.uniform_int(2, 6);
  std::vector<Contact> cs;
  for (int k = 0; k < n; ++k) {
    const double s = m.boundary().perimeter() * (k + rng.uniform(0.1, 0.9)) / n;
    const double half = rng.uniform() < 0.3 ? 0.0 : rng.uniform(0.001, 0.06) * m.boundary().perimeter();
    const Vec2 a = m.boundary().point(s - 0.01 * m.boundary().perimeter()),
               b = m.boundary().point(s + 0.01 * m.boundary().perimeter());
    const Vec2 in = perp(normalized(b - a)), t = normalized(b - a);
    cs.push_back({s, half, rng.uniform(0.2, 1.0) * force * normalized(in + rng.uniform(-0.5, 0.5) * t)});
  }
  return cs;
}

// The next state of a load history: small drifts of every force and zone, now and then a jump.
void drift(const fem::BodyModel& m, Rng& rng, std::vector<Contact>& cs, double force) {
  for (Contact& c : cs) {
    c.force += 0.01 * force * Vec2{rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)};
    c.s += 1e-3 * m.boundary().perimeter() * rng.uniform(-1.0, 1.0);
    if (c.half > 0.0) c.half = std::max(1e-6, c.half * (1.0 + 0.02 * rng.uniform(-1.0, 1.0)));
  }
  if (rng.uniform() < 0.05) cs[rng.uniform_int(0, static_cast<int>(cs.size()) - 1)].force *= 1.8;
  if (rng.uniform() < 0.03) cs = random_contacts(m, rng, force);
}

bool same(const BreakageDecision& a, const BreakageDecision& b) {
  return a.analysed == b.analysed && a.breaks == b.breaks && a.n_plastic == b.n_plastic && a.rat == b.rat &&
         a.ind == b.ind && a.first.sf == b.first.sf && a.first.element == b.first.element &&
         a.line.has_value() == b.line.has_value() && (!a.line || a.line->b == b.line->b) &&
         a.support_fallback == b.support_fallback;
}

// Four light contacts a quarter of the perimeter apart, 10, 20, 30 and 40 N inwards (the first two
// pinned by `paper`), each over 2 % of the perimeter.
std::vector<Contact> four_light_contacts(const fem::BodyModel& model) {
  const double p = model.boundary().perimeter();
  std::vector<Contact> cs;
  for (int k = 0; k < 4; ++k) {
    const double s = p * (k + 0.5) / 4.0;
    const Vec2 in = perp(model.boundary().tangent(s));
    cs.push_back({s, 0.02 * p, (10.0 + 10.0 * k) * in});
  }
  return cs;
}

}  // namespace

TEST(Screen, SlackIsTheLargestSafeChange) {
  const HoekBrown rock;
  Rng rng(17);
  int tight = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double scale = std::pow(10.0, rng.uniform(5.0, 8.7));
    double s1 = scale * rng.uniform(-0.3, 1.0), s3 = scale * rng.uniform(-0.3, 1.0);
    if (s1 < s3) std::swap(s1, s3);
    const double fac = trial % 3 == 0 ? 0.2 : 1.0;
    const double slack = screen::element_slack(strength(rock, fac), s1, s3);
    EXPECT_EQ(slack < 0.0, plastic(rock, fac, s1, s3)) << s1 << " " << s3;
    if (!(slack > 0.0)) continue;
    // The worst corner just inside the slack, and random changes of that norm, are not plastic.
    const double b = slack * (1.0 - 1e-9);
    EXPECT_FALSE(plastic(rock, fac, s1 + b, s3 - b)) << s1 << " " << s3 << " " << b;
    for (int k = 0; k < 8; ++k) {
      const double theta = rng.uniform(0.0, std::numbers::pi);
      double dxx = rng.uniform(-1.0, 1.0), dyy = rng.uniform(-1.0, 1.0), dxy = rng.uniform(-1.0, 1.0);
      const double norm = std::abs(0.5 * (dxx + dyy)) + std::hypot(0.5 * (dxx - dyy), dxy);
      dxx *= b / norm, dyy *= b / norm, dxy *= b / norm;
      const fem::Principal p = perturbed(s1, s3, theta, dxx, dyy, dxy);
      EXPECT_FALSE(plastic(rock, fac, p.sigma1, p.sigma3)) << s1 << " " << s3 << " " << b;
    }
    // And it is tight: just beyond it the corner fails (unless sigma1 + B <= 0 keeps shear away).
    const double over = slack * (1.0 + 1e-6) + 1.0;
    if (plastic(rock, fac, s1 + over, s3 - over)) ++tight;
  }
  EXPECT_GT(tight, 5000);
}

// Screened against full analyses of one body under a random load history of 300 steps, with the
// criterion, support and counting that `body` selects: whenever the screen skips, the full analysis
// agrees that the body does not break; otherwise the decision is the full analysis's.
struct ScreenTally {
  long checks = 0, screened = 0, breaks = 0;
  // screened by each level: the contact level, statics against the budget slack, statics per element,
  // solved forces against the budget slack, solved forces per element
  long level[screen::kLevels] = {};
};
// `support`, when given, replaces the support that `body` selects.
void screen_history(const fem::BodyModel& model, const screen::Bounds& bounds, int body, Rng& rng,
                    ScreenTally& t, std::optional<Support> support) {
  BreakageParams params;
  params.support = support ? *support : body % 3 == 2 ? Support::kEquilibrium : Support::kPaper;
  params.criterion = body % 5 == 3 ? Criterion::kInd : body % 5 == 4 ? Criterion::kBoth : Criterion::kRat;
  params.count_by_area = body % 2 == 1;
  params.rat_f = body % 6 == 0 ? 0.1 : 0.4;
  // Forces around the level at which such a body starts to break (a few kN per contact).
  const double force = rng.uniform(100.0, 6000.0);
  std::vector<Contact> cs = random_contacts(model, rng, force);
  screen::Reference ref;
  screen::Scratch a;
  breakage::Scratch b;
  for (int step = 0; step < 300; ++step) {
    drift(model, rng, cs, force);
    const std::vector<ContactLoad> loads = loads_of(model, cs);
    const Outcome screened_d = screen::analyse(model, bounds, loads, params, a, ref);
    const BreakageDecision full = analyse(model, loads, params, b);
    ++t.checks;
    t.breaks += full.breaks;
    if (screened_d.screened()) {
      ++t.screened;
      ASSERT_TRUE(screened_d.level >= 1 && screened_d.level <= screen::kLevels);
      ++t.level[screened_d.level - 1];
      ASSERT_FALSE(full.breaks) << body << " " << step;
      ASSERT_TRUE(full.analysed);
      ASSERT_TRUE(screened_d.decision.analysed && !screened_d.decision.breaks);
    } else {
      ASSERT_EQ(screened_d.level, 0);
      ASSERT_TRUE(same(screened_d.decision, full)) << body << " " << step;
    }
  }
}

// screen_history over n random bodies, with the model options that `options(body, rng)` gives.
template <class Options>
ScreenTally screen_histories(std::uint64_t seed, int n, Options options,
                             std::optional<Support> support = std::nullopt) {
  Rng rng(seed);
  ScreenTally tally;
  for (int body = 0; body < n; ++body) {
    fem::BodyModelOptions o;
    o.mesh.target_elements = 150 + 25 * (body % 3);
    o.elastic.thickness = 0.01;
    options(body, rng, o);
    screen::Bounds bounds;
    const fem::BodyModel model(random_body(rng), o, screen::Bounds::into(bounds));
    screen_history(model, bounds, body, rng, tally, support);
    if (::testing::Test::HasFatalFailure()) break;
  }
  return tally;
}

TEST(Screen, ScreenedBodiesNeverBreakAndTheRestAreAnalysedExactly) {
  // Random bodies under random load histories, with every criterion: whenever the screen skips, the full
  // analysis agrees that the body does not break; otherwise the decision is the full analysis's.
  const ScreenTally tally = screen_histories(23, 24, [](int body, Rng&, fem::BodyModelOptions& o) {
    if (body % 4 == 1) o.mesh.zones.push_back({rectangle(0.003, 0.02), 0.25});
  });
  if (HasFatalFailure()) return;
  EXPECT_GT(tally.breaks, 100) << "too few breaks: the test would prove little";
  EXPECT_GT(tally.screened, tally.checks / 4) << "the screen hardly ever works";
  // Every level of the proof is exercised.
  for (int l = 0; l < screen::kLevels; ++l) EXPECT_GT(tally.level[l], 0) << "level " << l + 1;
  std::printf(
      "screened %ld of %ld checks: contacts %ld; statics %ld by the budget slack, %ld per element; solved"
      " forces %ld by the budget slack, %ld per element\n",
      tally.screened, tally.checks, tally.level[0], tally.level[1], tally.level[2], tally.level[3],
      tally.level[4]);
  RecordProperty("screened_fraction",
                 std::to_string(static_cast<double>(tally.screened) / static_cast<double>(tally.checks)));
}

// ES-FEM: the same with the edge-smoothed stiffness and the edge-mean stress recovery (the screen's
// bounds are built from the recovered stresses, so they bound that recovery's stress change).
TEST(Screen, HoldsForTheEdgeSmoothedRecovery) {
  // Random bodies under random load histories, with every criterion: whenever the screen skips, the full
  // analysis agrees that the body does not break; otherwise the decision is the full analysis's.
  const ScreenTally tally = screen_histories(29, 12, [](int body, Rng& rng, fem::BodyModelOptions& o) {
    o.edge_smoothing = true;
    o.stress_recovery =
        body % 2 == 0 ? fem::StressRecovery::kEdgeMean : fem::StressRecovery::kEdgeAreaWeighted;
    // The zone at a random offset (a zone over a body vertex is Mesh.ZoneOverABodyVertexMeshesCleanly's).
    if (body % 4 == 1)
      o.mesh.zones.push_back({rectangle(0.003, 0.02, {rng.uniform(-0.002, 0.002), 0.0}), 0.25});
  });
  if (HasFatalFailure()) return;
  EXPECT_GT(tally.breaks, 50) << "too few breaks: the test would prove little";
  EXPECT_GT(tally.screened, tally.checks / 8) << "the screen hardly ever works";
  std::printf("screened %ld of %ld checks\n", tally.screened, tally.checks);
}

// paper-roller: a pin and a roller hold the body, as paper's two-contact rule does, so the screen proves
// skips only from the solved forces (levels 4 and 5, whose bounds hold whatever the supports); the
// contact and statics levels are for two pins alone.
TEST(Screen, HoldsForThePaperRollerSupport) {
  const ScreenTally tally = screen_histories(
      37, 12,
      [](int body, Rng&, fem::BodyModelOptions& o) {
        if (body % 4 == 1) o.mesh.zones.push_back({rectangle(0.003, 0.02), 0.25});
      },
      Support::kPaperRoller);
  if (HasFatalFailure()) return;
  EXPECT_GT(tally.breaks, 50) << "too few breaks: the test would prove little";
  EXPECT_GT(tally.screened, tally.checks / 8) << "the screen hardly ever works";
  EXPECT_EQ(tally.level[0] + tally.level[1] + tally.level[2], 0);
  std::printf(
      "paper-roller: screened %ld of %ld checks (solved forces: %ld by the budget slack, %ld per element)\n",
      tally.screened, tally.checks, tally.level[3], tally.level[4]);
}

TEST(Screen, OnlyForTheSquareRootCriterion) {
  Rng rng(29);
  screen::Bounds bounds;
  const fem::BodyModel model(random_body(rng), {}, screen::Bounds::into(bounds));
  BreakageParams params;
  EXPECT_TRUE(screen::applies(bounds, params));
  params.rock.a = 0.55;  // the slack's closed form is for a = 0.5
  EXPECT_FALSE(screen::applies(bounds, params));
  std::vector<Contact> cs = random_contacts(model, rng, 100.0);
  screen::Reference ref;
  screen::Scratch s;
  for (int step = 0; step < 5; ++step) {
    drift(model, rng, cs, 100.0);
    EXPECT_FALSE(screen::analyse(model, bounds, loads_of(model, cs), params, s, ref).screened());
  }
  EXPECT_FALSE(ref.valid);
}

TEST(Screen, ReferenceIsPerBodyAndSurvivesAnyLoadChange) {
  // A reference stays a valid certificate however far the loads move from it: after a jump to loads
  // that break the body, the screen gives up and the full analysis decides.
  Rng rng(31);
  screen::Bounds bounds;
  const fem::BodyModel model(random_body(rng), {}, screen::Bounds::into(bounds));
  const BreakageParams params;
  std::vector<Contact> cs = random_contacts(model, rng, 100.0);
  screen::Reference ref;
  screen::Scratch s;
  breakage::Scratch t;
  (void)screen::analyse(model, bounds, loads_of(model, cs), params, s, ref);
  ASSERT_TRUE(ref.valid);
  EXPECT_TRUE(screen::analyse(model, bounds, loads_of(model, cs), params, s, ref).screened());
  for (Contact& c : cs) c.force *= 200.0;
  const Outcome d = screen::analyse(model, bounds, loads_of(model, cs), params, s, ref);
  EXPECT_FALSE(d.screened());
  EXPECT_TRUE(same(d.decision, analyse(model, loads_of(model, cs), params, t)));
}

TEST(Screen, AReferenceThatBrokeIsHopelessUntilTheLoadsFall) {
  // After a full analysis that breaks the body, enough elements are plastic that no load change can be
  // covered: the screen is not tried, and the decisions are the full analysis's, also after the loads
  // fall back (the screen works again from the next reference).
  Rng rng(57);
  screen::Bounds bounds;
  const fem::BodyModel model(random_body(rng), {}, screen::Bounds::into(bounds));
  const BreakageParams params;
  std::vector<Contact> cs = random_contacts(model, rng, 100.0);
  screen::Reference ref;
  screen::Scratch s;
  breakage::Scratch t;
  // The smallest scaling of the loads (in steps of 3) under which the full analysis breaks the body.
  std::vector<Contact> heavy = cs;
  for (int k = 0; k < 20 && !analyse(model, loads_of(model, heavy), params, t).breaks; ++k)
    for (Contact& c : heavy) c.force *= 3.0;
  const Outcome broke = screen::analyse(model, bounds, loads_of(model, heavy), params, s, ref);
  ASSERT_TRUE(broke.decision.breaks) << "the test needs loads that break the body";
  EXPECT_TRUE(ref.hopeless);
  const Outcome again = screen::analyse(model, bounds, loads_of(model, heavy), params, s, ref);
  EXPECT_FALSE(again.screened());
  EXPECT_TRUE(same(again.decision, analyse(model, loads_of(model, heavy), params, t)));
  const Outcome light = screen::analyse(model, bounds, loads_of(model, cs), params, s, ref);
  EXPECT_FALSE(light.screened());
  EXPECT_TRUE(same(light.decision, analyse(model, loads_of(model, cs), params, t)));
  EXPECT_FALSE(ref.hopeless);
  EXPECT_TRUE(screen::analyse(model, bounds, loads_of(model, cs), params, s, ref).screened());
}

TEST(Screen, AReferenceWhosePinsChangedIsRenewed) {
  // Four light contacts, the two weakest pinned. When another contact becomes one of the two weakest, the
  // contact and statics levels no longer apply from the reference: the screen goes on from solved forces
  // until the reference has served screen::kRenewOtherPins checks (one before the change, the rest after),
  // then the body is analysed in full (the decision analyse() gives) and the next check settles at level 1
  // (the contact level) from the new reference.
  Rng rng(5);
  screen::Bounds bounds;
  const fem::BodyModel model(random_body(rng), {}, screen::Bounds::into(bounds));
  const BreakageParams params;
  std::vector<Contact> cs = four_light_contacts(model);
  screen::Reference ref;
  screen::Scratch s;
  breakage::Scratch t;
  ASSERT_FALSE(screen::analyse(model, bounds, loads_of(model, cs), params, s, ref).screened());
  ASSERT_TRUE(ref.valid && ref.pins.valid);
  EXPECT_EQ(screen::analyse(model, bounds, loads_of(model, cs), params, s, ref).level, 1);
  // Contact 1 becomes the strongest (the body still far from breaking): the pins are contacts 0 and 2.
  cs[1].force *= 5.0;
  for (int k = 0; k < screen::kRenewOtherPins - 1; ++k) {
    const Outcome d = screen::analyse(model, bounds, loads_of(model, cs), params, s, ref);
    EXPECT_TRUE(d.screened()) << k;
    EXPECT_GE(d.level, 4) << k;
  }
  ASSERT_EQ(ref.age, screen::kRenewOtherPins);
  const Outcome renewed = screen::analyse(model, bounds, loads_of(model, cs), params, s, ref);
  EXPECT_FALSE(renewed.screened());
  EXPECT_TRUE(same(renewed.decision, analyse(model, loads_of(model, cs), params, t)));
  EXPECT_EQ(ref.age, 0);
  EXPECT_EQ(screen::analyse(model, bounds, loads_of(model, cs), params, s, ref).level, 1);
}

TEST(Screen, BudgetSlackLeavesTooFewElementsBelowIt) {
  // The first level of the screen compares the largest stress change with the reference's budget
  // slack: the elements of smaller slack must be too few (or weigh too little) for a break, and it is
  // the tightest such value by count. Checked against a full sort of the slacks, for each criterion.
  Rng rng(61);
  screen::Bounds bounds;
  const fem::BodyModel model(random_body(rng), {}, screen::Bounds::into(bounds));
  const int ne = model.n_elements();
  const std::vector<ContactLoad> loads = loads_of(model, random_contacts(model, rng, 2000.0));
  for (int variant = 0; variant < 3; ++variant) {
    BreakageParams params;
    params.criterion = variant == 2 ? Criterion::kInd : Criterion::kRat;
    params.count_by_area = variant == 1;
    screen::Reference ref;
    screen::Scratch s;
    (void)screen::analyse(model, bounds, loads, params, s, ref);
    ASSERT_TRUE(ref.valid);
    std::vector<float> sorted = ref.slack;
    std::sort(sorted.begin(), sorted.end());
    if (variant == 0) {
      int n = 1;
      while (!(static_cast<double>(n) / ne >= params.rat_f)) ++n;
      EXPECT_EQ(ref.budget_slack, sorted[n - 1]);
      EXPECT_GT(ref.budget_slack, sorted.front());
    } else if (variant == 1) {
      double below = 0.0;
      for (int e = 0; e < ne; ++e) below += ref.slack[e] < ref.budget_slack ? model.areas()[e] : 0.0;
      EXPECT_LT(below, params.rat_f * model.area());
      EXPECT_GT(ref.budget_slack, sorted.front());
    } else {
      EXPECT_EQ(ref.budget_slack, sorted.front());
    }
  }
}

TEST(Screen, AContactLevelThatMissedWaitsForTheStaticsLevelOrARenewal) {
  // The contact level's bound is a little looser than the statics level's (it bounds per contact slot
  // what the statics level sums per node). When it was tried and did not settle a check that the statics
  // level against the budget slack did not settle either, the reference is marked (contacts_missed) and
  // the next check starts at the statics level, even for loads the contact level would settle; a check
  // the statics level settles clears the mark, and so does a full analysis that renews the reference.
  Rng rng(5);
  screen::Bounds bounds;
  const fem::BodyModel model(random_body(rng), {}, screen::Bounds::into(bounds));
  const BreakageParams params;
  const double p = model.boundary().perimeter();
  std::vector<Contact> cs = four_light_contacts(model);
  screen::Reference ref;
  screen::Scratch s;
  ASSERT_FALSE(screen::analyse(model, bounds, loads_of(model, cs), params, s, ref).screened());
  ASSERT_TRUE(ref.valid && ref.contacts.valid && !ref.contacts_missed);
  // The strongest contact pushed harder, in steps of 2x, until a check is settled by a level past the
  // statics budget (3 to 5) after the contact level was tried: a miss.
  screen::Reference missed;
  bool found = false;
  for (int k = 1; k <= 16 && !found; ++k) {
    std::vector<Contact> heavier = cs;
    heavier[3].force *= std::pow(2.0, k);
    missed = ref;
    const Outcome d = screen::analyse(model, bounds, loads_of(model, heavier), params, s, missed);
    found = d.screened() && d.level >= 3 && missed.contacts_missed;
    if (!d.screened()) break;  // past what the screen covers: no miss to be had
  }
  ASSERT_TRUE(found) << "the test needs a load that the contact level misses and a later level settles";
  // The reference's own loads: level 1 from an unmarked copy; from the marked one the statics level,
  // which clears the mark, then level 1 again.
  screen::Reference unmarked = ref;
  EXPECT_EQ(screen::analyse(model, bounds, loads_of(model, cs), params, s, unmarked).level, 1);
  screen::Reference marked = missed;
  EXPECT_EQ(screen::analyse(model, bounds, loads_of(model, cs), params, s, marked).level, 2);
  EXPECT_FALSE(marked.contacts_missed);
  EXPECT_EQ(screen::analyse(model, bounds, loads_of(model, cs), params, s, marked).level, 1);
  // A full analysis renews the reference: here a fifth contact, the weakest, so that the pins change and
  // neither the contact nor the statics level applies; the solved forces screen it until the reference
  // is due for renewal.
  std::vector<Contact> more = cs;
  more.push_back({p * 0.6, 0.02 * p, 5.0 * perp(model.boundary().tangent(p * 0.6))});
  ASSERT_TRUE(missed.contacts_missed);
  for (int k = 0; k <= screen::kRenewOtherPins; ++k) {
    const Outcome d = screen::analyse(model, bounds, loads_of(model, more), params, s, missed);
    ASSERT_NE(d.level, 2) << "the statics level would clear the mark itself";
    if (!d.screened()) break;
    EXPECT_TRUE(missed.contacts_missed) << k;
  }
  EXPECT_FALSE(missed.contacts_missed);
  EXPECT_EQ(screen::analyse(model, bounds, loads_of(model, more), params, s, missed).level, 1);
}
