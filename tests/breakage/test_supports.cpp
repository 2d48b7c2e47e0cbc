// The `paper-roller` support (docs/fem.md): the weakest contact pinned, the second weakest on a
// roller along the line joining them, the others loads. Statically determinate, so the FE solve's
// reactions must be the statics' hand solution; with two contacts it is `paper`'s pin and roller.
#include <gtest/gtest.h>

#include <cmath>

#include "breakage/analyse.hpp"

using namespace talus;
using namespace talus::breakage;

namespace {

// A convex particle (about 1.5 cm) with four contacts of known forces, not in balance (the supports
// take what is left), each over a short chord of an edge.
struct Body {
  Polygon poly{{-0.006, -0.005}, {0.005, -0.006}, {0.008, 0.002}, {0.001, 0.007}, {-0.007, 0.003}};
  std::vector<ContactLoad> contacts;
  Body() {
    auto contact = [&](int edge, double t, Vec2 force) {
      const Vec2 a = poly[edge], b = poly[(edge + 1) % poly.size()];
      const Vec2 p = a + t * (b - a);
      const Vec2 half = 0.04 * (b - a);
      contacts.push_back({p + 0.0001 * normalized(perp(b - a)), force, p - half, p + half});
    };
    contact(0, 0.5, {600.0, 14000.0});   // the strongest
    contact(1, 0.4, {-3000.0, 1500.0});  // the weakest: the pin
    contact(2, 0.6, {-6000.0, -7000.0});
    contact(4, 0.5, {4000.0, -2500.0});  // the second weakest: the roller
  }
};

BreakageParams paper_roller() {
  BreakageParams p;
  p.support = Support::kPaperRoller;
  return p;
}

fem::BodyModelOptions options(bool influence) {
  fem::BodyModelOptions o;
  o.elastic.thickness = 0.01;
  o.stress_influence = influence;
  return o;
}

}  // namespace

TEST(PaperRoller, ReactionsAreTheStaticsHandSolution) {
  const Body body;
  for (bool influence : {true, false}) {  // the pinned route and the direct solve
    const fem::BodyModel model(body.poly, options(influence));
    Scratch s;
    const BreakageDecision d = analyse(model, body.contacts, paper_roller(), s);
    ASSERT_TRUE(d.analysed);
    EXPECT_FALSE(d.support_fallback);
    const fem::LoadCase& lc = s.load_case;
    ASSERT_EQ(lc.constraints.size(), 3u);
    ASSERT_EQ(lc.loads.size(), 2u);
    // The pin is contact 1 (both directions), the roller contact 3; the loads are contacts 2 and 0 in
    // the order of their force, at their patches' means (where a spread load's resultant acts).
    const Vec2 m1 = lc.patches[lc.constraints[0].patch].mean, m2 = lc.patches[lc.constraints[2].patch].mean;
    EXPECT_EQ(lc.constraints[0].patch, lc.constraints[1].patch);
    EXPECT_LT(length(m1 - body.contacts[1].point), 0.001);
    EXPECT_LT(length(m2 - body.contacts[3].point), 0.001);
    EXPECT_EQ(lc.loads[0].force, body.contacts[2].force);
    EXPECT_EQ(lc.loads[1].force, body.contacts[0].force);
    // Statics: moments about the pin give the roller's reaction r2 across the pin-roller line (its
    // direction n = perp(e), e the unit vector from pin to roller, (m2 - m1) x n = |m2 - m1|), the net
    // force the pin's.
    const double len = length(m2 - m1);
    const Vec2 e = (m2 - m1) / len, n = perp(e);
    Vec2 total{};
    double moment = 0.0;
    for (const auto& ld : lc.loads) {
      total += ld.force;
      moment += cross(lc.patches[ld.patch].mean - m1, ld.force);
    }
    const double r2 = -moment / len;
    const Vec2 r1 = -1.0 * total - r2 * n;
    EXPECT_NEAR(lc.constraints[2].direction.x, n.x, 1e-15);
    EXPECT_NEAR(lc.constraints[2].direction.y, n.y, 1e-15);
    const double scale = length(total) + std::abs(r2);
    ASSERT_EQ(s.ws.reactions.size(), 3u);
    EXPECT_NEAR(s.ws.reactions[0], r1.x, 1e-9 * scale) << influence;
    EXPECT_NEAR(s.ws.reactions[1], r1.y, 1e-9 * scale) << influence;
    EXPECT_NEAR(s.ws.reactions[2], r2, 1e-9 * scale) << influence;
    EXPECT_NEAR(d.load_sum.x, 0.0, 1e-9 * scale);
    EXPECT_NEAR(d.load_sum.y, 0.0, 1e-9 * scale);
  }
}

TEST(PaperRoller, TwoContactsArePapersPinAndRoller) {
  const Body body;
  const std::vector<ContactLoad> two{body.contacts[0], body.contacts[2]};
  const fem::BodyModel model(body.poly, options(true));
  BreakageParams paper;
  Scratch a, b;
  const BreakageDecision dp = analyse(model, two, paper, a);
  const BreakageDecision dr = analyse(model, two, paper_roller(), b);
  ASSERT_TRUE(dp.analysed && dr.analysed);
  ASSERT_EQ(b.load_case.constraints.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(a.load_case.constraints[k].patch, b.load_case.constraints[k].patch);
    EXPECT_EQ(a.load_case.constraints[k].direction, b.load_case.constraints[k].direction);
  }
  EXPECT_EQ(a.ws.reactions, b.ws.reactions);
  EXPECT_EQ(dp.rat, dr.rat);
  EXPECT_EQ(dp.first.element, dr.first.element);
  // Fewer than two contacts: nothing to hold, not analysed.
  EXPECT_FALSE(analyse(model, std::span(two).first(1), paper_roller(), b).analysed);
}

TEST(PaperRoller, DiffersFromBothPinsAndBalancesTheSameLoads) {
  // Three or more contacts: the second pin's component along the pin line becomes a free direction, so
  // the stresses differ from `paper`'s, and every reaction still balances the loads.
  const Body body;
  const fem::BodyModel model(body.poly, options(true));
  BreakageParams paper;
  Scratch a, b;
  const BreakageDecision dp = analyse(model, body.contacts, paper, a);
  const BreakageDecision dr = analyse(model, body.contacts, paper_roller(), b);
  ASSERT_EQ(a.load_case.constraints.size(), 4u);
  ASSERT_EQ(b.load_case.constraints.size(), 3u);
  EXPECT_NE(a.ws.sxx, b.ws.sxx);
  EXPECT_NEAR(dr.load_sum.x, 0.0, 1e-9 * 20e3);
  EXPECT_NEAR(dr.load_sum.y, 0.0, 1e-9 * 20e3);
  EXPECT_NEAR(dp.load_sum.x, 0.0, 1e-9 * 20e3);
}

TEST(PaperRoller, PinAndRollerAtOnePlaceFallBackToEquilibrium) {
  // The two weakest contacts at the same place leave no line to roll along: a mechanism, so the
  // analysis is the equilibrium one and says so.
  Body body;
  body.contacts[3] = body.contacts[1];
  body.contacts[3].force = 1.01 * body.contacts[1].force;
  const fem::BodyModel model(body.poly, options(true));
  Scratch s, t;
  const BreakageDecision d = analyse(model, body.contacts, paper_roller(), s);
  ASSERT_TRUE(d.analysed);
  EXPECT_TRUE(d.support_fallback);
  BreakageParams eq;
  eq.support = Support::kEquilibrium;
  const BreakageDecision de = analyse(model, body.contacts, eq, t);
  EXPECT_EQ(d.rat, de.rat);
  EXPECT_EQ(d.first.element, de.first.element);
}
