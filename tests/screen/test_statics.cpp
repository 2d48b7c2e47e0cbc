// The breakage screen's statics level against the pinned solve it stands in for: over random bodies and
// slowly drifting loads, its per-node bound of the force change always covers the solved forces' change
// (an independent route: the saddle-point solve of fem::BodyModel), and it stays close to it.
#include <gtest/gtest.h>

#include "contact_loads.hpp"
#include "nodal_change.hpp"
#include "random_body.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "breakage/analyse.hpp"
#include "core/rng.hpp"
#include "screen/statics.hpp"

using namespace talus;
using namespace talus::breakage;
using namespace talus::screen;

namespace {

using Contact = talus_test::BoundaryContact;
using talus_test::loads_of;
using talus_test::solved_change;

}  // namespace

TEST(ScreenStatics, BoundCoversTheSolvedForcesAndStaysClose) {
  Rng rng(41);
  BreakageParams params;  // paper supports: the two weakest contacts pinned
  int applied = 0, early = 0, tight = 0;
  for (int body = 0; body < 12; ++body) {
    Bounds bounds;
    const fem::BodyModel model(talus_test::random_body(rng), {}, Bounds::into(bounds));
    ASSERT_GT(equilibrated_flexibility_bound(model), 0.0);
    const int n = rng.uniform_int(3, 6);
    std::vector<Contact> cs;
    for (int k = 0; k < n; ++k)
      cs.push_back({model.boundary().perimeter() * (k + rng.uniform(0.2, 0.8)) / n,
                    0.01 * model.boundary().perimeter(),
                    rng.uniform(200.0, 3000.0) * Vec2{rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)}});
    breakage::Scratch ref_scratch, now;
    StaticsScratch statics;
    ASSERT_TRUE(build_load_case(model, loads_of(model, cs), params, ref_scratch));
    ASSERT_EQ(model.solve_forces(ref_scratch.load_case, ref_scratch.ws), fem::SolveStatus::kOk);
    const std::vector<double> f_ref = ref_scratch.ws.gb;
    PinnedReference pins;
    remember_pins(model, ref_scratch.load_case, f_ref, pins);
    ASSERT_TRUE(pins.valid);
    // Drifts from 1e-4 to 3e-2 of each force and of the perimeter for the zones, compounding.
    for (int step = 0; step < 60; ++step) {
      const double rel = std::pow(10.0, rng.uniform(-4.0, -1.5));
      for (Contact& c : cs) {
        c.force += rel * length(c.force) * Vec2{rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)};
        c.s += rel * 0.1 * model.boundary().perimeter() * rng.uniform(-1.0, 1.0);
      }
      ASSERT_TRUE(build_load_case(model, loads_of(model, cs), params, now));
      const fem::LoadCase& lc = now.load_case;
      if (!two_pins(lc) || !model.pinned_route_applies(lc)) continue;
      double b_max = 0.0, scale = 0.0;
      if (!tie_bound(model, bounds, lc, f_ref, pins, statics, b_max, scale)) continue;
      ASSERT_EQ(model.solve_forces(lc, now.ws), fem::SolveStatus::kOk);
      const double exact = solved_change(bounds, now.ws.gb, f_ref);
      // The solve rounds at ~1e-16 of the forces: 1e-12 of the scale is room for it, nothing more.
      EXPECT_LE(exact, b_max + 1e-12 * scale) << body << " " << step;
      // Node by node (the per-element level's input): every solved change within its bound, and every
      // node left out of the list unloaded in both states.
      std::vector<double> node_bound(model.n_boundary(), 0.0);
      ASSERT_EQ(statics.change.size(), statics.nodes.size());
      for (std::size_t i = 0; i < statics.nodes.size(); ++i) node_bound[statics.nodes[i]] = statics.change[i];
      double total = 0.0;
      for (double v : f_ref) total += std::abs(v);
      for (int k = 0; k < model.n_boundary(); ++k) {
        const double d = std::hypot(now.ws.gb[2 * k] - f_ref[2 * k], now.ws.gb[2 * k + 1] - f_ref[2 * k + 1]);
        ASSERT_LE(d, node_bound[k] + 1e-12 * total) << body << " " << step << " node " << k;
      }
      ++applied;
      // Within ten steps of the reference the changes are small and the bound, second order in them,
      // should add little to the solved change.
      if (step < 10) {
        ++early;
        tight += b_max <= 1.5 * exact + 1e-12 * scale ? 1 : 0;
      }
    }
  }
  EXPECT_GT(applied, 300) << "the statics level hardly applied: the test would prove little";
  EXPECT_GT(tight, 7 * early / 10) << "the bound is far looser than the solved change";
  std::printf("applied %d times; in the first ten steps %d times, within 1.5x of the solved change %d\n",
              applied, early, tight);
}

TEST(ScreenStatics, OnlyForTwoPins) {
  Rng rng(43);
  Bounds bounds;
  const fem::BodyModel model(talus_test::random_body(rng), {}, Bounds::into(bounds));
  BreakageParams params;
  // Two contacts: a pin and a roller (three constraints), not two pins.
  std::vector<Contact> cs = {{0.1 * model.boundary().perimeter(), 1e-4, {1000.0, 0.0}},
                             {0.6 * model.boundary().perimeter(), 1e-4, {-1000.0, 0.0}}};
  breakage::Scratch s;
  ASSERT_TRUE(build_load_case(model, loads_of(model, cs), params, s));
  EXPECT_FALSE(two_pins(s.load_case));
  PinnedReference pins;
  remember_pins(model, s.load_case, std::vector<double>(2 * model.n_boundary(), 0.0), pins);
  EXPECT_FALSE(pins.valid);
  cs.push_back({0.85 * model.boundary().perimeter(), 1e-4, {0.0, 500.0}});
  ASSERT_TRUE(build_load_case(model, loads_of(model, cs), params, s));
  EXPECT_TRUE(two_pins(s.load_case));
  // Equilibrium support never pins.
  params.support = Support::kEquilibrium;
  ASSERT_TRUE(build_load_case(model, loads_of(model, cs), params, s));
  EXPECT_FALSE(two_pins(s.load_case));
}
